#!/usr/bin/python3
"""rostest node: `rosrun dynamic_reconfigure dynparam set` changes, on each of the pipeline's
tunable nodelets, what its parameter documents (issue 15), one parameter per cfg:
ScaraSim noise_sigma (the background's grey-level spread), FeatureExtractor min_area (a square
smaller than it is not found), FuzzyEstimator perspective_size_correction (F3_hat of an off-axis
view), ServoController max_translation (no command beyond it)."""
import collections
import os
import subprocess
import sys
import threading
import time
import unittest

import numpy
import rospy
import rostest
from fuzzy_visual_servo.msg import CameraMotion, ImageFeatures, PoseEstimate, ServoState
from fuzzy_visual_servo.srv import ResetCamera
from sensor_msgs.msg import Image
from std_srvs.srv import Empty, Trigger

PKG = "fuzzy_visual_servo"


def dynparam(node, name, value):
    # Debian's python3 first on PATH, as on a Debian machine: dynparam runs `env python3`, and a
    # pyenv or venv python3 earlier on PATH has none of ROS's Python modules.
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    out = subprocess.run(["rosrun", "dynamic_reconfigure", "dynparam", "set", node, name, str(value)],
                         capture_output=True, text=True, timeout=60, env=env)
    assert out.returncode == 0, "dynparam set %s %s %s: %s%s" % (node, name, value, out.stdout, out.stderr)


class Latest:
    """The last messages of a topic (at most `keep`, so that a long test at a fast simulator
    does not hoard every image it was sent), and a count of all received."""

    def __init__(self, topic, kind, keep=2000):
        self.messages = collections.deque(maxlen=keep)
        self.received = 0
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, kind, self._add, queue_size=100)

    def _add(self, message):
        with self.lock:
            self.messages.append(message)
            self.received += 1

    def snapshot(self):
        with self.lock:
            return list(self.messages), self.received

    def stamped(self, stamp, timeout=10.0):
        """The message of this stamp: it may come after a message of another topic that was
        published after it (each topic has a connection of its own)."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            found = [m for m in self.snapshot()[0] if m.header.stamp == stamp]
            if found:
                return found[0]
            time.sleep(0.01)
        return None

    def after(self, count=3, timeout=30.0):
        """`count` messages received after this call."""
        start = self.snapshot()[1]
        deadline = time.time() + timeout
        while self.snapshot()[1] < start + count and time.time() < deadline:
            time.sleep(0.01)
        messages, received = self.snapshot()
        assert received >= start + count, "no message on %s" % self.sub.name
        newer = messages[len(messages) - (received - start):]
        return newer[:count]


class Dynparam(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for service in ("/scara_sim/reset", "/servo_controller/start", "/servo_controller/stop"):
            rospy.wait_for_service(service, timeout=60)
        cls.images = Latest("/camera/image_raw", Image)
        cls.features = Latest("/features", ImageFeatures)
        cls.estimates = Latest("/estimate", PoseEstimate)
        cls.motions = Latest("/camera_motion", CameraMotion)
        rospy.ServiceProxy("/servo_controller/stop", Trigger)()
        reset = rospy.ServiceProxy("/scara_sim/reset", ResetCamera)
        start = rospy.get_param("~start")
        answer = reset(position=_point(start), yaw=0.0)
        assert answer.success, answer.message

    def test_scara_sim_noise_sigma(self):
        spreads = {}
        for sigma in (0.0, 20.0):
            dynparam("/scara_sim", "noise_sigma", sigma)
            image = self.images.after(2)[-1]
            pixels = numpy.frombuffer(image.data, dtype=numpy.uint8).reshape(image.height, image.width)
            spreads[sigma] = float(pixels[:40, :40].std())  # background, far from the square
        dynparam("/scara_sim", "noise_sigma", 2.0)
        self.assertEqual(spreads[0.0], 0.0, spreads)
        self.assertGreater(spreads[20.0], 10.0, spreads)

    def test_feature_extractor_min_area(self):
        dynparam("/feature_extractor", "min_area", 300000.0)
        refused = self.features.after(2)[-1]
        dynparam("/feature_extractor", "min_area", 100.0)
        found = self.features.after(2)[-1]
        self.assertFalse(refused.valid, "a square of %.0f px^2 found with min_area 300000" % refused.f3)
        self.assertTrue(found.valid, found.reason)

    def test_fuzzy_estimator_perspective_size_correction(self):
        ratios = {}
        for correct in ("true", "false"):
            dynparam("/fuzzy_estimator", "perspective_size_correction", correct)
            time.sleep(0.5)
            estimates = [e for e in self.estimates.after(5) if e.valid]
            self.assertTrue(estimates)
            # F3_hat / F3 of an image: what the correction divides by.
            e = estimates[-1]
            features = self.features.stamped(e.header.stamp)
            self.assertIsNotNone(features, "no features of the estimate's image")
            ratios[correct] = e.f3_hat / features.f3
        dynparam("/fuzzy_estimator", "perspective_size_correction", "true")
        self.assertGreater(abs(ratios["true"] - ratios["false"]), 1e-5, ratios)

    def test_servo_controller_max_translation(self):
        limit = 0.004
        dynparam("/servo_controller", "max_translation", limit)
        states = Latest("/servo_state", ServoState)
        rospy.ServiceProxy("/servo_controller/start", Trigger)()
        # The motions that answer images servoed after the start: with the simulator running
        # as fast as it can, this script's subscriptions lag by many samples, so the next
        # messages received may still be idle answers to images of before the start.
        deadline = time.time() + 30.0
        servoed = []
        while len(servoed) < 10 and time.time() < deadline:
            servoed = [s.header.stamp for s in states.snapshot()[0]
                       if s.phase in (ServoState.A_TO_D, ServoState.D_TO_T)]
            time.sleep(0.01)
        rospy.ServiceProxy("/servo_controller/stop", Trigger)()
        dynparam("/servo_controller", "max_translation", 0.011)
        self.assertGreaterEqual(len(servoed), 10, "fewer than 10 images servoed after start")
        motions = [self.motions.stamped(stamp) for stamp in servoed[:10]]
        self.assertNotIn(None, motions, "a servoed image without its camera_motion")
        largest = max(max(abs(m.translation.x), abs(m.translation.y), abs(m.translation.z)) for m in motions)
        self.assertGreater(largest, 0.5 * limit, "the servo did not move")
        self.assertLessEqual(largest, limit + 1e-9)

    def test_every_float_parameter_refuses_nan_and_reports_what_is_in_effect(self):
        """Issue 26: NaN passed dynamic_reconfigure's clamping; the nodelets kept their values
        but `dynparam get` and parameter_updates reported nan. Every double parameter of every
        tunable nodelet set to NaN is refused and the value in effect stays what the server
        reports. (Infinity never reaches a nodelet: dynamic_reconfigure clamps it to the range's
        bound, which then is in effect, as the reply says.)"""
        from dynamic_reconfigure.msg import Config, DoubleParameter
        from dynamic_reconfigure.srv import Reconfigure
        checked = 0
        for node in ("/scara_sim", "/feature_extractor", "/fuzzy_estimator", "/servo_controller"):
            rospy.wait_for_service(node + "/set_parameters", timeout=30)
            set_parameters = rospy.ServiceProxy(node + "/set_parameters", Reconfigure)
            before = {d.name: d.value for d in set_parameters(Config()).config.doubles}
            self.assertTrue(before, node)
            for name in before:
                answer = set_parameters(Config(doubles=[DoubleParameter(name=name, value=float("nan"))]))
                after = {d.name: d.value for d in answer.config.doubles}
                self.assertEqual(after, before, "%s %s = nan: reported %r" % (node, name, after.get(name)))
                checked += 1
        self.assertGreaterEqual(checked, 15)

    def test_an_out_of_range_value_is_clamped_and_said_so(self):
        """Issue 24: `dynparam set` of threshold_value 999 or min_area -5 was clamped without a
        word. Now the value in effect is the range's bound, and the nodelet's warning on
        /rosout names the parameter, the value asked, the range and the value in effect, once."""
        from rosgraph_msgs.msg import Log
        heard = []
        sub = rospy.Subscriber("/rosout", Log, lambda m: heard.append(m) if "clamped" in m.msg else None)
        time.sleep(1.0)  # the subscription connected to every publisher of /rosout
        try:
            for name, value, bound in (("threshold_value", 999, 255), ("min_area", -5, 1.0)):
                before = len(heard)
                dynparam("/feature_extractor", name, value)
                got = subprocess.run(["rosrun", "dynamic_reconfigure", "dynparam", "get", "/feature_extractor"],
                                     capture_output=True, text=True, timeout=60,
                                     env=dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", "")))
                self.assertIn("'%s': %r" % (name, bound), got.stdout, got.stdout)
                deadline = time.time() + 10.0
                while len(heard) == before and time.time() < deadline:
                    time.sleep(0.05)
                said = [m.msg for m in heard[before:]]
                self.assertEqual(len(said), 1, "%s %s: %r" % (name, value, said))
                self.assertIn("%s %s is outside" % (name, value), said[0])
                self.assertIn("clamped to %s" % (bound if isinstance(bound, int) else "%g" % bound), said[0])
        finally:
            sub.unregister()
            dynparam("/feature_extractor", "threshold_value", 128)
            dynparam("/feature_extractor", "min_area", 100.0)


def _point(xyz):
    from geometry_msgs.msg import Point
    return Point(*xyz)


if __name__ == "__main__":
    rospy.init_node("dynparam_check")
    rostest.rosrun(PKG, "dynparam", Dynparam, sys.argv)
