#!/usr/bin/python3
"""rostest node: opens rviz with the package's config under its own Xvfb, lets it run against the
live pipeline for a while, and fails on any display left in the Error state (still so after a
grace period) or any ERROR rviz logged. The rviz frame runs in this process (python3-rviz), so its displays can be inspected."""
import os
import subprocess
import sys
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
    root = frame.getManager().getRootDisplayGroup()
    found = []
    for i in range(root.numDisplays()):
        display = root.getDisplayAt(i)
        word = "no status"
        for k in range(display.numChildren()):
            # A display's StatusList is a child property named "Status: <level>".
            name = str(child_name(display.childAt(k)))
            if name.startswith("Status:"):
                word = name.split(":", 1)[1].strip()
        found.append((display.getName(), word))
    return found


class RvizView(unittest.TestCase):
    def test_displays_come_up_without_errors(self):
        config = rospy.get_param("~config")
        seconds = rospy.get_param("~seconds", 8.0)
        errors = []
        me = rospy.get_name()
        rospy.Subscriber("/rosout_agg", Log, lambda m: errors.append(m.msg) if m.level >= Log.ERROR and m.name == me else None)

        from python_qt_binding.QtCore import QCoreApplication
        from python_qt_binding.QtWidgets import QApplication
        from rviz import bindings as rviz

        app = QApplication([sys.argv[0]])
        frame = rviz.VisualizationFrame()
        frame.setSplashPath("")
        frame.initialize()
        reader = rviz.YamlConfigReader()
        cfg = rviz.Config()
        reader.readFile(cfg, config)
        frame.load(cfg)
        frame.show()
        deadline = time.time() + seconds
        while time.time() < deadline and not rospy.is_shutdown():
            QCoreApplication.processEvents()
            time.sleep(0.02)
        # "Left in error": a display may report an error for a moment while TF catches up after
        # the simulator's clock restarts (a reset); it fails the test only if it stays so.
        grace = time.time() + rospy.get_param("~grace", 5.0)
        statuses = display_statuses(frame)
        while any(word == "Error" for _, word in statuses) and time.time() < grace and not rospy.is_shutdown():
            QCoreApplication.processEvents()
            time.sleep(0.02)
            statuses = display_statuses(frame)
        screenshot = rospy.get_param("~screenshot", "")
        if screenshot:
            frame.grab().save(screenshot)
        rospy.loginfo("rviz displays: %s", statuses)
        self.assertGreaterEqual(len(statuses), 5, statuses)
        self.assertTrue(all(word in ("Ok", "Warn", "Error") for _, word in statuses), statuses)
        bad = [(name, word) for name, word in statuses if word == "Error"]
        self.assertEqual(bad, [], "displays in error: %s" % bad)
        self.assertEqual(errors, [], "rviz logged errors: %s" % errors)
        frame.close()
        app.quit()


if __name__ == "__main__":
    xvfb, display = start_xvfb()
    os.environ["DISPLAY"] = display
    try:
        rospy.init_node("rviz_view_check")
        rostest.rosrun(PKG, "rviz_view", RvizView, sys.argv)
    finally:
        xvfb.terminate()
