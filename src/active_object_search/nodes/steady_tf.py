"""A tf2_ros Buffer whose waiting lookups survive the sim clock jumping back.

``tf2_ros.Buffer.can_transform`` waits for a transform by polling with ``rospy.sleep``,
which raises ``ROSTimeMovedBackwardsException`` when ``/clock`` goes back (a looped bag,
issue 17's ``clock_jump``). Every ``lookup_transform`` with a timeout goes through it, so the
exception came out of the callers' ``except tf2_ros.TransformException`` and ended the
callback with a traceback (fault_benchmark clock_jump at fae323b: vision's ``on_cloud``).
Here the wait ends instead, and the lookup answers from what the buffer holds: a missing
transform raises the usual tf2 exception, which each node counts as the drop it documents.
"""
from __future__ import annotations

import rospy
import tf2_ros


class SteadyBuffer(tf2_ros.Buffer):
    """``tf2_ros.Buffer`` for the nodes; ``time_jumps`` counts the waits ended by a jump."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.time_jumps = 0

    def can_transform(self, target_frame, source_frame, time, timeout=rospy.Duration(0.0),
                      return_debug_tuple=False):
        try:
            return super().can_transform(target_frame, source_frame, time, timeout,
                                         return_debug_tuple)
        except rospy.exceptions.ROSTimeMovedBackwardsException:
            self.time_jumps += 1
            core = self.can_transform_core(target_frame, source_frame, time)
            return core if return_debug_tuple else core[0]

    def can_transform_full(self, target_frame, target_time, source_frame, source_time,
                           fixed_frame, timeout=rospy.Duration(0.0), return_debug_tuple=False):
        try:
            return super().can_transform_full(target_frame, target_time, source_frame,
                                              source_time, fixed_frame, timeout,
                                              return_debug_tuple)
        except rospy.exceptions.ROSTimeMovedBackwardsException:
            self.time_jumps += 1
            core = self.can_transform_full_core(target_frame, target_time, source_frame,
                                                source_time, fixed_frame)
            return core if return_debug_tuple else core[0]
