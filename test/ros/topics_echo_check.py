#!/usr/bin/python3
"""rostest node: every topic the running demo pipeline publishes can be read by the standard ROS
command-line tools (issue 15). It runs the real `rostopic echo -n 1` on each topic at once, before
the demo's servo from A1 begins (demo.launch start_delay), so that the topics that publish only
while servoing (trajectory_samples, camera_motion, ...) are heard too. Then `rosbag info` and
`rosbag play` on the package's recording, with `rostopic echo` on what it plays."""
import os
import subprocess
import sys
import time
import unittest

import rosgraph
import rospy
import rostest

PKG = "fuzzy_visual_servo"
# Published by the pipeline; the test waits for them before listing (they are advertised when the
# nodelets start).
EXPECTED = ["/clock", "/camera/image_raw", "/camera/camera_info", "/joint_states", "/ground_truth/camera_pose",
            "/ground_truth/object_pose", "/tf", "/tf_static", "/features", "/estimate", "/camera_motion",
            "/servo_state", "/trajectory_samples", "/reference_trajectories", "/servo_markers"]


def published_topics():
    master = rosgraph.Master(rospy.get_name())
    return sorted({topic for topic, _ in master.getPublishedTopics("")})


class TopicsEcho(unittest.TestCase):
    def test_every_topic_echoes_and_a_recording_plays(self):
        seconds = rospy.get_param("~seconds", 90.0)
        deadline = time.time() + 30.0
        while time.time() < deadline and not set(EXPECTED) <= set(published_topics()):
            time.sleep(0.2)
        topics = published_topics()
        self.assertTrue(set(EXPECTED) <= set(topics), "not advertised: %s" % sorted(set(EXPECTED) - set(topics)))
        echoes = {}
        for topic in topics:
            # --noarr keeps images and marker arrays short; the message still has to deserialise.
            echoes[topic] = subprocess.Popen(["rostopic", "echo", "-n", "1", "--noarr", topic], stdout=subprocess.PIPE,
                                             stderr=subprocess.STDOUT, text=True)
        failed = []
        deadline = time.time() + seconds
        for topic, proc in echoes.items():
            try:
                out, _ = proc.communicate(timeout=max(1.0, deadline - time.time()))
            except subprocess.TimeoutExpired:
                proc.kill()
                out, _ = proc.communicate()
                failed.append("%s: nothing within %.0f s %s" % (topic, seconds, out.strip()[-300:]))
                continue
            if proc.returncode != 0 or "---" not in out:
                failed.append("%s: exit %d: %s" % (topic, proc.returncode, out.strip()[-300:]))
        rospy.loginfo("rostopic echo read %d of %d topics", len(topics) - len(failed), len(topics))
        self.assertEqual(failed, [], "\n".join(failed))

        bag = os.path.join(rospy.get_param("~package_dir"), "test", "data", "retrain_playback.bag")
        info = subprocess.run(["rosbag", "info", bag], capture_output=True, text=True, timeout=60)
        self.assertEqual(info.returncode, 0, info.stdout + info.stderr)
        self.assertIn("fuzzy_visual_servo/FeatureTrajectorySample", info.stdout)
        # Played under another name, so as not to mix with the live pipeline's topic.
        echo = subprocess.Popen(["rostopic", "echo", "-n", "1", "/played/trajectory_samples"], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        time.sleep(2.0)
        play = subprocess.run(["rosbag", "play", "-q", bag, "/trajectory_samples:=/played/trajectory_samples",
                               "/reference_trajectories:=/played/reference_trajectories",
                               "/servo_state:=/played/servo_state"], capture_output=True, text=True, timeout=120)
        self.assertEqual(play.returncode, 0, play.stdout + play.stderr)
        try:
            out, _ = echo.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            echo.kill()
            out, _ = echo.communicate()
        self.assertIn("f3_reference", out, "rostopic echo heard nothing rosbag play played: " + out[-300:])


if __name__ == "__main__":
    rospy.init_node("topics_echo_check")
    rostest.rosrun(PKG, "topics_echo", TopicsEcho, sys.argv)
