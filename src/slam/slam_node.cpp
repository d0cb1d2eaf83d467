#include "slam_node.h"

#include <cmath>
#include <stdexcept>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>

#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/slam_options.h"
#include "ros_conversion.h"

namespace aos {
namespace slam {

SlamNodeOptions readSlamNodeOptions(const ros::NodeHandle& pnh) {
  SlamNodeOptions o;
  pnh.param("base_frame", o.base_frame, o.base_frame);
  pnh.param("odom_frame", o.odom_frame, o.odom_frame);
  pnh.param("map_frame", o.map_frame, o.map_frame);
  pnh.param("map_update_interval", o.map_update_interval, o.map_update_interval);
  pnh.param("transform_publish_period", o.transform_publish_period, o.transform_publish_period);
  o.tf_delay = o.transform_publish_period;
  pnh.param("tf_delay", o.tf_delay, o.tf_delay);
  pnh.param("occ_thresh", o.occ_thresh, o.occ_thresh);
  pnh.param("throttle_scans", o.throttle_scans, o.throttle_scans);
  int seed = 0;
  pnh.param("seed", seed, seed);
  o.slam.seed = static_cast<std::uint64_t>(seed);
  o.slam.matcher.max_urange = 80.0;  // slam_gmapping's default
  for (const std::string& name : slamOptionNames()) {
    double v;
    if (!pnh.getParam(name, v)) continue;
    setSlamOption(&o.slam, name, v);  // throws std::invalid_argument naming the parameter
    if (name == "maxRange") o.max_range_set = true;
  }
  if (o.throttle_scans < 1) throw std::invalid_argument("throttle_scans must be >= 1");
  if (!(o.occ_thresh > 0.0 && o.occ_thresh < 1.0))
    throw std::invalid_argument("occ_thresh must lie in (0, 1)");
  // Checks the filter options once, before any scan arrives.
  RbpfSlam check(o.slam);
  return o;
}

SlamNode::SlamNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), options_(readSlamNodeOptions(private_nh)),
      tf_listener_(tf_buffer_) {
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  metadata_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  map_srv_ = nh_.advertiseService("dynamic_map", &SlamNode::mapService, this);
  for (const char* reason : {"no_tf", "wrong_beam_geometry", "unusable_first_scan",
                             "invalid_odometry"})
    drops_[reason] = 0;
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  scan_sub_ = std::make_unique<message_filters::Subscriber<sensor_msgs::LaserScan>>(nh_, "scan", 5);
  scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::LaserScan>>(
      *scan_sub_, tf_buffer_, options_.odom_frame, 5, nh_);
  scan_filter_->registerCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& scan) { scanCallback(scan); });
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& scan,
             tf2_ros::filter_failure_reasons::FilterFailureReason) {
        const std::size_t n = drop("no_tf");
        ROS_WARN_THROTTLE(5.0, "slam_node: no tf %s -> %s at a scan's stamp %.3f, scan dropped "
                          "(%zu so far)", options_.odom_frame.c_str(),
                          scan->header.frame_id.c_str(), scan->header.stamp.toSec(), n);
      });
  // map -> odom and /diagnostics go out from their own timers and thread, so a long scan
  // update never leaves tf without the transform (slam_gmapping #86).
  if (options_.transform_publish_period > 0.0) {
    ros::TimerOptions to(ros::Duration(options_.transform_publish_period),
                         [this](const ros::TimerEvent& e) { publishTransform(e); }, &tf_queue_);
    tf_timer_ = nh_.createTimer(to);
  }
  ros::TimerOptions dopt(ros::Duration(1.0),
                         [this](const ros::TimerEvent& e) { publishDiagnostics(e); }, &tf_queue_);
  diagnostics_timer_ = nh_.createTimer(dopt);
  tf_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &tf_queue_);
  tf_spinner_->start();
}

void SlamNode::spin() { ros::spin(); }

std::size_t SlamNode::drop(const std::string& reason, std::size_t n) {
  std::lock_guard<std::mutex> lock(drops_mutex_);
  return drops_[reason] += n;
}

void SlamNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostic_msgs::DiagnosticArray msg;
  msg.header.stamp = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(drops_mutex_);
    msg.status.push_back(dropStatus(ros::this_node::getName(), drops_, reported_drops_));
    reported_drops_ = drops_;
    // reported, but not a reason for WARN: scan_filter leaves invalid beams NaN on
    // purpose (thesis 6.2), so every scan of a healthy robot has some
    diagnostic_msgs::KeyValue ignored;
    ignored.key = "ignored_beams";
    ignored.value = std::to_string(ignored_beams_);
    msg.status.back().values.push_back(ignored);
  }
  diagnostics_pub_.publish(msg);
}

bool SlamNode::initialize(const sensor_msgs::LaserScan& scan) {
  geometry_msgs::TransformStamped laser, odom;
  try {
    laser = tf_buffer_.lookupTransform(options_.base_frame, scan.header.frame_id,
                                       scan.header.stamp, ros::Duration(0));
    odom = tf_buffer_.lookupTransform(options_.odom_frame, options_.base_frame,
                                      scan.header.stamp, ros::Duration(0));
  } catch (const tf2::TransformException& e) {
    const std::size_t n = drop("no_tf");
    ROS_WARN_THROTTLE(5.0, "slam_node: waiting for tf to start (%zu scans dropped): %s", n,
                      e.what());
    return false;
  }
  // every geometry field the filter is set up from must be finite: a NaN angle_min or
  // angle_increment passed before, made every later geometry comparison pass (NaN compares
  // false) and surfaced only as invalid_odometry drops
  if (scan.ranges.empty() || !std::isfinite(scan.angle_min) ||
      !std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0 ||
      !std::isfinite(scan.range_max)) {
    drop("unusable_first_scan");
    ROS_ERROR_THROTTLE(5.0, "slam_node: unusable first scan (%zu beams, angle_min %f, "
                       "increment %f, range_max %f)", scan.ranges.size(), scan.angle_min,
                       scan.angle_increment, scan.range_max);
    return false;
  }
  SlamOptions so = options_.slam;
  if (!options_.max_range_set) so.matcher.max_range = scan.range_max - 0.01;
  so.matcher.max_urange = std::min(so.matcher.max_urange, so.matcher.max_range);
  so.matcher.laser_pose = toPose2(laser.transform);
  upside_down_ = isUpsideDown(laser.transform);
  no_return_range_ = so.matcher.max_urange;
  beams_ = scan.ranges.size();
  angle_min_ = scan.angle_min;
  angle_increment_ = scan.angle_increment;
  range_max_ = scan.range_max;
  try {
    slam_ = std::make_unique<RbpfSlam>(so, toPose2(odom.transform));
  } catch (const std::invalid_argument& e) {
    // e.g. range_max <= 0.01 leaves no usable range, or a non-finite odometry pose: the
    // filter cannot be set up from this scan (uncaught, this ended the node)
    drop("unusable_first_scan");
    ROS_ERROR_THROTTLE(5.0, "slam_node: cannot set the filter up from the first scan "
                       "(range_max %f): %s", scan.range_max, e.what());
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(transform_mutex_);
    map_to_odom_ = Pose2{};
  }
  ROS_INFO("slam_node: %d particles, %zu beams, laser at (%.3f, %.3f, %.3f)%s, maxRange %.2f, "
           "maxUrange %.2f", so.particles, beams_, so.matcher.laser_pose.x,
           so.matcher.laser_pose.y, so.matcher.laser_pose.theta,
           upside_down_ ? " upside down" : "", so.matcher.max_range, so.matcher.max_urange);
  return true;
}

void SlamNode::scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan) {
  ++scan_count_;
  if (options_.throttle_scans > 1 && scan_count_ % options_.throttle_scans != 0) return;
  if (!slam_ && !initialize(*scan)) return;
  // range_max too: the no-return and maximum ranges were fixed from the first scan, and a
  // later scan with another range_max would clear or mark space with the wrong ranges
  // written as !(|d| <= tol) so that a NaN field is rejected too
  if (scan->ranges.size() != beams_ || !(std::fabs(scan->angle_min - angle_min_) <= 1e-6) ||
      !(std::fabs(scan->angle_increment - angle_increment_) <= 1e-9) ||
      !(std::fabs(scan->range_max - range_max_) <= 1e-6)) {
    const std::size_t n = drop("wrong_beam_geometry");
    ROS_ERROR_THROTTLE(5.0, "slam_node: scan with %zu beams (angle_min %f, increment %f, "
                       "range_max %f) rejected: the filter was set up for %zu beams (%f, %f, "
                       "%f); %zu rejected", scan->ranges.size(), scan->angle_min,
                       scan->angle_increment, scan->range_max, beams_, angle_min_,
                       angle_increment_, range_max_, n);
    return;
  }
  geometry_msgs::TransformStamped odom;
  try {
    odom = tf_buffer_.lookupTransform(options_.odom_frame, options_.base_frame,
                                      scan->header.stamp, ros::Duration(0));
  } catch (const tf2::TransformException& e) {
    const std::size_t n = drop("no_tf");
    ROS_WARN_THROTTLE(5.0, "slam_node: no %s -> %s at the scan's stamp, scan dropped (%zu so "
                      "far): %s", options_.odom_frame.c_str(), options_.base_frame.c_str(), n,
                      e.what());
    return;
  }
  BeamCounts counts;
  const RangeScan rs = toRangeScan(*scan, no_return_range_, upside_down_, &counts);
  if (counts.dropped > 0) {  // NaN, -inf, < range_min: ignored beam by beam, counted
    std::lock_guard<std::mutex> lock(drops_mutex_);
    ignored_beams_ += counts.dropped;
  }
  if (counts.valid == 0)
    ROS_WARN_THROTTLE(10.0, "slam_node: scan without a single valid beam (%zu no-return, %zu "
                      "invalid); it only moves the particles", counts.no_return, counts.dropped);
  bool processed = false;
  try {
    processed = slam_->addScan(rs, toPose2(odom.transform), scan->header.stamp.toSec(),
                               static_cast<std::int64_t>(scan_count_));
  } catch (const std::invalid_argument& e) {
    drop("invalid_odometry");
    ROS_ERROR_THROTTLE(5.0, "slam_node: scan dropped: %s", e.what());
    return;
  }
  if (!processed) return;
  {
    std::lock_guard<std::mutex> lock(transform_mutex_);
    map_to_odom_ = slam_->mapToOdom(slam_->bestParticleIndex());
  }
  if (!got_map_ || scan->header.stamp - last_map_update_ > ros::Duration(options_.map_update_interval)) {
    publishMap(scan->header.stamp);
    last_map_update_ = scan->header.stamp;
  }
}

void SlamNode::publishMap(const ros::Time& stamp) {
  const TernaryMap m = toTernaryMap(slam_->grid(slam_->bestParticleIndex()), options_.occ_thresh);
  map_ = toOccupancyGrid(m, options_.map_frame, stamp);
  got_map_ = true;
  map_pub_.publish(map_);
  metadata_pub_.publish(map_.info);
}

void SlamNode::publishTransform(const ros::TimerEvent&) {
  geometry_msgs::TransformStamped t;
  {
    std::lock_guard<std::mutex> lock(transform_mutex_);
    t.transform = toTransform(map_to_odom_);
  }
  t.header.frame_id = options_.map_frame;
  t.child_frame_id = options_.odom_frame;
  t.header.stamp = ros::Time::now() + ros::Duration(options_.tf_delay);
  if (ros::Time::now().isZero()) return;  // sim time before the first /clock
  // Under sim time the timer can fire twice on one clock value; tf2 rejects repeats.
  if (t.header.stamp <= last_tf_stamp_) return;
  last_tf_stamp_ = t.header.stamp;
  tf_broadcaster_.sendTransform(t);
}

bool SlamNode::mapService(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
  if (!got_map_) return false;
  res.map = map_;
  return true;
}

}  // namespace slam
}  // namespace aos
