#!/usr/bin/env python3
"""rostest for high_level_planner (see high_level_planner.test and
high_level_planner_no_mapping.test). The script offers a fake /mapping/topological_map
service and a fake /high_level_task server and publishes /clock and /odom itself.

The fake map has two rooms joined by doorway 0: room 0 (the robot's, P 0.1, E 90 s) and
room 1 (P 0.6, E 80 s), 5 s from each centre to the doorway. Eq. 5.30: searching room 0
first gives 90 + 0.9 (5 + 80) = 166.5 s, room 1 first 5 + 80 + 0.4 (5 + 90) = 123 s, so
the planner must move to room 1 first, then peek, explore and search it there."""
import subprocess
import sys
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from active_object_search.msg import (DoorwayMsg, HighLevelTaskAction, HighLevelTaskGoal,
                                      HighLevelTaskResult, RoomMsg, SearchObjectAction,
                                      SearchObjectGoal)
from active_object_search.srv import TopologicalMap, TopologicalMapResponse
from active_object_search.nodes.steady_actionlib import SteadySimpleActionServer

MOVE, PEEK, EXPLORE, SEARCH = 0, 1, 2, 3


class Fakes:
    def __init__(self, mapping: bool, low_level: bool = True):
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.t = 100.0
        self.running = True
        threading.Thread(target=self._clock, daemon=True).start()
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=50)
        self.current = 0
        self.entered = {0}   # RoomMsg.visited stays true once the robot was inside
        self.mode = "normal"
        self.map_mode = "normal"
        self.tasks = []
        self.preempt_seen = False
        self.map_requests = []
        if mapping:
            rospy.Service("/mapping/topological_map", TopologicalMap, self._map)
        if low_level:
            # the package's low-level planner serves with the clock-jump-proof server
            # (test_5a jumps the clock back; a plain server then cancels every later
            # task on arrival: its stamp lies before the last cancel)
            self.server = SteadySimpleActionServer(
                "/high_level_task", HighLevelTaskAction, execute_cb=self._task,
                auto_start=False)
            self.server.start()

    def _clock(self):
        while self.running and not rospy.is_shutdown():
            self.t += 0.05   # 10x real time
            try:
                self.clock_pub.publish(Clock(clock=rospy.Time.from_sec(self.t)))
            except rospy.ROSException:   # shutting down
                return
            time.sleep(0.005)

    def _map(self, req):
        self.map_requests.append(req.object_id)
        deadline = time.time() + 30.0
        while self.map_mode == "hang" and time.time() < deadline:
            time.sleep(0.01)   # accepted, never answered (until the test ends)
        resp = TopologicalMapResponse(ok=True, current_room=self.current)
        for rid, (p, t, e) in enumerate([(0.1, 100.0, 90.0), (0.6, 100.0, 80.0)]):
            resp.rooms.append(RoomMsg(id=rid, object_probability=p, doorways=[0],
                                      to_doorway_times=[5.0], search_time=t,
                                      expected_search_time=e, explored=False,
                                      visited=rid in self.entered,
                                      dominant_room_type=-1))
        door = DoorwayMsg(room1=0, room2=1, traverse_times=[-1.0])
        door.door1_pose.position.x = 2.5
        door.door1_pose.orientation.w = door.door2_pose.orientation.w = 1.0
        resp.doorways.append(door)
        return resp

    def _odom(self, x):
        msg = Odometry()
        msg.header.stamp = rospy.Time.from_sec(self.t)
        msg.pose.pose.position.x = x
        msg.pose.pose.orientation.w = 1.0
        self.odom_pub.publish(msg)

    def _task(self, goal):
        self.tasks.append((goal.type, goal.target_room, goal.target_obj,
                           goal.pose.position.x))
        result = HighLevelTaskResult()
        if self.mode == "die":
            # the server goes silent: no status heartbeat any more, no result
            self.server.action_server.status_timer.shutdown()
            deadline = time.time() + 30.0
            while time.time() < deadline and not self.server.is_preempt_requested():
                time.sleep(0.01)
            self.server.action_server.status_timer = rospy.Timer(
                rospy.Duration(0.2), self.server.action_server.publish_status_async)
            self.server.set_preempted(result)
            return
        if self.mode == "hang":
            deadline = time.time() + 30.0
            while time.time() < deadline and not self.server.is_preempt_requested():
                time.sleep(0.01)
            self.preempt_seen = self.server.is_preempt_requested()
            self.server.set_preempted(result)
            return
        if self.mode == "abort":
            result.result_number = HighLevelTaskResult.ABORTED
        elif goal.type == MOVE:
            for i in range(5):   # drive 2 m
                self._odom(0.5 * i)
                time.sleep(0.02)
            self.current = goal.target_room
            self.entered.add(goal.target_room)
            result.result_number = HighLevelTaskResult.SUCCEEDED
        elif goal.type == SEARCH and goal.target_room == 1:
            result.result_number = HighLevelTaskResult.OBJECT_FOUND
            result.object_position.header.frame_id = "map"
            result.object_position.point.x, result.object_position.point.y = 1.0, 2.0
        else:
            result.result_number = HighLevelTaskResult.SUCCEEDED
        self.server.set_succeeded(result)


class HighLevelPlannerTest(unittest.TestCase):
    fakes = None
    mapping = True
    low_level = True

    @classmethod
    def setUpClass(cls):
        rospy.init_node("high_level_planner_check")
        cls.fakes = Fakes(cls.mapping, cls.low_level)
        cls.status = []
        cls.current_tasks = []
        rospy.Subscriber("/search/status", String, lambda m: cls.status.append(m.data))
        rospy.Subscriber("/current_high_level_task", HighLevelTaskGoal,
                         lambda m: cls.current_tasks.append(m.type))
        cls.client = actionlib.SimpleActionClient("/search_object", SearchObjectAction)
        # sim seconds: the clock runs 10x, and the node may take tens of wall seconds to
        # start on a loaded machine
        assert cls.client.wait_for_server(rospy.Duration(600.0)), "no search_object server"
        deadline = time.time() + 10.0
        while time.time() < deadline and cls.fakes.odom_pub.get_num_connections() == 0:
            time.sleep(0.05)

    def setUp(self):
        self.fakes.current = 0
        self.fakes.entered = {0}
        self.fakes.tasks = []
        self.fakes.preempt_seen = False
        self.feedback = []

    def start_search_until_a_task(self, goal):
        """Send ``goal`` and wait until its first task reaches the fake low-level planner."""
        self.client.send_goal(goal)
        deadline = time.time() + 20.0
        while time.time() < deadline and not self.fakes.tasks:
            time.sleep(0.02)
        self.assertTrue(self.fakes.tasks, "no task reached the low-level planner")

    def search(self, name, time_limit=0.0, timeout=300.0):
        self.client.send_goal(SearchObjectGoal(object_class=name, time_limit=time_limit),
                              feedback_cb=self.feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)),
                        "no result for %s" % name)
        return self.client.get_state(), self.client.get_result()


class WithMapping(HighLevelPlannerTest):
    def test_1_unknown_class(self):
        state, result = self.search("spooon")
        self.assertEqual(state, GoalStatus.REJECTED)   # refused before it could preempt
        self.assertIn("unknown object class 'spooon'", result.message)
        self.assertIn("spoon", self.client.get_goal_status_text())
        self.assertIn("wine glass", result.message)
        self.assertEqual(self.fakes.tasks, [])

    def test_2_goal_finds_the_object(self):
        state, result = self.search("spoon")
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        self.assertTrue(result.found)
        self.assertEqual((result.position.point.x, result.position.point.y), (1.0, 2.0))
        self.assertEqual(result.position.header.frame_id, "map")
        # move to room 1 through doorway 0 (its pose in room 0: x = 2.5), then peek,
        # explore and search room 1; spoon is object id 25
        self.assertEqual(self.fakes.tasks, [(MOVE, 1, 25, 2.5), (PEEK, 1, 25, 0.0),
                                            (EXPLORE, 1, 25, 0.0), (SEARCH, 1, 25, 0.0)])
        self.assertAlmostEqual(result.path_length, 2.0, places=5)
        self.assertGreater(result.search_time, 0.0)
        self.assertIn(25, self.fakes.map_requests)
        self.assertTrue(self.feedback, "no feedback")
        probs = list(self.feedback[0].room_probabilities)
        self.assertEqual(len(probs), 2)
        self.assertAlmostEqual(probs[0], 0.1, places=6)
        self.assertAlmostEqual(probs[1], 0.6, places=6)
        self.assertEqual(self.feedback[0].current_task, "MOVE_THROUGH_DOORWAY 0 into room 1")
        time.sleep(0.5)
        self.assertIn(MOVE, self.current_tasks)
        self.assertEqual(self.current_tasks[-1], -1)   # idle after the search
        self.assertIn("FOUND", self.status[-1])

    def test_3_low_level_aborts_every_task(self):
        self.fakes.mode = "abort"
        try:
            state, result = self.search("spoon")
        finally:
            self.fakes.mode = "normal"
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertFalse(result.found)
        # each task is tried max_task_aborts = 2 times, then given up: the doorway into
        # room 1 (so room 1 cannot be reached), then room 0's exploration and search
        self.assertEqual([t[0] for t in self.fakes.tasks],
                         [MOVE, MOVE, EXPLORE, EXPLORE, SEARCH, SEARCH])
        self.assertIn("gave up: doorway 0 into room 1", result.message)
        self.assertIn("cannot reach room(s) 1", result.message)

    def test_4_preemption_cancels_the_running_task(self):
        self.fakes.mode = "hang"
        try:
            self.start_search_until_a_task(SearchObjectGoal(object_class="spoon"))
            self.client.cancel_goal()
            self.assertTrue(self.client.wait_for_result(rospy.Duration(100.0)))
            deadline = time.time() + 5.0
            while time.time() < deadline and not self.fakes.preempt_seen:
                time.sleep(0.02)
        finally:
            self.fakes.mode = "normal"
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertTrue(self.fakes.preempt_seen, "HighLevelTask was not cancelled")
        self.assertIn("preempted", self.client.get_result().message)

    def test_4a_unknown_class_during_a_search_leaves_it_running(self):
        # issue 17's unknown_class fault: the refusal comes before the simple action
        # server would preempt the running search for the new goal
        self.fakes.mode = "hang"
        other = actionlib.SimpleActionClient("search_object", SearchObjectAction)
        self.assertTrue(other.wait_for_server(rospy.Duration(100.0)))
        try:
            self.start_search_until_a_task(SearchObjectGoal(object_class="spoon"))
            other.send_goal(SearchObjectGoal(object_class="spork"))
            self.assertTrue(other.wait_for_result(rospy.Duration(100.0)))
            self.assertEqual(other.get_state(), GoalStatus.REJECTED)
            self.assertIn("valid classes", other.get_result().message)
            time.sleep(0.5)   # 5 s of sim time
            self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE)
            self.assertFalse(self.fakes.preempt_seen, "the running task was cancelled")
            self.client.cancel_goal()
            self.assertTrue(self.client.wait_for_result(rospy.Duration(100.0)))
        finally:
            self.fakes.mode = "normal"
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)

    def test_5_time_limit(self):
        self.fakes.mode = "hang"
        try:
            state, result = self.search("spoon", time_limit=3.0)
        finally:
            self.fakes.mode = "normal"
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("time limit of 3.0 s", result.message)
        # feedback goes on while a task runs (every second of sim time)
        self.assertGreaterEqual(len(self.feedback), 2)
        self.assertLess(self.feedback[0].elapsed, self.feedback[-1].elapsed)
        self.assertGreaterEqual(result.search_time, 3.0)
        self.assertLess(result.search_time, 10.0)


    def test_5a_time_limit_across_a_clock_jump_back(self):
        # issue 17's clock_jump (a looped bag): /clock goes back 50 s during the search;
        # the search time goes on counting (no "node shut down" from rospy.sleep's
        # ROSTimeMovedBackwardsException, no 50 s added to the time limit)
        self.fakes.mode = "hang"
        try:
            self.start_search_until_a_task(SearchObjectGoal(object_class="spoon", time_limit=4.0))
            self.fakes.t -= 50.0
            start = time.time()
            while time.time() < start + 60.0 and \
                    self.client.simple_state != actionlib.SimpleGoalState.DONE:
                time.sleep(0.02)
        finally:
            self.fakes.mode = "normal"
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED, result.message)
        self.assertIn("time limit of 4.0 s", result.message)
        self.assertGreaterEqual(result.search_time, 4.0)
        self.assertLess(result.search_time, 10.0)     # not 54 s, nor negative

    def test_6_cli_prints_progress_and_result(self):
        proc = subprocess.run(["rosrun", "active_object_search", "search_object", "spoon",
                               "--wait", "600"],  # sim s: the clock runs 10x
                              capture_output=True, text=True, timeout=60)
        lines = proc.stdout.strip().splitlines()
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertEqual(lines[0], "searching for spoon")
        self.assertIn("room 0  MOVE_THROUGH_DOORWAY 0 into room 1", lines[1])
        self.assertTrue(any("room 1  SEARCH room 1" in ln for ln in lines[2:-1]), lines)
        self.assertTrue(lines[-1].startswith(
            "result: FOUND spoon at (1.00, 2.00, 0.00) in frame map after"), lines[-1])
        self.assertIn("path 2.0 m: found during SEARCH room 1", lines[-1])
        unknown = subprocess.run(["rosrun", "active_object_search", "search_object",
                                  "spooon"], capture_output=True, text=True, timeout=60)
        self.assertEqual(unknown.returncode, 2)
        self.assertIn("valid classes", unknown.stderr)

    def test_7_low_level_planner_dies_during_a_task(self):
        self.fakes.mode = "die"
        try:
            start = time.time()
            state, result = self.search("spoon")
        finally:
            self.fakes.mode = "normal"
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("low-level planner action /high_level_task lost during "
                      "MOVE_THROUGH_DOORWAY 0 into room 1: no status for", result.message)
        self.assertLess(time.time() - start, 30.0)   # not the fake's own 30 s wall limit

    def test_8_mapping_service_never_answers(self):
        self.fakes.map_mode = "hang"
        try:
            start = time.time()
            state, result = self.search("spoon")
        finally:
            self.fakes.map_mode = "normal"
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("not available after wait_timeout 5.0 s (", result.message)
        self.assertIn("(last: no answer within wait_timeout 5.0 s (", result.message)
        self.assertLess(time.time() - start, 30.0)
        self.assertEqual(self.fakes.tasks, [])

    def test_9_preemption_while_the_mapping_service_hangs(self):
        self.fakes.map_mode = "hang"
        try:
            self.client.send_goal(SearchObjectGoal(object_class="spoon"))
            time.sleep(0.2)   # 2 s of sim time: the call is made and hangs
            start = time.time()
            self.client.cancel_goal()
            self.assertTrue(self.client.wait_for_result(rospy.Duration(100.0)))
            waited = time.time() - start
        finally:
            self.fakes.map_mode = "normal"
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertLess(waited, 10.0)


class WithoutMapping(HighLevelPlannerTest):
    mapping = False

    def test_mapping_service_missing(self):
        state, result = self.search("spoon")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("topological map service /mapping/topological_map not available "
                      "after wait_timeout 2.0 s (", result.message)
        self.assertGreaterEqual(result.search_time, 2.0)
        self.assertEqual(self.fakes.tasks, [])


class WithoutLowLevel(HighLevelPlannerTest):
    low_level = False

    def test_low_level_server_missing(self):
        state, result = self.search("spoon")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("low-level planner action /high_level_task not available after "
                      "wait_timeout 2.0 s (", result.message)
        self.assertEqual(self.fakes.tasks, [])


if __name__ == "__main__":
    if "--no-low-level" in sys.argv:
        rostest.rosrun("active_object_search", "high_level_planner_no_low_level_check",
                       WithoutLowLevel)
    elif "--no-mapping" in sys.argv:
        rostest.rosrun("active_object_search", "high_level_planner_no_mapping_check",
                       WithoutMapping)
    else:
        rostest.rosrun("active_object_search", "high_level_planner_check", WithMapping)
