#include "mapping_node.h"

#include <cmath>
#include <stdexcept>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>

#include "active_object_search/hybrid_mapper/map_store.h"
#include "active_object_search/mapping/detection_ranges.h"
#include "active_object_search/slam/slam_options.h"
#include "ros_conversion.h"

namespace aos {
namespace mapping {
namespace {

std::string xmlToString(XmlRpc::XmlRpcValue& v, const std::string& name) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char b[64];
      std::snprintf(b, sizeof b, "%.17g", static_cast<double>(v));
      return b;
    }
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "1" : "0";
    case XmlRpc::XmlRpcValue::TypeString: return static_cast<std::string>(v);
    default: throw std::invalid_argument("parameter " + name + " must be a number or a string");
  }
}

/// ~detection_ranges (config/detection_ranges.yaml loaded into the private namespace): a
/// struct class name -> struct {near, far}; the checks are setDetectionRanges'.
void readDetectionRanges(const ros::NodeHandle& pnh, const std::string& object_classes,
                         MappingNodeOptions* o) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam("detection_ranges", v)) return;
  const std::string param = "~detection_ranges";
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::invalid_argument("parameter " + param + " must be a dictionary class: {near, far}");
  DetectionRangeTable table;
  for (auto& entry : v) {
    const std::string where = param + "/" + entry.first;
    if (entry.second.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw std::invalid_argument("parameter " + where + " must be a dictionary {near, far}");
    auto& keys = table[entry.first];
    for (auto& kv : entry.second) {
      XmlRpc::XmlRpcValue& x = kv.second;
      if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) keys[kv.first] = static_cast<double>(x);
      else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) keys[kv.first] = static_cast<int>(x);
      else throw std::invalid_argument("parameter " + where + "/" + kv.first + " must be a number");
    }
  }
  setDetectionRanges(&o->mapping.object, table, readObjectClassNames(object_classes), param);
  std::string names;
  for (const auto& kv : table) names += (names.empty() ? "" : ", ") + kv.first;
  ROS_INFO("mapping_node: detection ranges of the object maps' misses for %s", names.c_str());
}

}  // namespace

MappingNodeOptions readMappingNodeOptions(const ros::NodeHandle& pnh) {
  MappingNodeOptions o;
  o.room_type_model = std::string(AOS_SOURCE_DIR) + "/data/kb/room_type_sensor_model.csv";
  o.slam.matcher.max_urange = 80.0;  // slam_gmapping's default, cut to maxRange at the first scan
  std::map<std::string, std::map<std::string, std::string>> yaml;
  for (const char* section : {"mapping", "mapping_node", "mapping_slam", "map_switch", "topology", "room_attributes"}) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam(section, v)) continue;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw std::invalid_argument(std::string("parameter ~") + section + " must be a dictionary");
    for (auto& kv : v) yaml[section][kv.first] = xmlToString(kv.second, std::string(section) + "/" + kv.first);
  }
  applyYaml(yaml, &o);
  // single private parameters override the sections
  XmlRpc::XmlRpcValue kb;
  if (pnh.getParam("knowledge_base", kb)) o.knowledge_base = xmlToString(kb, "knowledge_base");
  for (const char* name : {"base_frame", "odom_frame", "map_frame", "room_type_model",
                           "cloud_interval", "vision_interval", "map_update_interval",
                           "transform_publish_period", "tf_delay"}) {
    XmlRpc::XmlRpcValue v;
    if (pnh.getParam(name, v)) setNodeOption(&o, name, xmlToString(v, name));
  }
  readDetectionRanges(pnh, std::string(AOS_SOURCE_DIR) + "/data/coco_classes.txt", &o);
  int particles;
  if (pnh.getParam("particles", particles)) setMappingOption(&o.mapping, "particles", particles);
  int seed;
  if (pnh.getParam("seed", seed)) o.slam.seed = static_cast<std::uint64_t>(seed);
  for (const std::string& name : slam::slamOptionNames()) {
    if (name == "particles") continue;
    double v;
    if (!pnh.getParam(name, v)) continue;
    slam::setSlamOption(&o.slam, name, v);
    if (name == "maxRange") o.max_range_set = true;
  }
  return o;
}

template <typename M, typename F>
void MappingNode::subscribe(Input<M>* in, const std::string& topic, F callback) {
  in->sub = std::make_unique<message_filters::Subscriber<M>>(nh_, topic, 5);
  in->filter = std::make_unique<tf2_ros::MessageFilter<M>>(*in->sub, tf_buffer_,
                                                           options_.odom_frame, 10, nh_);
  in->filter->registerCallback(callback);
  in->filter->registerFailureCallback(
      [this, topic](const typename M::ConstPtr& m, tf2_ros::filter_failure_reasons::FilterFailureReason) {
        const std::size_t n = pipeline_.drop("no_tf");
        ROS_WARN_THROTTLE(5.0, "mapping_node: no tf %s -> %s at a %s message's stamp %.3f, dropped "
                          "(%zu so far)", options_.odom_frame.c_str(), m->header.frame_id.c_str(),
                          topic.c_str(), m->header.stamp.toSec(), n);
      });
}

MappingNode::MappingNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), options_(readMappingNodeOptions(private_nh)),
      pipeline_(options_), tf_listener_(tf_buffer_) {
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  slam_map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("mapping/slam_map", 1, true);
  doorways_pub_ = nh_.advertise<geometry_msgs::PoseArray>("mapping/doorways", 1, true);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  transition_pub_ = nh_.advertise<active_object_search::RoomTransition>("mapping/room_transition", 10);
  doorway_found_pub_ = nh_.advertise<active_object_search::DoorwayMsg>("mapping/doorway_found", 10);
  subscribe(&scan_in_, "scan_filtered", [this](const sensor_msgs::LaserScan::ConstPtr& m) {
    pipeline_.handleScan(*m, tf_buffer_);
    if (!services_advertised_ && pipeline_.initialized()) advertiseServices();
    publishEvents();
  });
  subscribe(&cloud_in_, "main_camera/depth_registered/points",
            [this](const sensor_msgs::PointCloud2::ConstPtr& m) { cloudCallback(m); });
  subscribe(&vision_in_, "vision/result",
            [this](const active_object_search::VisionResult::ConstPtr& m) {
              pipeline_.handleVision(*m, tf_buffer_);
            });
  subscribe(&doorway_in_, "door_detection/doorways",
            [this](const geometry_msgs::PoseArray::ConstPtr& m) {
              pipeline_.handleDoorways(*m, tf_buffer_);
              publishEvents();
            });
  task_sub_ = nh_.subscribe("current_high_level_task", 1, &MappingNode::taskCallback, this);
  explored_sub_ = nh_.subscribe("exploration_finished", 10, &MappingNode::exploredCallback, this);
  // save and restore (docs/hybrid_map.md): ~save / ~load at any time (refused with a reason
  // before the first scan), ~load_on_start loads ~map_dir at the first scan
  auto save_opts = ros::AdvertiseServiceOptions::create<active_object_search::MapDirectory>(
      "save",
      [this](active_object_search::MapDirectory::Request& req,
             active_object_search::MapDirectory::Response& res) { return saveService(req, res); },
      ros::VoidConstPtr(), &service_queue_);
  save_srv_ = private_nh_.advertiseService(save_opts);
  auto load_opts = ros::AdvertiseServiceOptions::create<active_object_search::MapDirectory>(
      "load",
      [this](active_object_search::MapDirectory::Request& req,
             active_object_search::MapDirectory::Response& res) { return loadService(req, res); },
      ros::VoidConstPtr(), &service_queue_);
  load_srv_ = private_nh_.advertiseService(load_opts);
  const std::string map_dir = mapDirectory("");
  bool load_on_start = !map_dir.empty();
  private_nh_.param("load_on_start", load_on_start, load_on_start);
  if (load_on_start && !map_dir.empty()) {
    if (hybrid_mapper::hasSavedMap(map_dir)) {
      pipeline_.loadAtFirstScan(map_dir);
      ROS_INFO("mapping_node: the saved map in %s is loaded at the first scan", map_dir.c_str());
    } else {
      ROS_INFO("mapping_node: no saved map in %s yet: a new map", map_dir.c_str());
    }
  }
  double autosave_period = 0.0;
  private_nh_.param("autosave_period", autosave_period, 0.0);
  if (!std::isfinite(autosave_period) || autosave_period < 0.0)
    throw std::invalid_argument("parameter ~autosave_period must be >= 0 (0: off)");
  if (autosave_period > 0.0) {
    if (map_dir.empty()) throw std::invalid_argument("parameter ~autosave_period needs ~map_dir");
    ros::TimerOptions ao(ros::Duration(autosave_period),
                         [this](const ros::TimerEvent& e) { autosave(e); }, &service_queue_);
    autosave_timer_ = nh_.createTimer(ao);
    ROS_INFO("mapping_node: the map is saved to %s every %.1f s", map_dir.c_str(), autosave_period);
  }
  service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
  service_spinner_->start();
  cloud_thread_ = std::thread([this] { cloudThread(); });
  map_timer_ = nh_.createTimer(ros::Duration(std::max(options_.map_update_interval, 0.05)),
                               &MappingNode::publishMaps, this);
  // map -> odom and /diagnostics from their own queue and thread (slam_gmapping #86)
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
  ROS_INFO("mapping_node: %d particles, 3D %.2f m voxels, clouds every %.2f s, vision every %.2f s",
           options_.mapping.particles, options_.mapping.octo.resolution, options_.cloud_interval,
           options_.vision_interval);
}

MappingNode::~MappingNode() {
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    stop_ = true;
  }
  slot_cv_.notify_all();
  if (cloud_thread_.joinable()) cloud_thread_.join();
}

void MappingNode::spin() { ros::spin(); }

void MappingNode::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    slot_ = cloud;  // a cloud still waiting is replaced: the 3D mapping is busy (6.5.2)
  }
  slot_cv_.notify_one();
}

void MappingNode::cloudThread() {
  while (true) {
    sensor_msgs::PointCloud2::ConstPtr cloud;
    {
      std::unique_lock<std::mutex> lock(slot_mutex_);
      slot_cv_.wait(lock, [this] { return stop_ || slot_; });
      if (stop_) return;
      cloud.swap(slot_);
    }
    if (auto job = pipeline_.prepareCloud(*cloud, tf_buffer_)) pipeline_.integrateCloud(*job);
  }
}

void MappingNode::publishMaps(const ros::TimerEvent&) {
  if (!pipeline_.initialized() || pipeline_.scans() == published_scans_) return;
  publishMapsNow();
}

void MappingNode::publishMapsNow() {
  if (!pipeline_.initialized()) return;
  std::lock_guard<std::mutex> lock(publish_mutex_);
  published_scans_ = pipeline_.scans();
  const ros::Time stamp = ros::Time::now();
  map_pub_.publish(pipeline_.navigationMap(stamp));
  slam_map_pub_.publish(pipeline_.slamMap(stamp));
  doorways_pub_.publish(pipeline_.doorways(stamp));
}

void MappingNode::advertiseServices() {
  // only once the first scan made room 0: a planner that waits for the service then finds a
  // map to plan on instead of a rejection
  services_advertised_ = true;
  auto topo_opts = ros::AdvertiseServiceOptions::create<active_object_search::TopologicalMap>(
      "mapping/topological_map",
      [this](active_object_search::TopologicalMap::Request& req,
             active_object_search::TopologicalMap::Response& res) {
        return topologicalMapService(req, res);
      },
      ros::VoidConstPtr(), &service_queue_);
  topological_map_srv_ = nh_.advertiseService(topo_opts);
  auto opm_opts = ros::AdvertiseServiceOptions::create<active_object_search::ObjectProbabilityMap>(
      "mapping/object_probability_map",
      [this](active_object_search::ObjectProbabilityMap::Request& req,
             active_object_search::ObjectProbabilityMap::Response& res) {
        return objectProbabilityMapService(req, res);
      },
      ros::VoidConstPtr(), &service_queue_);
  object_probability_map_srv_ = nh_.advertiseService(opm_opts);
  ROS_INFO("mapping_node: first scan processed, services mapping/topological_map and "
           "mapping/object_probability_map offered");
}

void MappingNode::publishEvents() {
  const auto transitions = pipeline_.takeRoomTransitions();
  const auto found = pipeline_.takeDoorwaysFound();
  // the new room's maps and doorways first, so a planner that reacts to the transition
  // already has them (all latched)
  if (!transitions.empty() || !found.empty()) publishMapsNow();
  for (const auto& t : transitions) transition_pub_.publish(t);
  for (const auto& d : found) doorway_found_pub_.publish(d);
}

void MappingNode::taskCallback(const active_object_search::HighLevelTaskGoal::ConstPtr& task) {
  const bool block = task->type == active_object_search::HighLevelTaskGoal::EXPLORE;  // 6.5.2
  if (block == pipeline_.blockDoorways()) return;
  pipeline_.setBlockDoorways(block);
  publishMapsNow();
}

void MappingNode::exploredCallback(const std_msgs::Int16::ConstPtr& room) {
  pipeline_.setExplored(room->data);
}

bool MappingNode::topologicalMapService(active_object_search::TopologicalMap::Request& req,
                                        active_object_search::TopologicalMap::Response& res) {
  res = pipeline_.answerTopologicalMap(req.object_id);
  if (!res.ok) ROS_WARN_THROTTLE(5.0, "mapping_node: topological_map rejected: %s", res.message.c_str());
  return true;
}

bool MappingNode::objectProbabilityMapService(active_object_search::ObjectProbabilityMap::Request& req,
                                              active_object_search::ObjectProbabilityMap::Response& res) {
  res = pipeline_.answerObjectProbabilityMap(req.room_id, req.object_id);
  if (!res.ok)
    ROS_WARN_THROTTLE(5.0, "mapping_node: object_probability_map rejected: %s", res.message.c_str());
  return true;
}

std::string MappingNode::mapDirectory(const std::string& requested) const {
  if (!requested.empty()) return requested;
  std::string dir;
  private_nh_.getParam("map_dir", dir);
  return dir;
}

bool MappingNode::saveService(active_object_search::MapDirectory::Request& req,
                              active_object_search::MapDirectory::Response& res) {
  directoryService(req, res, "not saved (the previous map directory is kept): ",
                   [this](const std::string& dir) { return pipeline_.saveMap(dir); });
  return true;
}

bool MappingNode::loadService(active_object_search::MapDirectory::Request& req,
                              active_object_search::MapDirectory::Response& res) {
  if (directoryService(req, res, "not loaded (the current map is kept): ",
                       [this](const std::string& dir) { return pipeline_.loadMap(dir); }))
    publishMapsNow();  // the loaded room's /map, /mapping/slam_map and /mapping/doorways
  return true;
}

bool MappingNode::directoryService(const active_object_search::MapDirectory::Request& req,
                                   active_object_search::MapDirectory::Response& res,
                                   const std::string& failed,
                                   const std::function<std::string(const std::string&)>& action) {
  const std::string dir = mapDirectory(req.directory);
  res.success = false;
  if (dir.empty()) {
    res.message = "no directory: give one or set ~map_dir";
    return false;
  }
  try {
    res.message = action(dir);
    res.success = true;
    ROS_INFO("mapping_node: %s", res.message.c_str());
  } catch (const std::exception& e) {
    res.message = failed + e.what();
    ROS_ERROR("mapping_node: %s", res.message.c_str());
  }
  return res.success;
}

void MappingNode::autosave(const ros::TimerEvent&) {
  if (!pipeline_.initialized()) return;
  const std::string dir = mapDirectory("");
  if (dir.empty()) return;
  try {
    // saved outside the logging macro: ROS_DEBUG evaluates its arguments only when debug
    // output is on, so the map was never saved at the default level (fault_benchmark's
    // kill_mapping run: the respawned node found no saved map)
    const std::string summary = pipeline_.saveMap(dir);
    ROS_DEBUG("mapping_node: autosave: %s", summary.c_str());
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(60.0, "mapping_node: autosave failed (the previous map directory is kept): %s",
                       e.what());
  }
}

void MappingNode::publishTransform(const ros::TimerEvent&) {
  if (ros::Time::now().isZero()) return;  // before /clock
  // never waits on the mapper: a stopped map -> odom made move_base_server drop one scan
  // in ten (no tf at the scan's stamp) during whole searches
  const std::optional<slam::Pose2> map_to_odom = pipeline_.mapToOdomNonBlocking();
  if (!map_to_odom) return;  // before the first scan
  geometry_msgs::TransformStamped t;
  t.transform = slam::toTransform(*map_to_odom);
  t.header.frame_id = options_.map_frame;
  t.child_frame_id = options_.odom_frame;
  t.header.stamp = ros::Time::now() + ros::Duration(options_.tf_delay);
  if (t.header.stamp <= last_tf_stamp_) return;  // sim time: the timer can fire twice a tick
  last_tf_stamp_ = t.header.stamp;
  tf_broadcaster_.sendTransform(t);
}

void MappingNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostic_msgs::DiagnosticArray msg;
  msg.header.stamp = ros::Time::now();
  const std::map<std::string, std::size_t> drops = pipeline_.drops();
  msg.status.push_back(slam::dropStatus(ros::this_node::getName(), drops, reported_drops_));
  reported_drops_ = drops;
  for (const auto& kv : pipeline_.infoCounts()) {  // normal, reported without a WARN
    diagnostic_msgs::KeyValue k;
    k.key = kv.first;
    k.value = std::to_string(kv.second);
    msg.status.back().values.push_back(k);
  }
  diagnostics_pub_.publish(msg);
}

}  // namespace mapping
}  // namespace aos
