// slam_node: parses options and spins; everything else is in slam_node.cpp.
#include <stdexcept>

#include <ros/ros.h>

#include "slam_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "slam_node");
  // Handles outlive the node so that rosconsole still runs when the constructor throws.
  ros::NodeHandle nh, private_nh("~");
  try {
    aos::slam::SlamNode node(nh, private_nh);
    node.spin();
  } catch (const std::invalid_argument& e) {
    ROS_FATAL("slam_node: bad parameter: %s", e.what());
    return 1;
  }
  return 0;
}
