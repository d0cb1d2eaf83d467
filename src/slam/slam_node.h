// slam_node: the RBPF SLAM behind slam_gmapping's ROS interface (only ROS plumbing here;
// conversions in ros_conversion.*, the filter in the aos_slam library).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <message_filters/subscriber.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "active_object_search/slam/rbpf_slam.h"

namespace aos {
namespace slam {

/// Node-level options, read once from the private namespace (slam_gmapping's names).
struct SlamNodeOptions {
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  std::string map_frame = "map";
  double map_update_interval = 5.0;       ///< [s] between map publications
  double transform_publish_period = 0.05; ///< [s]; 0 disables the map -> odom timer
  double tf_delay = 0.05;                 ///< map -> odom stamped this far ahead [s]
  double occ_thresh = 0.25;               ///< occupancy above this -> 100
  int throttle_scans = 1;                 ///< process every n-th scan
  bool max_range_set = false;             ///< maxRange given; else range_max - 0.01
  SlamOptions slam;
};

SlamNodeOptions readSlamNodeOptions(const ros::NodeHandle& private_nh);

class SlamNode {
 public:
  SlamNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  /// Spins the scan / service queue until shutdown (the tf timer has its own thread).
  void spin();

 private:
  void scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan);
  bool initialize(const sensor_msgs::LaserScan& scan);
  void publishMap(const ros::Time& stamp);
  void publishTransform(const ros::TimerEvent&);
  bool mapService(nav_msgs::GetMap::Request& req, nav_msgs::GetMap::Response& res);

  ros::NodeHandle nh_, private_nh_;
  SlamNodeOptions options_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  // Scans wait in the filter until odom -> laser at their stamp is known (no blocking
  // tf waits, which would hang once a bag's /clock stops).
  std::unique_ptr<message_filters::Subscriber<sensor_msgs::LaserScan>> scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;
  ros::Publisher map_pub_, metadata_pub_;
  ros::ServiceServer map_srv_;
  ros::CallbackQueue tf_queue_;
  std::unique_ptr<ros::AsyncSpinner> tf_spinner_;
  ros::Timer tf_timer_;

  std::unique_ptr<RbpfSlam> slam_;
  std::size_t beams_ = 0;
  double angle_min_ = 0.0, angle_increment_ = 0.0, range_max_ = 0.0;
  bool upside_down_ = false;
  double no_return_range_ = 0.0;
  std::size_t scan_count_ = 0;
  /// Counted drops by reason, published on /diagnostics (scan thread writes, timer reads).
  std::size_t drop(const std::string& reason, std::size_t n = 1);
  void publishDiagnostics(const ros::TimerEvent&);
  std::mutex drops_mutex_;
  std::map<std::string, std::size_t> drops_, reported_drops_;
  std::size_t ignored_beams_ = 0;  // invalid beams, expected after scan_filter (6.2)
  ros::Publisher diagnostics_pub_;
  ros::Timer diagnostics_timer_;
  bool got_map_ = false;
  ros::Time last_map_update_;
  nav_msgs::OccupancyGrid map_;

  std::mutex transform_mutex_;
  Pose2 map_to_odom_;
  ros::Time last_tf_stamp_;  // only touched by the tf timer thread
};

}  // namespace slam
}  // namespace aos
