#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""driftlab's bags and ROS's own Python bag library (python3-rosbag), both ways.

A run's bag must read in the library the tools people look at runs with are
built on: its topics, types, counts, frames and covariances as documented.
And a bag written by that library (not by driftlab's C++ writer) must replay
through driftlab with the text logs' rules.
Usage: bag_tools_test.py DRIFTLAB_EXE SOURCE_DIR
"""
import math
import os
import subprocess
import sys
import tempfile
import unittest

try:
    import rosbag
except ImportError:  # a Python other than Debian's: its packages are still there
    sys.path.append("/usr/lib/python3/dist-packages")
    import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Range
from tf2_msgs.msg import TFMessage

EXE = SOURCE = None


def driftlab(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


class RunBagInRosPython(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.bag_path = os.path.join(cls.dir.name, "run.bag")
        run = driftlab("run", os.path.join(SOURCE, "scenarios/corridor_tracking.yaml"), "--set", "duration_s=20",
                       "--bag", cls.bag_path,
                       "--out", os.path.join(cls.dir.name, "run"))
        # Exit 1: 20 s is too short for the dead reckoning's lower bound on its error; the bag is written.
        assert run.returncode == 1, run.stdout + run.stderr
        cls.bag = rosbag.Bag(cls.bag_path)

    @classmethod
    def tearDownClass(cls):
        cls.bag.close()
        cls.dir.cleanup()

    def test_topics_types_and_counts(self):
        topics = self.bag.get_type_and_topic_info().topics
        expected = {"/clock": "rosgraph_msgs/Clock", "/tf": "tf2_msgs/TFMessage", "/tf_static": "tf2_msgs/TFMessage",
                    "/truth": "geometry_msgs/PoseStamped", "/joint_states": "sensor_msgs/JointState",
                    "/sonar": "sensor_msgs/Range", "/driftlab/sonar_kind": "std_msgs/UInt8",
                    "/map": "nav_msgs/OccupancyGrid", "/map_outline": "visualization_msgs/MarkerArray",
                    "/driftlab/scenario": "std_msgs/String",
                    "/estimate/mcl": "nav_msgs/Odometry", "/estimate/gaussian": "nav_msgs/Odometry"}
        for topic, kind in expected.items():
            self.assertIn(topic, topics)
            self.assertEqual(topics[topic].msg_type, kind, topic)
        # 20 s: an encoder sample every 10 ms and a record every 100 ms, both ends included.
        self.assertEqual(topics["/joint_states"].message_count, 2001)
        self.assertEqual(topics["/clock"].message_count, 201)
        self.assertEqual(topics["/estimate/mcl"].message_count, 201)
        self.assertEqual(topics["/sonar"].message_count, topics["/driftlab/sonar_kind"].message_count)
        with open(os.path.join(SOURCE, "scenarios/corridor_tracking.yaml")) as f:
            scenario = f.read()
        for _, message, _ in self.bag.read_messages(topics=["/driftlab/scenario"]):
            self.assertEqual(message.data, scenario)

    def test_frames_compose_to_each_estimate(self):
        # At one record: map -> mcl/odom -> mcl/base_link is /estimate/mcl's pose.
        estimate = None
        for _, message, _ in self.bag.read_messages(topics=["/estimate/mcl"]):
            if message.header.stamp.to_sec() >= 15.0:
                estimate = message
                break
        transforms = {}
        for _, message, _ in self.bag.read_messages(topics=["/tf"]):
            for t in message.transforms:
                if t.header.stamp == estimate.header.stamp:
                    transforms[(t.header.frame_id, t.child_frame_id)] = t.transform
        self.assertIn(("map", "base_link"), transforms)  # the truth

        def planar(t):
            return t.translation.x, t.translation.y, 2.0 * math.atan2(t.rotation.z, t.rotation.w)

        mx, my, ma = planar(transforms[("map", "mcl/odom")])
        ox, oy, oa = planar(transforms[("mcl/odom", "mcl/base_link")])
        x = mx + math.cos(ma) * ox - math.sin(ma) * oy
        y = my + math.sin(ma) * ox + math.cos(ma) * oy
        self.assertAlmostEqual(x, estimate.pose.pose.position.x, places=9)
        self.assertAlmostEqual(y, estimate.pose.pose.position.y, places=9)
        self.assertEqual(estimate.header.frame_id, "map")
        self.assertEqual(estimate.child_frame_id, "mcl/base_link")
        c = estimate.pose.covariance
        self.assertGreater(c[0], 0.0)   # x
        self.assertGreater(c[7], 0.0)   # y
        self.assertGreater(c[35], 0.0)  # yaw
        self.assertEqual(c[1], c[6])    # symmetric

    def test_sonar_readings_follow_rep_117(self):
        frames, infinite = set(), 0
        for _, message, _ in self.bag.read_messages(topics=["/sonar"]):
            frames.add(message.header.frame_id)
            infinite += math.isinf(message.range)
            self.assertEqual(message.radiation_type, Range.ULTRASOUND)
            if not math.isinf(message.range):
                self.assertLess(message.range, message.max_range)
        self.assertEqual(frames, {"sonar_%d" % i for i in range(16)})
        self.assertGreater(infinite, 0)
        mounts = set()
        for _, message, _ in self.bag.read_messages(topics=["/tf_static"]):
            mounts |= {(t.header.frame_id, t.child_frame_id) for t in message.transforms}
        self.assertEqual(mounts, {("base_link", "sonar_%d" % i) for i in range(16)})


class PythonWrittenBagReplays(unittest.TestCase):
    def test_odometry_and_tf_truth_from_rosbag_python(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "robot.bag")
            with rosbag.Bag(path, "w") as bag:
                # A robot driving a 1 m radius circle at 0.2 m/s, odometry at 50 Hz with one late
                # message and one repeat, and motion capture at 100 Hz on /tf.
                stamps = [0.02 * i for i in range(501)]
                stamps[100], stamps[101] = stamps[101], stamps[100]
                stamps.insert(300, stamps[299])
                for i, t in enumerate(stamps):
                    m = Odometry()
                    m.header.stamp = rospy.Time.from_sec(t)
                    m.header.frame_id, m.child_frame_id = "odom", "base_link"
                    m.twist.twist.linear.x, m.twist.twist.angular.z = 0.2, 0.2
                    bag.write("/odom", m, rospy.Time.from_sec(100 + 0.001 * i))
                for i in range(1001):
                    t = 0.01 * i
                    a = 0.2 * t
                    tf = TransformStamped()
                    tf.header.stamp = rospy.Time.from_sec(t)
                    tf.header.frame_id, tf.child_frame_id = "world", "robot"
                    tf.transform.translation.x, tf.transform.translation.y = math.sin(a), 1.0 - math.cos(a)
                    tf.transform.rotation.z, tf.transform.rotation.w = math.sin(a / 2), math.cos(a / 2)
                    bag.write("/tf", TFMessage(transforms=[tf]), rospy.Time.from_sec(100 + t))
            config = os.path.join(d, "replay.yaml")
            with open(config, "w") as f:
                f.write("name: python_bag\nrobot: %s\nbag: robot.bag\n"
                        "odometry: {topic: /odom, format: velocities}\n"
                        "truth: {tf: {parent: world, child: robot}}\n"
                        "estimators: {dead_reckoning: {integration: arc}}\n"
                        "expect: {dead_reckoning: {ate_rmse_m: {max: 1.0e-6}}}\n" % os.path.join(SOURCE, "robots/pioneer3dx.urdf"))
            replay = driftlab("replay", config, "--out", os.path.join(d, "out"))
            self.assertEqual(replay.returncode, 0, replay.stdout + replay.stderr)
            with open(os.path.join(d, "out", "metrics.json")) as f:
                metrics = f.read()
            self.assertIn("1 repeated lines dropped, 1 out-of-order stamps put back in order", metrics)


if __name__ == "__main__":
    EXE, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=sys.argv[:1], verbosity=2)
