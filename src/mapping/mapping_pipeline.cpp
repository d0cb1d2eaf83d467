#include "mapping_pipeline.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <ros/console.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/exceptions.h>

#include "active_object_search/hybrid_mapper/map_store.h"
#include "active_object_search/mapping/detection_ranges.h"
#include "active_object_search/mapping/map_export.h"
#include "active_object_search/slam/slam_options.h"
#include "hybrid_map/ros_conversion.h"
#include "ros_conversion.h"

namespace aos {
namespace mapping {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

double toDouble(const std::string& name, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end == v.c_str() || *end != '\0')
    throw std::invalid_argument("parameter " + name + ": '" + v + "' is not a number");
  return d;
}

Rigid3 toRigid3(const geometry_msgs::Transform& t) {
  return fromQuaternion(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w, t.translation.x,
                        t.translation.y, t.translation.z);
}

bool finiteTransform(const geometry_msgs::Transform& t) {
  return std::isfinite(t.translation.x) && std::isfinite(t.translation.y) &&
         std::isfinite(t.translation.z) && std::isfinite(t.rotation.x) &&
         std::isfinite(t.rotation.y) && std::isfinite(t.rotation.z) && std::isfinite(t.rotation.w);
}

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace

std::map<std::string, std::map<std::string, std::string>> readFlatYaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read parameter file " + path);
  std::map<std::string, std::map<std::string, std::string>> out;
  std::string line, section;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (trim(line).empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 'key: value'");
    const std::string key = trim(line.substr(0, colon)), value = trim(line.substr(colon + 1));
    const bool indented = line[0] == ' ' || line[0] == '\t';
    if (!indented) {
      if (!value.empty())
        throw std::runtime_error(path + ":" + std::to_string(n) + ": top-level key " + key +
                                 " must open a section");
      section = key;
      out[section];
      continue;
    }
    if (section.empty())
      throw std::runtime_error(path + ":" + std::to_string(n) + ": key outside a section");
    out[section][key] = value;
  }
  return out;
}

const std::vector<std::string>& ignoredMappingKeys() {
  static const std::vector<std::string> k = {"samples_per_image"};
  return k;
}

namespace {

/// The Object-Probability-Map keys of `mapping:`; false when `name` is not one of them.
bool setProbabilityOption(hybrid_map::ObjectProbabilityOptions* p, const std::string& name,
                          const std::string& value) {
  double* field = name == "gaussian_sigma"             ? &p->gaussian_sigma
                  : name == "n_v"                      ? &p->n_v
                  : name == "min_probability_factor"   ? &p->min_probability_factor
                  : name == "doorway_block_half_width" ? &p->doorway_block_half_width
                  : name == "room_occupied_margin"     ? &p->room_occupied_margin
                                                       : nullptr;
  if (field == nullptr) return false;
  *field = toDouble(name, value);
  p->validate();
  return true;
}

// Clouds and vision results closer in time than the interval to the last one taken are
// skipped, in either direction: an older message (out of order) is skipped as well, and
// never moves the reference back (before, it passed and took the reference with it, so
// the next message passed too: every main cloud of out_of_order.yaml was mapped).
bool withinInterval(double stamp, double last, double interval) {
  return std::fabs(stamp - last) < interval;
}

// The reference after a message was taken: the later of the two stamps, unless the clock
// went back by more than OdometryGuard::kTimeBack (a looped bag), which starts it anew.
double nextReference(double stamp, double last) {
  return stamp < last - OdometryGuard::kTimeBack ? stamp : std::max(stamp, last);
}

void setMapSwitchOption(hybrid_map::MapSwitchOptions* o, const std::string& name,
                        const std::string& value) {
  if (name == "beyond_threshold") o->beyond_threshold = toDouble(name, value);
  else if (name == "max_distance") o->max_distance = toDouble(name, value);
  else throw std::invalid_argument("unknown map_switch parameter " + name);
  o->validate();
}

void setTopologyOption(hybrid_map::TopologyOptions* o, const std::string& name,
                       const std::string& value) {
  if (name == "loop_association_distance") o->loop_association_distance = toDouble(name, value);
  else if (name == "loop_association_angle") o->loop_association_angle = toDouble(name, value);
  else if (name == "known_room_distance") o->known_room_distance = toDouble(name, value);
  else if (name == "known_room_sight") o->known_room_sight = toDouble(name, value);
  else throw std::invalid_argument("unknown topology parameter " + name);
  o->validate();
}

void setAttributeOption(hybrid_map::RoomAttributeOptions* o, const std::string& name,
                        const std::string& value) {
  if (name == "candidate_share_measured") {
    if (value == "true" || value == "1") o->candidate_share_measured = true;
    else if (value == "false" || value == "0") o->candidate_share_measured = false;
    else throw std::invalid_argument("parameter " + name + ": '" + value + "' is not true or false");
    return;
  }
  const double v = toDouble(name, value);
  auto integer = [&]() {
    if (v != std::floor(v) || std::fabs(v) > 1e9)
      throw std::invalid_argument("parameter " + name + ": '" + value + "' is not an integer");
    return static_cast<int>(v);
  };
  if (name == "n_room") o->n_room = integer();
  else if (name == "n_min") o->n_min = integer();
  else if (name == "candidate_share") o->candidate_share = v;
  else if (name == "corridor_room_type") o->corridor_room_type = integer();
  else if (name == "n_adj_corridor") o->n_adj_corridor = v;
  else if (name == "n_adj_other") o->n_adj_other = v;
  else if (name == "t_c") o->t_c = v;
  else if (name == "t_room") o->t_room = v;
  else if (name == "t_min") o->t_min = v;
  else if (name == "time_step") o->time_step = v;
  else if (name == "average_velocity") o->average_velocity = v;
  else if (name == "robot_radius") o->robot_radius = v;
  else if (name == "unvisited_to_doorway_time") o->unvisited_to_doorway_time = v;
  else throw std::invalid_argument("unknown room_attributes parameter " + name);
  o->validate();
}

}  // namespace

bool setNodeOption(MappingNodeOptions* o, const std::string& name, const std::string& value) {
  if (name == "base_frame") o->base_frame = value;
  else if (name == "odom_frame") o->odom_frame = value;
  else if (name == "map_frame") o->map_frame = value;
  else if (name == "room_type_model") o->room_type_model = value;
  else if (name == "odometry_max_speed" || name == "odometry_max_turn_rate" ||
           name == "odometry_jump_margin" || name == "odometry_jump_angle_margin") {
    const double v = toDouble(name, value);
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument("parameter " + name + " must be a finite value >= 0");
    OdometryGuardOptions& g = o->odometry_guard;
    (name == "odometry_max_speed"       ? g.max_speed
     : name == "odometry_max_turn_rate" ? g.max_turn_rate
     : name == "odometry_jump_margin"   ? g.translation_margin
                                        : g.rotation_margin) = v;
  }
  else if (name == "cloud_interval" || name == "vision_interval" ||
           name == "map_update_interval" || name == "transform_publish_period" ||
           name == "tf_delay") {
    const double v = toDouble(name, value);
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument("parameter " + name + " must be a finite value >= 0");
    if (name == "cloud_interval") o->cloud_interval = v;
    else if (name == "vision_interval") o->vision_interval = v;
    else if (name == "map_update_interval") o->map_update_interval = v;
    else if (name == "transform_publish_period") o->transform_publish_period = v;
    else o->tf_delay = v;
  } else {
    const auto& names = mappingOptionNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) return false;
    setMappingOption(&o->mapping, name, toDouble(name, value));
  }
  return true;
}

void applyYaml(const std::map<std::string, std::map<std::string, std::string>>& yaml,
               MappingNodeOptions* o) {
  const auto& ignored = ignoredMappingKeys();
  if (yaml.count("mapping"))
    for (const auto& kv : yaml.at("mapping")) {
      if (std::find(ignored.begin(), ignored.end(), kv.first) != ignored.end()) continue;
      if (setProbabilityOption(&o->probability, kv.first, kv.second)) continue;
      if (!setNodeOption(o, kv.first, kv.second))
        throw std::invalid_argument("unknown mapping parameter " + kv.first);
    }
  if (yaml.count("mapping_node"))
    for (const auto& kv : yaml.at("mapping_node"))
      if (!setNodeOption(o, kv.first, kv.second))
        throw std::invalid_argument("unknown mapping_node parameter " + kv.first);
  if (yaml.count("mapping_slam"))
    for (const auto& kv : yaml.at("mapping_slam")) {
      if (kv.first == "particles")
        throw std::invalid_argument("mapping_slam: particles is set in mapping_node");
      slam::setSlamOption(&o->slam, kv.first, toDouble(kv.first, kv.second));
      if (kv.first == "maxRange") o->max_range_set = true;
    }
  if (yaml.count("map_switch"))
    for (const auto& kv : yaml.at("map_switch")) setMapSwitchOption(&o->map_switch, kv.first, kv.second);
  if (yaml.count("topology"))
    for (const auto& kv : yaml.at("topology")) setTopologyOption(&o->topology, kv.first, kv.second);
  if (yaml.count("room_attributes"))
    for (const auto& kv : yaml.at("room_attributes"))
      setAttributeOption(&o->attributes, kv.first, kv.second);
  // one opening for the room region and for "an image that shows another room"
  o->mapping.room_type.doorway_half_width = o->probability.doorway_block_half_width;
}

void applyDetectionRangesYaml(const std::map<std::string, std::map<std::string, std::string>>& yaml,
                              const std::string& object_classes, MappingNodeOptions* o) {
  const auto section = yaml.find("detection_ranges");
  if (section == yaml.end()) return;
  DetectionRangeTable table;
  for (const auto& kv : section->second) {
    std::string name = kv.first;  // a quoted key: 'cell phone'
    if (name.size() >= 2 && (name.front() == '\'' || name.front() == '"') && name.back() == name.front())
      name = name.substr(1, name.size() - 2);
    table[name] = parseFlowMapping(kv.second, "detection_ranges/" + name);
  }
  setDetectionRanges(&o->mapping.object, table, readObjectClassNames(object_classes));
}

namespace {

hybrid_mapper::HybridMapperOptions hybridOptions(const MappingNodeOptions& o,
                                                 const slam::SlamOptions& slam) {
  hybrid_mapper::HybridMapperOptions h;
  h.mapping = o.mapping;
  h.slam = slam;
  h.topology = o.topology;
  h.map_switch = o.map_switch;
  h.probability = o.probability;
  // one value each, owned by the mapping options (the voxels hold that prior)
  h.probability.object_prior = o.mapping.object.prior;
  h.probability.occupancy_threshold = o.mapping.octo.occupancy_threshold;
  h.probability.robot_height = o.mapping.octo.robot_height;
  h.attributes = o.attributes;
  return h;
}

}  // namespace

MappingPipeline::MappingPipeline(const MappingNodeOptions& options)
    : options_(options), guard_(options.odometry_guard) {
  validate(options_.mapping);
  model_ = std::make_shared<RoomTypeSensorModel>(loadRoomTypeSensorModel(options_.room_type_model));
  if (options_.knowledge_base.empty())
    options_.knowledge_base = options_.room_type_model.substr(
                                  0, options_.room_type_model.find_last_of('/') + 1) + "kb.csv";
  kb_ = hybrid_map::loadRoomObjectCsv(options_.knowledge_base);
  hybridOptions(options_, options_.slam).validate();  // a bad value fails before any data
  queries_ = std::make_unique<hybrid_mapper::MapQueries>(
      hybrid_map::kbStar(kb_, options_.probability.n_v), hybridOptions(options_, options_.slam).probability,
      options_.attributes);
  // checks the room-type options against the matrix and the SLAM options before any data
  RoomTypeMapper check(options_.mapping.room_type, model_);
  slam::SlamOptions so = options_.slam;
  so.particles = options_.mapping.particles;
  slam::RbpfSlam check_slam(so);
  for (const char* r : {"no_tf", "wrong_beam_geometry", "unusable_first_scan", "invalid_odometry",
                        "empty_cloud", "unorganized_cloud", "bad_cloud_fields", "nan_cloud",
                        "wrong_probability_count", "wrong_room_type_count",
                        "bad_room_type_probabilities", "bad_samples", "nan_doorway_pose",
                        "before_first_scan", "unknown_room", "odometry_jump_window",
                        "scan_out_of_order"})
    drops_[r] = 0;
}

std::size_t MappingPipeline::drop(const std::string& reason, std::size_t n) {
  std::lock_guard<std::mutex> lock(drops_mutex_);
  return drops_[reason] += n;
}

void MappingPipeline::info(const std::string& key, std::size_t n) {
  std::lock_guard<std::mutex> lock(drops_mutex_);
  info_[key] += n;
}

std::map<std::string, std::size_t> MappingPipeline::drops() const {
  std::lock_guard<std::mutex> lock(drops_mutex_);
  return drops_;
}

std::map<std::string, std::size_t> MappingPipeline::infoCounts() const {
  std::lock_guard<std::mutex> lock(drops_mutex_);
  return info_;
}

bool MappingPipeline::lookup(const tf2::BufferCore& tf, const std::string& target,
                             const std::string& source, const ros::Time& stamp,
                             geometry_msgs::TransformStamped* out) {
  try {
    *out = tf.lookupTransform(target, source, stamp);
  } catch (const tf2::TransformException& e) {
    const std::size_t n = drop("no_tf");
    ROS_WARN_THROTTLE(5.0, "mapping: no tf %s -> %s at %.3f (%zu drops so far): %s",
                      target.c_str(), source.c_str(), stamp.toSec(), n, e.what());
    return false;
  }
  if (!finiteTransform(out->transform)) {
    drop("invalid_odometry");
    ROS_WARN_THROTTLE(5.0, "mapping: non-finite tf %s -> %s at %.3f", target.c_str(),
                      source.c_str(), stamp.toSec());
    return false;
  }
  return true;
}

bool MappingPipeline::rawOdometryAt(const tf2::BufferCore& tf, const ros::Time& stamp,
                                    slam::Pose2* odom) {
  geometry_msgs::TransformStamped t;
  if (!lookup(tf, options_.odom_frame, options_.base_frame, stamp, &t)) return false;
  *odom = slam::toPose2(t.transform);
  return true;
}

void MappingPipeline::sampleGap(const tf2::BufferCore& tf, double until, OdometryGuard* guard) const {
  const std::optional<double> last = guard->lastStamp();
  if (!last || *last <= 0.0) return;  // at time 0 tf answers its latest, not time 0
  const double period = OdometryGuard::kSamplePeriod;
  for (double t = std::max(*last, until - OdometryGuard::kMaxSampledGap) + period;
       t < until - 1e-6 && t > 0.0; t += period) {
    geometry_msgs::TransformStamped sample;
    try {
      sample = tf.lookupTransform(options_.odom_frame, options_.base_frame, ros::Time(t));
    } catch (const tf2::TransformException&) {
      continue;  // a gap in the tf too: nothing to check there
    }
    if (finiteTransform(sample.transform)) guard->scan(t, slam::toPose2(sample.transform));
  }
}

bool MappingPipeline::odometryAt(const tf2::BufferCore& tf, const ros::Time& stamp,
                                 slam::Pose2* odom) {
  slam::Pose2 raw;
  if (!rawOdometryAt(tf, stamp, &raw)) return false;
  std::optional<slam::Pose2> corrected;
  OdometryGuard ahead;
  {
    std::lock_guard<std::mutex> lock(guard_mutex_);
    const std::optional<double> last = guard_.lastStamp();
    if (!last || stamp.toSec() <= *last + OdometryGuard::kSamplePeriod) {
      corrected = guard_.at(stamp.toSec(), raw);
    } else {
      ahead = guard_;  // a message well after the latest scan: the gap up to it checked on a
    }                  // copy, so a jump there drops it before the next scan finds the jump
  }
  if (ahead.lastStamp()) {
    const std::size_t before = ahead.jumps();
    sampleGap(tf, stamp.toSec(), &ahead);
    if (ahead.jumps() == before) corrected = ahead.at(stamp.toSec(), raw);
  }
  if (!corrected) {  // between the last scan before an odometry jump and the one that finds it
    const std::size_t n = drop("odometry_jump_window");
    ROS_WARN_THROTTLE(5.0, "mapping: message at %.3f dropped: the odometry jumped since the last "
                      "scan (%zu drops so far)", stamp.toSec(), n);
    return false;
  }
  *odom = *corrected;
  return true;
}

bool MappingPipeline::initialize(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf) {
  geometry_msgs::TransformStamped laser;
  slam::Pose2 odom;
  if (!lookup(tf, options_.base_frame, scan.header.frame_id, scan.header.stamp, &laser) ||
      !odometryAt(tf, scan.header.stamp, &odom))
    return false;
  if (scan.ranges.empty() || !(scan.angle_increment != 0.0) || !std::isfinite(scan.range_max)) {
    drop("unusable_first_scan");
    ROS_ERROR_THROTTLE(5.0, "mapping: unusable first scan (%zu beams, increment %f, range_max %f)",
                       scan.ranges.size(), scan.angle_increment, scan.range_max);
    return false;
  }
  slam::SlamOptions so = options_.slam;
  so.particles = options_.mapping.particles;
  if (!options_.max_range_set) so.matcher.max_range = scan.range_max - 0.01;
  so.matcher.max_urange = std::min(so.matcher.max_urange, so.matcher.max_range);
  so.matcher.laser_pose = slam::toPose2(laser.transform);
  try {
    // the map frame is the odometry frame at the first scan (as slam_node's)
    // (HybridMapper::addScan starts room 0 there)
    mapper_ = std::make_unique<hybrid_mapper::HybridMapper>(hybridOptions(options_, so), model_, kb_);
  } catch (const std::invalid_argument& e) {
    drop("unusable_first_scan");
    ROS_ERROR_THROTTLE(5.0, "mapping: cannot set the filter up from the first scan: %s", e.what());
    return false;
  }
  upside_down_ = slam::isUpsideDown(laser.transform);
  no_return_range_ = so.matcher.max_urange;
  beams_ = scan.ranges.size();
  angle_min_ = scan.angle_min;
  angle_increment_ = scan.angle_increment;
  range_max_ = scan.range_max;
  return true;
}

bool MappingPipeline::handleScan(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mapper_ && !initialize(scan, tf)) return false;
  if (scan.ranges.size() != beams_ || std::fabs(scan.angle_min - angle_min_) > 1e-6 ||
      std::fabs(scan.angle_increment - angle_increment_) > 1e-9 ||
      !(std::fabs(scan.range_max - range_max_) <= 1e-6)) {
    const std::size_t n = drop("wrong_beam_geometry");
    ROS_ERROR_THROTTLE(5.0, "mapping: scan with %zu beams rejected, the filter was set up for "
                       "%zu (%zu rejected)", scan.ranges.size(), beams_, n);
    return false;
  }
  const double stamp = scan.header.stamp.toSec();
  if (scans_ > 0 && stamp <= last_scan_stamp_ && stamp >= last_scan_stamp_ - OdometryGuard::kTimeBack) {
    // a duplicate or a scan overtaken by a newer one: the SLAM would take the step back
    // and forth as motion (twice the motion noise, updates at a fraction of linearUpdate)
    const std::size_t n = drop("scan_out_of_order");
    ROS_WARN_THROTTLE(5.0, "mapping: scan at %.3f dropped: not after the previous scan at %.3f "
                      "(%zu so far)", stamp, last_scan_stamp_, n);
    return false;
  }
  slam::Pose2 raw;
  if (!rawOdometryAt(tf, scan.header.stamp, &raw)) return false;
  slam::Pose2 odom;
  std::size_t jumps = 0;
  {
    std::lock_guard<std::mutex> lock(guard_mutex_);
    const std::size_t before = guard_.jumps();
    sampleGap(tf, stamp, &guard_);
    odom = guard_.scan(stamp, raw);
    jumps = guard_.jumps() - before;
  }
  if (jumps > 0) {
    info("odometry_jumps", jumps);
    ROS_WARN_THROTTLE(1.0, "mapping: odometry jump up to the scan at %.3f (odom %.3f %.3f %.3f): "
                      "the robot cannot drive that step; the previous velocity is taken instead "
                      "and map -> odom absorbs the jump", stamp, raw.x, raw.y, raw.theta);
  }
  if (!load_at_first_scan_.empty()) {  // ~load_on_start, before this scan is mapped
    const std::string dir = load_at_first_scan_;
    load_at_first_scan_.clear();
    try {
      hybrid_mapper::loadHybridMap(dir, mapper_.get());
      ++maps_loaded_;
      ROS_INFO("mapping: saved map %s loaded: %d rooms, current room %d", dir.c_str(),
               mapper_->topology().numRooms(), mapper_->currentRoom());
    } catch (const std::exception& e) {
      ROS_ERROR("mapping: saved map refused, starting a new map: %s", e.what());
    }
  }
  slam::BeamCounts counts;
  const slam::RangeScan rs = slam::toRangeScan(scan, no_return_range_, upside_down_, &counts);
  if (counts.dropped > 0) info("ignored_beams", counts.dropped);
  const std::size_t turned = mapper_->doorwaysTurnedAtSwitch();
  const std::size_t seen_behind = mapper_->roomsSeenBehind();
  try {
    mapper_->addScan(rs, odom, scan.header.stamp.toSec(), static_cast<std::int64_t>(scans_));
    if (mapper_->doorwaysTurnedAtSwitch() > turned) {
      info("doorway_turned_at_switch");
      ROS_INFO("mapping: no switch: the robot passed a doorway back to where it stood in room "
               "%d; the doorway was found facing the wrong way and is turned round",
               mapper_->currentRoom());
    }
    if (mapper_->roomsSeenBehind() > seen_behind) {
      info("doorway_into_known_room");
      ROS_INFO("mapping: the doorway turned round in room %d leads into a room the robot has "
               "mapped (its far side seen free from there): the unvisited room behind it is "
               "removed, room ids above it shift down", mapper_->currentRoom());
    }
  } catch (const std::invalid_argument& e) {
    drop("invalid_odometry");
    ROS_ERROR_THROTTLE(5.0, "mapping: scan dropped: %s", e.what());
    return false;
  }
  ++scans_;
  last_scan_stamp_ = stamp;
  return true;
}

std::optional<CloudJob> MappingPipeline::prepareCloud(const sensor_msgs::PointCloud2& msg,
                                                      const tf2::BufferCore& tf) {
  const double stamp = msg.header.stamp.toSec();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mapper_) {
      drop("before_first_scan");
      return std::nullopt;
    }
    if (withinInterval(stamp, last_cloud_stamp_, options_.cloud_interval)) {
      info("clouds_skipped_by_interval");
      return std::nullopt;
    }
  }
  if (msg.width == 0 || msg.height == 0 || msg.data.empty()) {
    drop("empty_cloud");
    ROS_WARN_THROTTLE(5.0, "mapping: empty cloud dropped");
    return std::nullopt;
  }
  if (msg.height == 1) {
    drop("unorganized_cloud");
    ROS_WARN_THROTTLE(5.0, "mapping: cloud with height 1 (not organized, %u points) dropped",
                      msg.width);
    return std::nullopt;
  }
  bool has_x = false, has_y = false, has_z = false;
  for (const auto& f : msg.fields) {
    const bool f32 = f.datatype == sensor_msgs::PointField::FLOAT32 && f.count >= 1;
    has_x |= f.name == "x" && f32;
    has_y |= f.name == "y" && f32;
    has_z |= f.name == "z" && f32;
  }
  if (!has_x || !has_y || !has_z ||
      msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height ||
      msg.row_step < static_cast<std::size_t>(msg.point_step) * msg.width) {
    drop("bad_cloud_fields");
    ROS_WARN_THROTTLE(5.0, "mapping: cloud without float32 x, y, z or with inconsistent sizes dropped");
    return std::nullopt;
  }
  geometry_msgs::TransformStamped mount;
  CloudJob job;
  job.stamp = stamp;
  if (!lookup(tf, options_.base_frame, msg.header.frame_id, msg.header.stamp, &mount) ||
      !odometryAt(tf, msg.header.stamp, &job.odometry))
    return std::nullopt;
  std::vector<Point3> points;
  points.reserve(static_cast<std::size_t>(msg.width) * msg.height);
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
  for (; x != x.end(); ++x, ++y, ++z) points.push_back({*x, *y, *z});
  job.cloud = mapping::prepareCloud(points, toRigid3(mount.transform), options_.mapping.octo);
  if (job.cloud.invalid_points == job.cloud.input_points) {
    drop("nan_cloud");
    ROS_WARN_THROTTLE(5.0, "mapping: cloud without a single valid point dropped");
    return std::nullopt;
  }
  info("nan_points", job.cloud.invalid_points);
  std::lock_guard<std::mutex> lock(mutex_);
  last_cloud_stamp_ = nextReference(stamp, last_cloud_stamp_);
  return job;
}

void MappingPipeline::integrateCloud(const CloudJob& job) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mapper_) return;
  if (!mapper_->processCloud(job.cloud, job.stamp, job.odometry)) {
    info("stale_after_switch");  // taken in the room just left
    return;
  }
  ++clouds_;
}

bool MappingPipeline::handleVision(const active_object_search::VisionResult& v,
                                   const tf2::BufferCore& tf) {
  const double stamp = v.camera_pose_stamp.toSec();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mapper_) {
      drop("before_first_scan");
      return false;
    }
    if (withinInterval(stamp, last_vision_stamp_, options_.vision_interval)) {
      info("vision_skipped_by_interval");
      return false;
    }
  }
  if (v.room_type_probabilities.size() != static_cast<std::size_t>(kRoomTypes)) {
    const std::size_t n = drop("wrong_room_type_count");
    ROS_WARN_THROTTLE(5.0, "mapping: VisionResult with %zu room-type probabilities (expected %d) "
                      "dropped (%zu so far)", v.room_type_probabilities.size(), kRoomTypes, n);
    return false;
  }
  VisionInput in;
  double sum = 0.0;
  for (float p : v.room_type_probabilities) {
    if (!(p >= 0.0f && p <= 1.0f)) {
      drop("bad_room_type_probabilities");
      ROS_WARN_THROTTLE(5.0, "mapping: VisionResult with a room-type probability outside [0, 1] dropped");
      return false;
    }
    in.room_type_probabilities.push_back(p);
    sum += p;
  }
  if (!(sum > 0.0)) {
    drop("bad_room_type_probabilities");
    ROS_WARN_THROTTLE(5.0, "mapping: VisionResult with all room-type probabilities 0 dropped");
    return false;
  }
  for (double& p : in.room_type_probabilities) p /= sum;
  for (const auto& s : v.samples)
    if (s.probabilities.size() != static_cast<std::size_t>(kObjectClasses)) {
      const std::size_t n = drop("wrong_probability_count");
      ROS_WARN_THROTTLE(5.0, "mapping: VisionResult sample with %zu object probabilities "
                        "(expected %d) dropped the message (%zu so far)", s.probabilities.size(),
                        kObjectClasses, n);
      return false;
    }
  const std::string odom_frame = v.odom_frame.empty() ? options_.odom_frame : v.odom_frame;
  if (odom_frame != options_.odom_frame) {
    drop("no_tf");
    ROS_WARN_THROTTLE(5.0, "mapping: VisionResult in odom frame %s, the mapper uses %s",
                      odom_frame.c_str(), options_.odom_frame.c_str());
    return false;
  }
  geometry_msgs::TransformStamped mount;
  slam::Pose2 odom;
  if (!lookup(tf, options_.base_frame, v.header.frame_id, v.camera_pose_stamp, &mount) ||
      !odometryAt(tf, v.camera_pose_stamp, &odom))
    return false;
  in.base_from_camera = toRigid3(mount.transform);
  std::size_t bad = 0;
  for (const auto& s : v.samples) {
    const Point3 p{s.position.x, s.position.y, s.position.z};
    bool ok = finite(p);
    for (float q : s.probabilities) ok = ok && q >= 0.0f && q <= 1.0f;
    if (!ok) {
      ++bad;
      continue;
    }
    in.positions.push_back(in.base_from_camera.apply(p));
    in.probabilities.insert(in.probabilities.end(), s.probabilities.begin(), s.probabilities.end());
  }
  if (bad > 0) {
    const std::size_t n = drop("bad_samples", bad);
    ROS_WARN_THROTTLE(5.0, "mapping: %zu VisionResult samples with NaN or out-of-range values "
                      "skipped (%zu so far)", bad, n);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  last_vision_stamp_ = nextReference(stamp, last_vision_stamp_);
  std::size_t room_type_skips = 0;
  if (!mapper_->processVision(in, stamp, odom, nullptr, &room_type_skips)) {
    info("stale_after_switch");
    return false;
  }
  // particles that left the room types alone: the image showed another room
  if (room_type_skips > 0) info("room_type_through_doorway", room_type_skips);
  ++visions_;
  return true;
}

bool MappingPipeline::handleDoorways(const geometry_msgs::PoseArray& msg, const tf2::BufferCore& tf) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mapper_) {
      drop("before_first_scan");
      return false;
    }
  }
  geometry_msgs::TransformStamped frame;
  slam::Pose2 odom;
  if (!lookup(tf, options_.base_frame, msg.header.frame_id, msg.header.stamp, &frame) ||
      !odometryAt(tf, msg.header.stamp, &odom))
    return false;
  const slam::Pose2 base_from_frame = slam::toPose2(frame.transform);
  std::vector<slam::Pose2> detections;
  std::size_t bad = 0;
  for (const auto& p : msg.poses) {
    const double yaw = yawOf(p.orientation);
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(yaw)) {
      ++bad;
      continue;
    }
    detections.push_back(slam::compose(base_from_frame, {p.position.x, p.position.y, yaw}));
  }
  if (bad > 0) {
    const std::size_t n = drop("nan_doorway_pose", bad);
    ROS_WARN_THROTTLE(5.0, "mapping: %zu doorway poses with NaN skipped (%zu so far)", bad, n);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t turned = mapper_->doorwaysTurnedAway();
  const std::size_t seen_behind = mapper_->roomsSeenBehind();
  if (!mapper_->processDoorways(detections, msg.header.stamp.toSec(), odom)) {
    info("stale_after_switch");
    return false;
  }
  if (mapper_->doorwaysTurnedAway() > turned)
    info("doorway_turned_away", mapper_->doorwaysTurnedAway() - turned);
  if (mapper_->roomsSeenBehind() > seen_behind)
    info("doorway_into_known_room", mapper_->roomsSeenBehind() - seen_behind);
  ++doorway_msgs_;
  return true;
}

bool MappingPipeline::initialized() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return mapper_ != nullptr && mapper_->initialized();
}

slam::Pose2 MappingPipeline::mapToOdom() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mapper_) return {};
  std::lock_guard<std::mutex> guard(guard_mutex_);
  return slam::compose(mapper_->mapToOdom(), guard_.correction());  // map -> raw odom
}

std::optional<slam::Pose2> MappingPipeline::mapToOdomNonBlocking() const {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  std::lock_guard<std::mutex> cache(tf_cache_mutex_);
  if (lock.owns_lock() && mapper_ && mapper_->initialized()) {
    std::lock_guard<std::mutex> guard(guard_mutex_);
    tf_cache_ = slam::compose(mapper_->mapToOdom(), guard_.correction());  // map -> raw odom
  }
  return tf_cache_;
}

nav_msgs::OccupancyGrid MappingPipeline::navigationMap(const ros::Time& stamp) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mapper_ || !mapper_->initialized()) return {};
  slam::TernaryMap map = mapper_->navigationMap();
  if (block_doorways_) hybrid_mapper::drawDoorwayBlocks(&map, mapper_->doorwaysToBlock());  // 6.5.2
  return slam::toOccupancyGrid(map, options_.map_frame, stamp);
}

nav_msgs::OccupancyGrid MappingPipeline::slamMap(const ros::Time& stamp) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mapper_ || !mapper_->initialized()) return {};
  const RoomMapper& m = mapper_->currentMapper();
  return slam::toOccupancyGrid(m.slamMap(m.bestParticleIndex()), options_.map_frame, stamp);
}

geometry_msgs::PoseArray MappingPipeline::doorways(const ros::Time& stamp) const {
  std::lock_guard<std::mutex> lock(mutex_);
  geometry_msgs::PoseArray out;
  out.header.frame_id = options_.map_frame;
  out.header.stamp = stamp;
  if (!mapper_ || !mapper_->initialized()) return out;
  const hybrid_map::TopologicalMap& topo = mapper_->topology();
  const int room = topo.currentRoom();
  for (const hybrid_map::Doorway& d : topo.doorways()) {  // poses[i] is topology doorway i
    if (d.room1 == room || d.room2 == room) {
      out.poses.push_back(hybrid_map::toPoseMsg(topo.poseIn(d.id, room)));
    } else {  // a doorway of another room
      geometry_msgs::Pose p;
      p.position.x = p.position.y = p.position.z = std::numeric_limits<double>::quiet_NaN();
      p.orientation.w = 1.0;
      out.poses.push_back(p);
    }
  }
  return out;
}

std::vector<active_object_search::RoomTransition> MappingPipeline::takeRoomTransitions() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<active_object_search::RoomTransition> out;
  if (!mapper_) return out;
  for (const hybrid_mapper::RoomTransition& t : mapper_->takeRoomTransitions()) {
    active_object_search::RoomTransition m;
    m.header.stamp = ros::Time(t.stamp);
    m.header.frame_id = options_.map_frame;
    m.old_room = static_cast<std::int16_t>(t.old_room);
    m.new_room = static_cast<std::int16_t>(t.new_room);
    m.doorway = static_cast<std::int16_t>(t.doorway);
    m.old_to_new = hybrid_map::toTransformMsg(t.old_to_new);  // Eq. 5.16
    out.push_back(m);
    ++switches_;
    if (t.joined_placeholder >= 0) {
      info("switch_into_known_room");
      ROS_INFO("mapping: room %d -> %d through doorway %d: the robot stands where it stood in "
               "known room %d, so the unvisited room %d behind the doorway was that room "
               "(removed; room ids above it shift down)", t.old_room, t.new_room, t.doorway,
               t.new_room, t.joined_placeholder);
    } else {
      ROS_INFO("mapping: room %d -> %d through doorway %d%s", t.old_room, t.new_room, t.doorway,
               t.fresh_room ? " (new room, fresh particle filter)" : "");
    }
  }
  return out;
}

std::vector<active_object_search::DoorwayMsg> MappingPipeline::takeDoorwaysFound() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<active_object_search::DoorwayMsg> out;
  if (!mapper_) return out;
  const hybrid_map::TopologicalMap& topo = mapper_->topology();
  for (const hybrid_mapper::DoorwayFound& e : mapper_->takeDoorwayEvents()) {
    active_object_search::DoorwayMsg m;
    m.room1 = static_cast<std::int16_t>(e.room);
    m.room2 = static_cast<std::int16_t>(e.other_room);
    m.door1_pose = hybrid_map::toPoseMsg(e.pose);
    if (e.doorway >= 0 && e.doorway < topo.numDoorways() && topo.doorway(e.doorway).room2 == e.other_room)
      m.door2_pose = hybrid_map::toPoseMsg(topo.doorway(e.doorway).pose2);
    if (e.loop_closed) ++loops_closed_;
    ROS_INFO("mapping: doorway %d found in room %d at (%.2f, %.2f), %s %d", e.doorway, e.room,
             e.pose.x, e.pose.y, e.loop_closed ? "closes a loop to known room" : "new room",
             e.other_room);
    out.push_back(m);
  }
  return out;
}

int MappingPipeline::currentRoom() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return mapper_ && mapper_->initialized() ? mapper_->currentRoom() : -1;
}

std::size_t MappingPipeline::roomSwitches() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return switches_;
}

bool MappingPipeline::setExplored(int room) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (mapper_ && room >= 0 && room < mapper_->topology().numRooms()) {
      mapper_->setExplored(room);
      ROS_INFO("mapping: room %d explored", room);
      return true;
    }
  }
  const std::size_t n = drop("unknown_room");
  ROS_WARN_THROTTLE(5.0, "mapping: exploration_finished for room %d, which the topology does not "
                    "have (%zu so far)", room, n);
  return false;
}

void MappingPipeline::setBlockDoorways(bool block) {
  std::lock_guard<std::mutex> lock(mutex_);
  block_doorways_ = block;
}

bool MappingPipeline::blockDoorways() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return block_doorways_;
}

active_object_search::TopologicalMap::Response MappingPipeline::answerTopologicalMap(int object_id) {
  hybrid_mapper::MapCapture capture;
  std::size_t loops = 0;
  try {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mapper_ || !mapper_->initialized())
      return hybrid_map::rejectedTopologicalMap("no map yet: no scan was processed");
    capture = mapper_->capture(object_id);  // std::out_of_range for an unknown object
    loops = mapper_->roomsRemoved();
  } catch (const std::exception& e) {
    return hybrid_map::rejectedTopologicalMap(e.what());
  }
  std::lock_guard<std::mutex> lock(queries_mutex_);
  try {
    if (loops != queries_loops_) {  // room ids shifted: the attribute cache is keyed by id
      queries_->clearCache();
      queries_loops_ = loops;
    }
    return hybrid_map::toTopologicalMapResponse(capture.topology, queries_->topologicalMap(capture));
  } catch (const std::exception& e) {
    return hybrid_map::rejectedTopologicalMap(e.what());
  }
}

active_object_search::ObjectProbabilityMap::Response MappingPipeline::answerObjectProbabilityMap(
    int room_id, int object_id) {
  hybrid_mapper::MapCapture capture;
  int room = room_id;
  try {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mapper_ || !mapper_->initialized())
      return hybrid_map::rejectedObjectProbabilityMap("no map yet: no scan was processed");
    const hybrid_map::TopologicalMap& topo = mapper_->topology();
    if (room < 0) room = topo.currentRoom();
    if (room >= topo.numRooms())
      return hybrid_map::rejectedObjectProbabilityMap("unknown room " + std::to_string(room_id));
    if (!topo.room(room).visited)
      return hybrid_map::rejectedObjectProbabilityMap("room " + std::to_string(room) +
                                                      " was never visited (no maps)");
    capture.topology = topo;
    capture.object_id = object_id;
    capture.snapshots.assign(static_cast<std::size_t>(topo.numRooms()), nullptr);
    capture.snapshots[static_cast<std::size_t>(room)] = mapper_->snapshot(room, object_id);
  } catch (const std::exception& e) {  // unknown object
    return hybrid_map::rejectedObjectProbabilityMap(e.what());
  }
  std::lock_guard<std::mutex> lock(queries_mutex_);
  try {
    return hybrid_map::toObjectProbabilityMapResponse(queries_->objectProbabilityMap(capture, room),
                                                      options_.map_frame);
  } catch (const std::exception& e) {
    return hybrid_map::rejectedObjectProbabilityMap(e.what());
  }
}

void MappingPipeline::clearAnswerCache() {
  std::lock_guard<std::mutex> lock(queries_mutex_);
  queries_->clearCache();
}

void MappingPipeline::markCurrentRoomChanged() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mapper_ && mapper_->initialized()) mapper_->markChanged(mapper_->currentRoom());
}

void MappingPipeline::clearAttributeCache() {
  std::lock_guard<std::mutex> lock(queries_mutex_);
  queries_->clearAttributeCache();
}

void MappingPipeline::inspectMapper(
    const std::function<void(const hybrid_mapper::HybridMapper&)>& f) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mapper_ && mapper_->initialized()) f(*mapper_);
}

std::string MappingPipeline::saveMap(const std::string& dir) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mapper_ || !mapper_->initialized())
    throw std::runtime_error("no map yet: no scan was processed");
  const std::size_t bytes = hybrid_mapper::saveHybridMap(*mapper_, dir);
  const hybrid_map::TopologicalMap& t = mapper_->topology();
  int visited = 0;
  for (const hybrid_map::Room& r : t.rooms()) visited += r.visited;
  return "saved " + std::to_string(t.numRooms()) + " rooms (" + std::to_string(visited) +
         " visited), " + std::to_string(t.numDoorways()) + " doorways, " +
         std::to_string(bytes) + " bytes to " + dir;
}

std::string MappingPipeline::loadMap(const std::string& dir) {
  std::string summary;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mapper_)
      throw std::runtime_error("no scan yet: the filter is set up from the first scan "
                               "(~load_on_start loads a saved map then)");
    hybrid_mapper::loadHybridMap(dir, mapper_.get());  // the current map kept when it throws
    ++maps_loaded_;
    summary = "loaded " + std::to_string(mapper_->topology().numRooms()) + " rooms, " +
              std::to_string(mapper_->topology().numDoorways()) + " doorways from " + dir +
              ", current room " + std::to_string(mapper_->currentRoom());
  }
  std::lock_guard<std::mutex> lock(queries_mutex_);
  queries_->clearCache();  // room ids may name other rooms now
  return summary;
}

void MappingPipeline::loadAtFirstScan(const std::string& dir) {
  std::lock_guard<std::mutex> lock(mutex_);
  load_at_first_scan_ = dir;
}

std::size_t MappingPipeline::mapsLoaded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return maps_loaded_;
}

namespace {

void makeDirectory(const std::string& dir) {
  ::mkdir(dir.c_str(), 0755);
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::runtime_error("cannot create output directory " + dir);
}

// The files of one room's best particle in that room's frame (docs/mapping.md "Offline
// runner and output directory").
void writeRoomOutput(const RoomMapper& room, double octo_resolution, const std::string& dir) {
  makeDirectory(dir);
  const std::size_t best = room.bestParticleIndex();
  const ParticleMaps& maps = room.maps(best);
  const slam::TernaryMap nav = room.navigationMap(best);
  const slam::TernaryMap slam_map = room.slamMap(best);
  writePgm(dir + "/navigation_map.pgm", nav);
  writeMapYaml(dir + "/navigation_map.yaml", "navigation_map.pgm", nav);
  writePgm(dir + "/slam_map.pgm", slam_map);
  writeMapYaml(dir + "/slam_map.yaml", "slam_map.pgm", slam_map);
  // room-type map in the navigation map's geometry (row 0 = smallest y)
  const std::size_t H = static_cast<std::size_t>(nav.height), W = static_cast<std::size_t>(nav.width);
  std::vector<float> rt(H * W * kRoomTypes, 1.0f / kRoomTypes);
  std::vector<std::uint8_t> seen(H * W, 0);
  const double res = nav.resolution;
  for (std::size_t r = 0; r < H; ++r)
    for (std::size_t c = 0; c < W; ++c) {
      const double x = nav.origin_x + (c + 0.5) * res, y = nav.origin_y + (r + 0.5) * res;
      const int ix = static_cast<int>(std::floor(x / maps.room_types.resolution()));
      const int iy = static_cast<int>(std::floor(y / maps.room_types.resolution()));
      if (maps.room_types.seenCount(ix, iy) == 0) continue;
      seen[r * W + c] = 1;
      const std::vector<float> d = maps.room_types.distribution(ix, iy);
      std::copy(d.begin(), d.end(), rt.begin() + (r * W + c) * kRoomTypes);
    }
  writeNpy(dir + "/room_types.npy", rt, {H, W, static_cast<std::size_t>(kRoomTypes)});
  writeNpy(dir + "/room_types_seen.npy", seen, {H, W});
  // object cells: Eq. 5.6, object map value times the OctoMap's P(occ) (0.5, the OctoMap
  // prior, where the tree knows nothing)
  std::vector<float> objects;
  const double res3 = octo_resolution;
  for (int o = 0; o < kObjectClasses; ++o)
    maps.objects.map(o).forEach([&](const VoxelKey& k, double v) {
      const Point3 c = voxelCentre(k, res3);
      double p_occ = maps.octo.occupancy(c.x, c.y, c.z);
      if (p_occ < 0.0) p_occ = 0.5;
      objects.insert(objects.end(), {static_cast<float>(c.x), static_cast<float>(c.y),
                                     static_cast<float>(c.z), static_cast<float>(o),
                                     static_cast<float>(objectProbability(v, p_occ))});
    });
  writeNpy(dir + "/object_cells.npy", objects, {objects.size() / 5, 5});
  // the value of a cell no sample touched (the prior of Eq. 5.3), for scoring every voxel
  std::ostringstream om;
  om.precision(9);
  om << "prior: " << maps.objects.map(0).prior() << "\nresolution: " << octo_resolution << "\n";
  writeFileAtomic(dir + "/object_maps.yaml", om.str());
  // occupied leaves, expanded to the OctoMap resolution
  std::vector<float> voxels;
  maps.octo.forEachOccupiedLeaf(1e9, [&](double x, double y, double z, double size, double p) {
    const int n = std::max(1, static_cast<int>(std::lround(size / res3)));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          voxels.insert(voxels.end(),
                        {static_cast<float>(x - 0.5 * size + (i + 0.5) * res3),
                         static_cast<float>(y - 0.5 * size + (j + 0.5) * res3),
                         static_cast<float>(z - 0.5 * size + (k + 0.5) * res3), static_cast<float>(p)});
  });
  writeNpy(dir + "/occupied_voxels.npy", voxels, {voxels.size() / 4, 4});
  std::ostringstream dy;
  dy.precision(9);
  dy << "doorways:";
  if (maps.doorways.doorways().empty()) dy << " []";
  dy << "\n";
  for (const Doorway& d : maps.doorways.doorways())
    dy << "  - {id: " << d.id << ", x: " << d.pose.x << ", y: " << d.pose.y << ", yaw: " << d.pose.theta
       << ", detections: " << d.detections << "}\n";
  writeFileAtomic(dir + "/doorways.yaml", dy.str());
  std::ostringstream tr;
  tr.precision(9);
  tr << "stamp,x,y,yaw\n";
  for (const slam::TrajectoryNode* n : room.slam().trajectory(best))
    tr << n->stamp << "," << n->pose.x << "," << n->pose.y << "," << n->pose.theta << "\n";
  writeFileAtomic(dir + "/trajectory.csv", tr.str());
}

}  // namespace

void MappingPipeline::writeOutputDirectory(const std::string& dir) const {
  std::lock_guard<std::mutex> lock(mutex_);
  makeDirectory(dir);
  if (!mapper_ || !mapper_->initialized())
    throw std::runtime_error("no scan was processed: nothing to write");
  const double res3 = options_.mapping.octo.resolution;
  writeRoomOutput(mapper_->currentMapper(), res3, dir);
  // every visited room's maps in its own frame, for scoring the hybrid map room by room
  makeDirectory(dir + "/rooms");
  std::ostringstream ry;
  ry << "current_room: " << mapper_->currentRoom() << "\nvisited_rooms:";
  int visited = 0;
  for (const hybrid_map::Room& r : mapper_->topology().rooms()) {
    const RoomMapper* m = r.visited ? mapper_->roomMapper(r.id) : nullptr;
    if (!m) continue;
    writeRoomOutput(*m, res3, dir + "/rooms/room_" + std::to_string(r.id));
    ry << "\n  - " << r.id;
    ++visited;
  }
  if (visited == 0) ry << " []";
  ry << "\n";
  writeFileAtomic(dir + "/rooms/rooms.yaml", ry.str());
}

}  // namespace mapping
}  // namespace aos
