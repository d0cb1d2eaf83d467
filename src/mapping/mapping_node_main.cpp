// mapping_node: parses options, spins (docs/mapping.md).
#include <stdexcept>

#include <ros/ros.h>

#include "mapping_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mapping_node");
  ros::NodeHandle nh, pnh("~");
  try {
    aos::mapping::MappingNode node(nh, pnh);
    node.spin();
  } catch (const std::exception& e) {
    // bad parameters (named in the message), an unreadable sensor model file
    ROS_FATAL("mapping_node: %s", e.what());
    return 1;
  }
  return 0;
}
