#!/usr/bin/python3
"""Prints one line per failed test case and a closing 'tests: N passed, N failed' line from the
JUnit XML files under a catkin test_results folder, each failure with the first lines of its
message. Exits 1 when nothing ran or anything failed;
catkin_test_results stays the verdict in the Makefile, this is the readable summary.

A skipped case is listed with its reason. One skipped without a reason (GoogleTest's message
is then only the file and line) counts as failed: that is what a fixture whose SetUpTestSuite
threw looks like, every case of it skipped and the run otherwise green."""
import glob
import os
import sys
import xml.etree.ElementTree as ET

MESSAGE_LINES = 12  # of each failure's text printed under its FAILED line

results = sys.argv[1] if len(sys.argv) > 1 else "build/test_results"
cases = {}
for path in sorted(glob.glob(os.path.join(results, "**", "*.xml"), recursive=True)):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        print("unreadable test result %s: %s" % (path, e))
        cases[path] = False
        continue
    for case in root.iter("testcase"):
        name = "%s.%s" % (case.get("classname", ""), case.get("name", ""))
        skipped = case.find("skipped")
        if skipped is not None:
            text = (skipped.get("message") or skipped.text or "").strip()
            reason = "\n".join(line for line in text.splitlines() if not line.startswith("/"))
            print("SKIPPED %s (%s): %s" % (name, os.path.relpath(path, results), reason or "no reason given"))
            if reason:
                continue
        ok = skipped is None and case.find("failure") is None and case.find("error") is None
        # rostest reports each gtest case twice (its own XML and the gtest one): count once.
        key = (os.path.basename(os.path.dirname(path)), name)
        cases[key] = cases.get(key, True) and ok
        if not ok:
            print("FAILED %s (%s)" % (name, os.path.relpath(path, results)))
            # What the case said, so that a log of CI alone tells which check failed.
            for bad in list(case.iter("failure")) + list(case.iter("error")):
                text = ((bad.get("message") or "") + "\n" + (bad.text or "")).strip()
                lines = [line for line in text.splitlines() if line.strip()]
                for line in lines[:MESSAGE_LINES]:
                    print("    " + line[:200])
                if len(lines) > MESSAGE_LINES:
                    print("    ... %d more lines in the XML" % (len(lines) - MESSAGE_LINES))
passed = sum(1 for ok in cases.values() if ok)
failed = len(cases) - passed
print("tests: %d passed, %d failed" % (passed, failed))
sys.exit(0 if cases and not failed else 1)
