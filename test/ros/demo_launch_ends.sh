#!/bin/bash
# roslaunch fuzzy_visual_servo demo.launch as a user runs it (issue 24, item 6): it ends by
# itself with the supervisor's line that it finished its starts, all arrived, and prints neither
# the red death of a required process nor a TF warning at start.
#
#   test/ros/demo_launch_ends.sh RESULT.xml    (catkin's run_tests target passes RESULT.xml)
set -u
result="${1:?usage: demo_launch_ends.sh RESULT.xml}"
# shellcheck source=junit.sh
. "$(dirname "$0")/junit.sh"
logs="$(mktemp -d /tmp/fvs_demo_launch.XXXXXX)"
trap 'rm -rf "$logs"' EXIT
port=$((20000 + ($$ + 7919) % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOME="$logs/ros_home"
unset ROS_HOSTNAME ROS_IP

failed() {
  echo "demo_launch_ends: $1"
  tail -40 "$logs/demo.log"
  junit_result "$result" DemoLaunch DemoEndsCleanlyWithTheSupervisorsLine failed "$1"
  exit 1
}

# roslaunch starts a master of its own on the port; SIGKILL after 240 s turns a hang into a failure.
timeout -s KILL 240 roslaunch -p "$port" fuzzy_visual_servo demo.launch summary_file:="$logs/summary.txt" \
  > "$logs/demo.log" 2>&1
status=$?
[ $status -eq 137 ] && failed "demo.launch did not end within 240 s"
[ $status -eq 0 ] || failed "roslaunch exited $status"
grep -q "^demo_supervisor: finished its 4 start(s), 4 arrived$" "$logs/demo.log" ||
  failed "no line that the supervisor finished its 4 starts, all arrived"
grep -qx "all arrived: yes" "$logs/summary.txt" || failed "the summary does not say all arrived"
grep -q "REQUIRED process" "$logs/demo.log" && failed "a required process's death was printed"
grep -q "has died" "$logs/demo.log" && failed "a process died: $(grep 'has died' "$logs/demo.log" | head -1)"
grep -qi "unconnected trees\|TF_OLD_DATA\|TF_REPEATED_DATA" "$logs/demo.log" && failed "a TF warning: $(grep -i 'tree\|TF_' "$logs/demo.log" | head -1)"
echo "demo_launch_ends: $(grep '^demo_supervisor: finished' "$logs/demo.log")"
junit_result "$result" DemoLaunch DemoEndsCleanlyWithTheSupervisorsLine passed
