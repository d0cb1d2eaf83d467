"""scan_filter node (thesis 6.2): /scan -> /scan_filtered for the mapping.

Parameters: ``~config`` (default config/perception.yaml, section ``scan_filter``) and
private overrides of its fields (``~trim_deg_each_side``, ``~max_range_every_nth``).
A scan the core rejects (bad angle_min, increment or range_max, empty or too short for
the trim) is dropped and counted as ``bad_scan`` on ``/diagnostics`` (status
``scan_filter``, with a throttled warning); NaN/inf beams are handled by the core
(ignored, or range_max every fifth scan).
"""
from __future__ import annotations

import rospy
from sensor_msgs.msg import LaserScan

from active_object_search import config_path
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.perception.msg_conversion import filtered_scan_message
from active_object_search.perception.options import options_from
from active_object_search.perception.scan_filter import ScanFilterOptions, filter_scan


class ScanFilterNode:
    def __init__(self) -> None:
        cfg = rospy.get_param("~config", config_path("perception.yaml"))
        self.options = options_from(ScanFilterOptions, cfg, "scan_filter",
                                    rospy.get_param("~", {}))
        self.count = 0
        self.drops = DropCounter("scan_filter", ("bad_scan",))
        self.pub = rospy.Publisher("scan_filtered", LaserScan, queue_size=5)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=5)
        rospy.loginfo("scan_filter: %s", self.options)

    def on_scan(self, msg: LaserScan) -> None:
        index = self.count
        self.count += 1
        try:
            out = filter_scan(msg.ranges, msg.angle_min, msg.angle_increment,
                              msg.range_min, msg.range_max, index, self.options)
        except ValueError as err:
            self.drops.drop("bad_scan", err)
            return
        res = filtered_scan_message(msg, out)
        self.pub.publish(res)


def main() -> None:
    rospy.init_node("scan_filter")
    ScanFilterNode()
    rospy.spin()
