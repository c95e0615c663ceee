#!/usr/bin/python3
"""Fails when a dependency key of package.xml has no line in scripts/debian_packages.txt."""
import os
import sys
import xml.etree.ElementTree as ET

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
listed = set()
with open(os.path.join(root, "scripts", "debian_packages.txt")) as f:
    for line in f:
        fields = line.split("#", 1)[0].split()
        if len(fields) > 1:
            listed.add(fields[0])
keys = set()
for tag in ("buildtool_depend", "build_depend", "exec_depend", "depend", "test_depend", "build_export_depend"):
    keys.update(e.text.strip() for e in ET.parse(os.path.join(root, "package.xml")).getroot().iter(tag))
missing = sorted(keys - listed)
if missing:
    sys.exit("package.xml keys without Debian packages in scripts/debian_packages.txt: " + ", ".join(missing))
print("check_debian_packages: all %d package.xml keys are mapped" % len(keys))
