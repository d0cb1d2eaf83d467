"""SteadyBuffer (nodes/steady_tf.py): a lookup that waits for a transform while /clock
jumps back (issue 17's clock_jump) ends its wait and raises the tf2 exception the nodes
count, not rospy's ROSTimeMovedBackwardsException (vision's on_cloud died with it in
fault_benchmark at fae323b). The plain tf2_ros.Buffer is run beside it to show the fault."""
import pytest
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from active_object_search.nodes.steady_tf import SteadyBuffer


@pytest.fixture
def clock_jumps_back(monkeypatch):
    """Sim time at 31 s, and every sleep meets /clock going back (as rospy.sleep does)."""
    monkeypatch.setattr(rospy.Time, "now", staticmethod(lambda: rospy.Time(31.0)))

    def sleep(_duration):
        raise rospy.exceptions.ROSTimeMovedBackwardsException(30.0)
    monkeypatch.setattr(rospy, "sleep", sleep)


def odom_to_base(buffer, stamp, x):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = "odom", "base_footprint"
    t.header.stamp = rospy.Time(stamp)
    t.transform.translation.x = x
    t.transform.rotation.w = 1.0
    buffer.set_transform(t, "test")


def test_the_plain_buffer_raises_the_time_jump(clock_jumps_back):
    plain = tf2_ros.Buffer(rospy.Duration(10.0), debug=False)
    odom_to_base(plain, 30.0, 1.0)
    with pytest.raises(rospy.exceptions.ROSTimeMovedBackwardsException):
        plain.lookup_transform("odom", "base_footprint", rospy.Time(30.5), rospy.Duration(0.1))


def test_a_lookup_waiting_across_the_jump_raises_the_tf2_exception(clock_jumps_back):
    b = SteadyBuffer(rospy.Duration(10.0), debug=False)
    odom_to_base(b, 30.0, 1.0)
    # 0.5 s after the latest transform: extrapolation, as a lookup without the wait says
    with pytest.raises(tf2_ros.ExtrapolationException):
        b.lookup_transform("odom", "base_footprint", rospy.Time(30.5), rospy.Duration(0.1))
    with pytest.raises(tf2_ros.LookupException):
        b.lookup_transform("odom", "camera", rospy.Time(30.0), rospy.Duration(0.1))
    assert b.time_jumps == 2
    assert not b.can_transform("odom", "base_footprint", rospy.Time(30.5), rospy.Duration(0.1))
    assert b.time_jumps == 3
    # what the buffer holds is still answered, the wait cut short or not
    odom_to_base(b, 31.0, 2.0)
    t = b.lookup_transform("odom", "base_footprint", rospy.Time(30.5), rospy.Duration(0.1))
    assert t.transform.translation.x == pytest.approx(1.5)   # halfway from 1 m to 2 m
    assert b.time_jumps == 3                                 # no wait: it was there


def test_the_full_lookup_too(clock_jumps_back):
    b = SteadyBuffer(rospy.Duration(10.0), debug=False)
    odom_to_base(b, 30.0, 1.0)
    with pytest.raises(tf2_ros.ExtrapolationException):
        b.lookup_transform_full("base_footprint", rospy.Time(30.0), "base_footprint",
                                rospy.Time(30.5), "odom", rospy.Duration(0.1))
    ok, _ = b.can_transform_full("base_footprint", rospy.Time(30.0), "base_footprint",
                                 rospy.Time(30.5), "odom", rospy.Duration(0.1),
                                 return_debug_tuple=True)[:2]
    assert not ok
    assert b.time_jumps == 2
