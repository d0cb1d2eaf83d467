#!/usr/bin/env python3
"""Test helper for slam_node_bad_odometry.test: relays a bag's tf (played remapped to
``tf_in``) to /tf with a deterministic systematic error on odom -> base_link
(slam_bag_common.OdometryCorruption, parameters ~scale and ~drift [rad/m]); every other
transform passes unchanged."""
import math

import rospy
from tf2_msgs.msg import TFMessage

from slam_bag_common import OdometryCorruption, pose_of


def main():
    rospy.init_node("odometry_corruptor")
    corrupt = OdometryCorruption(rospy.get_param("~scale", 1.0), rospy.get_param("~drift", 0.0))
    odom = rospy.get_param("~odom_frame", "odom")
    base = rospy.get_param("~base_frame", "base_link")
    pub = rospy.Publisher("/tf", TFMessage, queue_size=100)

    def relay(msg):
        for t in msg.transforms:
            if t.header.frame_id.lstrip("/") == odom and t.child_frame_id.lstrip("/") == base:
                x, y, th = corrupt(pose_of(t))
                t.transform.translation.x, t.transform.translation.y = x, y
                t.transform.rotation.x = t.transform.rotation.y = 0.0
                t.transform.rotation.z, t.transform.rotation.w = math.sin(th / 2), math.cos(th / 2)
        pub.publish(msg)

    # a queue long enough that no increment is lost (the error is a chain over all of them)
    rospy.Subscriber("tf_in", TFMessage, relay, queue_size=1000, tcp_nodelay=True)
    rospy.spin()


if __name__ == "__main__":
    main()
