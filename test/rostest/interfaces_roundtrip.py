#!/usr/bin/env python3
"""rostest: each generated type through a topic/service/action with values checked."""
import threading
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import Point, Pose, PointStamped

from active_object_search.msg import (DetectionSample, DoorwayMsg, HighConfidenceObjects,
                                      HighLevelTaskAction, HighLevelTaskFeedback,
                                      HighLevelTaskGoal, HighLevelTaskResult, RoomMsg,
                                      RoomTransition, SearchObjectAction,
                                      SearchObjectFeedback, SearchObjectGoal,
                                      SearchObjectResult, VisionResult)
from active_object_search.srv import (ObjectProbabilityMap, ObjectProbabilityMapResponse,
                                      TopologicalMap, TopologicalMapResponse)

TIMEOUT = 10.0


def echo(topic, msg_type, msg):
    """Publish ``msg`` on ``topic`` until a subscriber of the same node receives it."""
    got = []
    event = threading.Event()

    def callback(m):
        got.append(m)
        event.set()

    sub = rospy.Subscriber(topic, msg_type, callback)
    pub = rospy.Publisher(topic, msg_type, queue_size=1, latch=True)
    pub.publish(msg)
    ok = event.wait(TIMEOUT)
    sub.unregister()
    pub.unregister()
    if not ok:
        raise AssertionError("no message came back on %s" % topic)
    return got[0]


class InterfacesRoundTrip(unittest.TestCase):

    def test_vision_result(self):
        msg = VisionResult()
        msg.header.frame_id = "main_camera_optical_frame"
        msg.header.stamp = rospy.Time(3, 7)
        msg.samples = [DetectionSample(position=Point(1.0, -2.0, 0.5),
                                       probabilities=[0.0] * 60 + [0.25])]
        msg.room_type_probabilities = [1.0 / 60] * 60
        msg.camera_pose_stamp = rospy.Time(3, 7)
        msg.odom_frame = "odom"
        back = echo("/test/vision_result", VisionResult, msg)
        self.assertEqual(back.header.frame_id, "main_camera_optical_frame")
        self.assertEqual(back.header.stamp, rospy.Time(3, 7))
        self.assertEqual(len(back.samples), 1)
        self.assertEqual(back.samples[0].position.y, -2.0)
        self.assertAlmostEqual(back.samples[0].probabilities[60], 0.25, places=6)
        self.assertEqual(len(back.room_type_probabilities), 60)
        self.assertEqual(back.odom_frame, "odom")

    def test_high_confidence_objects(self):
        msg = HighConfidenceObjects(positions=[Point(2.0, 0.5, 0.8)], object_types=[47],
                                    confidences=[0.93])
        back = echo("/test/hco", HighConfidenceObjects, msg)
        self.assertEqual(list(back.object_types), [47])
        self.assertAlmostEqual(back.confidences[0], 0.93, places=6)
        self.assertEqual(back.positions[0].z, 0.8)

    def test_room_and_doorway(self):
        room = RoomMsg(id=2, object_probability=0.3, doorways=[0, 1],
                       to_doorway_times=[4.0, 9.5], search_time=120.0,
                       expected_search_time=60.0, explored=True, visited=True,
                       dominant_room_type=38, room_type_probabilities=[0.5, 0.5])
        back = echo("/test/room", RoomMsg, room)
        self.assertEqual(list(back.doorways), [0, 1])
        self.assertEqual(back.dominant_room_type, 38)
        self.assertTrue(back.explored)
        door = DoorwayMsg(room1=0, room2=-1, traverse_times=[-1.0, 3.5])
        door.door1_pose.position.x = 1.25
        door.door1_pose.orientation.w = 1.0
        back = echo("/test/door", DoorwayMsg, door)
        self.assertEqual(back.room2, -1)
        self.assertEqual(back.door1_pose.position.x, 1.25)
        self.assertEqual(list(back.traverse_times), [-1.0, 3.5])

    def test_room_transition(self):
        msg = RoomTransition(old_room=0, new_room=3, doorway=1)
        msg.old_to_new.translation.x = 2.0
        msg.old_to_new.rotation.z = 1.0
        back = echo("/test/room_transition", RoomTransition, msg)
        self.assertEqual((back.old_room, back.new_room, back.doorway), (0, 3, 1))
        self.assertEqual(back.old_to_new.rotation.z, 1.0)

    def test_services(self):
        def topo(req):
            res = TopologicalMapResponse(current_room=1, ok=True)
            res.rooms = [RoomMsg(id=0, object_probability=0.1 * req.object_id)]
            return res

        def opm(req):
            res = ObjectProbabilityMapResponse(ok=True, resolution=0.1, size_x=2,
                                               size_y=1, size_z=1, data=[0.2, 0.4])
            res.origin = Point(req.room_id, req.object_id, 0.0)
            return res

        s1 = rospy.Service("/test/topological_map", TopologicalMap, topo)
        s2 = rospy.Service("/test/object_probability_map", ObjectProbabilityMap, opm)
        rospy.wait_for_service("/test/topological_map", TIMEOUT)
        rospy.wait_for_service("/test/object_probability_map", TIMEOUT)
        res = rospy.ServiceProxy("/test/topological_map", TopologicalMap)(object_id=5)
        self.assertEqual(res.current_room, 1)
        self.assertAlmostEqual(res.rooms[0].object_probability, 0.5, places=6)
        res = rospy.ServiceProxy("/test/object_probability_map",
                                 ObjectProbabilityMap)(room_id=2, object_id=7)
        self.assertTrue(res.ok)
        self.assertEqual((res.origin.x, res.origin.y), (2.0, 7.0))
        self.assertAlmostEqual(res.data[1], 0.4, places=6)
        s1.shutdown()
        s2.shutdown()

    def test_high_level_task_action(self):
        def execute(goal):
            server.publish_feedback(HighLevelTaskFeedback(state="exploring", elapsed=1.0))
            result = HighLevelTaskResult()
            result.result_number = (HighLevelTaskResult.NEW_DOORWAY_FOUND
                                    if goal.type == HighLevelTaskGoal.EXPLORE
                                    else HighLevelTaskResult.SUCCEEDED)
            result.object_position = PointStamped()
            result.object_position.point.x = goal.pose.position.x
            server.set_succeeded(result)

        server = actionlib.SimpleActionServer("/test/high_level_task", HighLevelTaskAction,
                                              execute_cb=execute, auto_start=False)
        server.start()
        client = actionlib.SimpleActionClient("/test/high_level_task", HighLevelTaskAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(TIMEOUT)))
        goal = HighLevelTaskGoal(type=HighLevelTaskGoal.EXPLORE, target_room=2, target_obj=44)
        goal.pose = Pose()
        goal.pose.position.x = 1.5
        goal.pose.orientation.w = 1.0
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(TIMEOUT)))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.SUCCEEDED)
        result = client.get_result()
        self.assertEqual(result.result_number, HighLevelTaskResult.NEW_DOORWAY_FOUND)
        self.assertEqual(result.object_position.point.x, 1.5)

    def test_search_object_action(self):
        feedback = []

        def execute(goal):
            server.publish_feedback(SearchObjectFeedback(current_task="PEEK",
                                                         current_room=0, elapsed=2.0,
                                                         room_probabilities=[0.7]))
            rospy.sleep(0.2)
            server.set_succeeded(SearchObjectResult(found=goal.object_class == "spoon",
                                                    search_time=42.0, path_length=7.5,
                                                    message="found"))

        server = actionlib.SimpleActionServer("/test/search_object", SearchObjectAction,
                                              execute_cb=execute, auto_start=False)
        server.start()
        client = actionlib.SimpleActionClient("/test/search_object", SearchObjectAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(TIMEOUT)))
        client.send_goal(SearchObjectGoal(object_class="spoon"),
                         feedback_cb=feedback.append)
        self.assertTrue(client.wait_for_result(rospy.Duration(TIMEOUT)))
        result = client.get_result()
        self.assertTrue(result.found)
        self.assertAlmostEqual(result.search_time, 42.0)
        self.assertAlmostEqual(result.path_length, 7.5)
        self.assertTrue(feedback and feedback[0].current_task == "PEEK")
        self.assertAlmostEqual(feedback[0].room_probabilities[0], 0.7, places=6)


if __name__ == "__main__":
    rospy.init_node("interfaces_roundtrip")
    rostest.rosrun("active_object_search", "interfaces_roundtrip", InterfacesRoundTrip)
