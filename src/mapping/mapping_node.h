// mapping_node: SLAM, the semantic room maps and the hybrid map behind ROS (DESIGN.md
// section 9). Only ROS plumbing here: every message goes through a tf2_ros::MessageFilter
// into the MappingPipeline (mapping_pipeline.*), the 3D mapping runs in its own thread
// behind a one-slot buffer (6.5.2), map -> odom and /diagnostics go out from their own
// timer thread, the two services are answered from a third queue and thread.
#pragma once

#include <condition_variable>
#include <map>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include <geometry_msgs/PoseArray.h>
#include <message_filters/subscriber.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <std_msgs/Int16.h>

#include "active_object_search/HighLevelTaskGoal.h"
#include "active_object_search/MapDirectory.h"
#include "active_object_search/ObjectProbabilityMap.h"
#include "active_object_search/TopologicalMap.h"
#include "active_object_search/VisionResult.h"
#include "mapping_pipeline.h"

namespace aos {
namespace mapping {

/// Options from the private namespace: the sections of config/mapping.yaml loaded there
/// (~mapping, ~mapping_node, ~mapping_slam), ~detection_ranges (config/detection_ranges.yaml,
/// names through data/coco_classes.txt), then single private parameters (~particles,
/// frames, slam_gmapping names). std::invalid_argument naming a bad one.
MappingNodeOptions readMappingNodeOptions(const ros::NodeHandle& private_nh);

class MappingNode {
 public:
  MappingNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~MappingNode();
  void spin();

 private:
  template <typename M>
  struct Input {
    std::unique_ptr<message_filters::Subscriber<M>> sub;
    std::unique_ptr<tf2_ros::MessageFilter<M>> filter;
  };
  template <typename M, typename F>
  void subscribe(Input<M>* in, const std::string& topic, F callback);

  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud);
  void cloudThread();
  void publishMaps(const ros::TimerEvent&);
  /// The current room's /map, /mapping/slam_map and /mapping/doorways now.
  void publishMapsNow();
  /// Room transitions and new doorways the last input produced.
  void publishEvents();
  void advertiseServices();
  void taskCallback(const active_object_search::HighLevelTaskGoal::ConstPtr& task);
  void exploredCallback(const std_msgs::Int16::ConstPtr& room);
  bool topologicalMapService(active_object_search::TopologicalMap::Request& req,
                             active_object_search::TopologicalMap::Response& res);
  bool objectProbabilityMapService(active_object_search::ObjectProbabilityMap::Request& req,
                                   active_object_search::ObjectProbabilityMap::Response& res);
  /// ~save / ~load (docs/hybrid_map.md "Save and restore"); an empty request directory
  /// means ~map_dir, read at each call.
  bool saveService(active_object_search::MapDirectory::Request& req,
                   active_object_search::MapDirectory::Response& res);
  bool loadService(active_object_search::MapDirectory::Request& req,
                   active_object_search::MapDirectory::Response& res);
  /// ~save / ~load: runs `action` on the request's directory (or ~map_dir), fills `res`
  /// (`failed` + the error when it throws); true when it succeeded.
  bool directoryService(const active_object_search::MapDirectory::Request& req,
                        active_object_search::MapDirectory::Response& res, const std::string& failed,
                        const std::function<std::string(const std::string&)>& action);
  std::string mapDirectory(const std::string& requested) const;
  void autosave(const ros::TimerEvent&);
  void publishTransform(const ros::TimerEvent&);
  void publishDiagnostics(const ros::TimerEvent&);

  ros::NodeHandle nh_, private_nh_;
  MappingNodeOptions options_;
  MappingPipeline pipeline_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  Input<sensor_msgs::LaserScan> scan_in_;
  Input<sensor_msgs::PointCloud2> cloud_in_;
  Input<active_object_search::VisionResult> vision_in_;
  Input<geometry_msgs::PoseArray> doorway_in_;
  ros::Publisher map_pub_, slam_map_pub_, doorways_pub_, diagnostics_pub_;
  ros::Publisher transition_pub_, doorway_found_pub_;
  ros::Subscriber task_sub_, explored_sub_;
  // the services on their own queue and thread (a long answer never holds up mapping)
  ros::CallbackQueue service_queue_;
  ros::ServiceServer topological_map_srv_, object_probability_map_srv_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;
  ros::ServiceServer save_srv_, load_srv_;  // on service_queue_ too
  ros::Timer autosave_timer_;               // ~autosave_period, on service_queue_
  bool services_advertised_ = false;  // scan callback only
  // the queue outlives the timers on it (members go in reverse order)
  ros::CallbackQueue tf_queue_;
  std::unique_ptr<ros::AsyncSpinner> tf_spinner_;
  ros::Timer map_timer_, tf_timer_, diagnostics_timer_;
  ros::Time last_tf_stamp_;
  std::map<std::string, std::size_t> reported_drops_;
  std::size_t published_scans_ = 0;
  std::mutex publish_mutex_;  // publishMapsNow from the callbacks and the timer

  // the one-slot buffer of the 3D thread: a newer cloud replaces a waiting one
  std::mutex slot_mutex_;
  std::condition_variable slot_cv_;
  sensor_msgs::PointCloud2::ConstPtr slot_;
  bool stop_ = false;
  std::thread cloud_thread_;
};

}  // namespace mapping
}  // namespace aos
