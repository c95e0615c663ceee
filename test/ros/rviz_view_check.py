#!/usr/bin/python3
"""rostest node: opens rviz with the package's config under its own Xvfb, lets it run for a while,
and fails on any display left in the Error state (still so after a grace period) or any ERROR
rviz logged. The rviz frame runs in this process (python3-rviz), so its displays can be inspected.

Against the live pipeline (rviz_view.test), or with ~bag_playback (rviz_bag_view.test) against a
recorded run: this node first records one servo of demo.launch with record.launch into a
temporary bag, then plays it with `rosbag play --clock` into view.launch (without its rviz), as a
user would."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log

PKG = "fuzzy_visual_servo"


def start_xvfb():
    for display in range(90 + os.getpid() % 50, 200):
        if not os.path.exists("/tmp/.X11-unix/X%d" % display) and not os.path.exists("/tmp/.X%d-lock" % display):
            proc = subprocess.Popen(["Xvfb", ":%d" % display, "-screen", "0", "1280x800x24", "+extension", "GLX", "-nolisten",
                                     "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for _ in range(100):
                if os.path.exists("/tmp/.X11-unix/X%d" % display):
                    return proc, ":%d" % display
                time.sleep(0.05)
            proc.kill()
    raise RuntimeError("could not start Xvfb")


def child_name(prop):
    return prop.getName()


def display_statuses(frame):
    """(display name, status word) for every display of the frame's root group."""
    return [(name, word) for name, word, _ in display_details(frame)]


def display_details(frame):
    """(display name, status word, [(status key, text)]) for every display of the root group."""
    root = frame.getManager().getRootDisplayGroup()
    found = []
    for i in range(root.numDisplays()):
        display = root.getDisplayAt(i)
        word, details = "no status", []
        for k in range(display.numChildren()):
            # A display's StatusList is a child property named "Status: <level>", its entries
            # are children named by their key with the status text as value.
            status = display.childAt(k)
            name = str(child_name(status))
            if name.startswith("Status:"):
                word = name.split(":", 1)[1].strip()
                for j in range(status.numChildren()):
                    entry = status.childAt(j)
                    details.append((str(entry.getName()), str(entry.getValue())))
        found.append((display.getName(), word, details))
    return found


def roslaunch(*args):
    """A roslaunch of this package on the test's master, in a process group of its own."""
    return subprocess.Popen(["roslaunch", PKG] + list(args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def stop(proc, timeout=20.0):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def subscribed(node, topics):
    """Whether `node` has subscribed to every one of `topics` at the master."""
    import rosgraph
    _, subscriptions, _ = rosgraph.Master(rospy.get_name()).getSystemState()
    mine = set(topic for topic, nodes in subscriptions if node in nodes)
    return all(t in mine for t in topics)


def record_demo_run(bag, timeout):
    """One servo from A1 through demo.launch, recorded by record.launch with the overlay image."""
    record = roslaunch("record.launch", "bag:=" + bag, "extra_topics:=features/debug_image", "use_sim_time:=true")
    topics = ["/servo_state", "/tf", "/tf_static", "/features/debug_image"]
    deadline = time.time() + 30.0
    while not subscribed("/record_run", topics) and time.time() < deadline:
        time.sleep(0.1)
    if not subscribed("/record_run", topics):
        stop(record)
        raise AssertionError("record.launch did not subscribe to %s" % topics)
    # Ends by itself: demo_supervisor is required and exits after the servo.
    demo = roslaunch("demo.launch", "start_count:=1", "start_delay:=2.0")
    try:
        demo.wait(timeout)
    except subprocess.TimeoutExpired:
        raise AssertionError("demo.launch start_count:=1 did not end within %.0f s" % timeout)
    finally:
        stop(demo)
        stop(record)  # SIGINT: rosbag closes and indexes the bag
    if not os.path.exists(bag):
        raise AssertionError("record.launch left no %s" % bag)
    # The bag holds a whole servo: its D->T samples and its arrival.
    import rosbag  # messages come from the definitions in the bag: no generated Python needed
    with rosbag.Bag(bag) as b:
        # rosbag record writes a relative topic name as it was given
        states = [m for _, m, _ in b.read_messages(topics=["servo_state", "/servo_state"])]
        samples = b.get_message_count(topic_filters=["trajectory_samples", "/trajectory_samples"])
    if not any(m.phase == m.ARRIVED for m in states) or samples == 0:
        raise AssertionError("%s holds no whole servo: %d servo states, %d trajectory samples" % (bag, len(states), samples))


def spin_qt(until, seconds):
    """Runs the Qt event loop until `until()` or `seconds` of wall time passed."""
    from python_qt_binding.QtCore import QCoreApplication
    deadline = time.time() + seconds
    while not until() and time.time() < deadline and not rospy.is_shutdown():
        QCoreApplication.processEvents()
        time.sleep(0.02)
    return until()


class RvizView(unittest.TestCase):
    def test_displays_come_up_without_errors(self):
        bag_playback = rospy.get_param("~bag_playback", False)
        tmp = tempfile.mkdtemp(prefix="fvs_rviz_bag_") if bag_playback else None
        players = []
        try:
            if bag_playback:
                bag = os.path.join(tmp, "run.bag")
                record_demo_run(bag, rospy.get_param("~record_timeout", 90.0))
                players.append(roslaunch("view.launch", "rviz:=false"))
            self.open_rviz()
            if bag_playback:
                # rviz is up and subscribed: the whole recording, then what it left on screen.
                player = subprocess.Popen(["rosbag", "play", "--clock", "--quiet", "-d", "1", bag],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True)
                players.append(player)
                self.assertTrue(spin_qt(lambda: player.poll() is not None, 120.0), "rosbag play did not end")
                self.assertEqual(player.returncode, 0, "rosbag play failed")
            self.check_displays(expect_all_ok=bag_playback)
        finally:
            for proc in players:
                stop(proc)
            if tmp:
                shutil.rmtree(tmp, ignore_errors=True)

    def open_rviz(self):
        self.errors = []
        me = rospy.get_name()
        rospy.Subscriber("/rosout_agg", Log,
                         lambda m: self.errors.append(m.msg) if m.level >= Log.ERROR and m.name == me else None)
        from python_qt_binding.QtWidgets import QApplication
        from rviz import bindings as rviz

        self.app = QApplication([sys.argv[0]])
        self.frame = rviz.VisualizationFrame()
        self.frame.setSplashPath("")
        self.frame.initialize()
        reader = rviz.YamlConfigReader()
        cfg = rviz.Config()
        reader.readFile(cfg, rospy.get_param("~config"))
        self.frame.load(cfg)
        self.frame.show()
        spin_qt(lambda: False, 1.0)

    def check_displays(self, expect_all_ok):
        frame = self.frame
        spin_qt(lambda: False, rospy.get_param("~seconds", 8.0))
        # "Left in error": a display may report an error for a moment while the first transforms
        # arrive; it fails the test only if it stays so.
        spin_qt(lambda: not any(word == "Error" for _, word in display_statuses(frame)), rospy.get_param("~grace", 5.0))
        statuses = display_statuses(frame)
        screenshot = rospy.get_param("~screenshot", "")
        if screenshot:
            # The X server's picture holds the OpenGL views; a widget grab leaves them black.
            if not shutil.which("import") or subprocess.call(["import", "-window", "root", screenshot]) != 0:
                frame.grab().save(screenshot)
        details = display_details(frame)
        rospy.loginfo("rviz displays: %s", details)
        self.assertGreaterEqual(len(statuses), 5, statuses)
        self.assertTrue(all(word in ("Ok", "Warn", "Error") for _, word in statuses), statuses)
        bad = [(name, word) for name, word in statuses if word == "Error"]
        self.assertEqual(bad, [], "displays in error: %s" % details)
        if expect_all_ok:
            # A recording holds every topic the displays show, the overlay image included.
            self.assertEqual([d for d in details if d[1] != "Ok"], [], "displays not Ok")
        self.assertEqual(self.errors, [], "rviz logged errors: %s" % self.errors)
        frame.close()
        self.app.quit()


if __name__ == "__main__":
    xvfb, display = start_xvfb()
    os.environ["DISPLAY"] = display
    try:
        rospy.init_node("rviz_view_check")
        rostest.rosrun(PKG, "rviz_view", RvizView, sys.argv)
    finally:
        xvfb.terminate()
