#!/bin/bash
# sim.launch leaves /use_sim_time as it found it (issue 24, item 5): on a master of its own
# (a roscore, as a user runs one), each of false, true and no /use_sim_time at all is set, then
# sim.launch runs until the simulator's services are up (/use_sim_time must be true then), is
# stopped with SIGINT as Ctrl-C stops it, and /use_sim_time must be what it was before.
#
#   test/ros/use_sim_time_restored.sh RESULT.xml    (catkin's run_tests target passes RESULT.xml)
set -u -m  # -m: the launches in the background keep SIGINT (a script's jobs ignore it otherwise)
result="${1:?usage: use_sim_time_restored.sh RESULT.xml}"
# shellcheck source=junit.sh
. "$(dirname "$0")/junit.sh"
logs="$(mktemp -d /tmp/fvs_use_sim_time.XXXXXX)"
port=$((20000 + $$ % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOME="$logs/ros_home"
unset ROS_HOSTNAME ROS_IP
core_pid=""

cleanup() {
  [ -n "$core_pid" ] && kill -INT "$core_pid" 2> /dev/null && wait "$core_pid" 2> /dev/null
  rm -rf "$logs"
}
trap cleanup EXIT

failed() {
  echo "use_sim_time_restored: $1"
  for f in "$logs"/*.log; do echo "== $f"; tail -30 "$f"; done
  junit_result "$result" UseSimTime SimLaunchLeavesUseSimTimeAsItFoundIt failed "$1"
  exit 1
}

value() {  # the master's /use_sim_time, or "unset"
  rosparam get /use_sim_time 2> /dev/null || echo unset
}

roscore -p "$port" > "$logs/roscore.log" 2>&1 &
core_pid=$!
for _ in $(seq 150); do rosparam list > /dev/null 2>&1 && break; sleep 0.2; done
rosparam list > /dev/null 2>&1 || failed "roscore on port $port did not come up"

for before in false true unset; do
  if [ "$before" = unset ]; then rosparam delete /use_sim_time 2> /dev/null; else rosparam set /use_sim_time "$before"; fi
  [ "$(value)" = "$before" ] || failed "could not set /use_sim_time to $before (it is $(value))"
  roslaunch fuzzy_visual_servo sim.launch bond:=false > "$logs/sim_$before.log" 2>&1 &
  launch=$!
  up=""
  for _ in $(seq 300); do
    rosservice list 2> /dev/null | grep -qx /scara_sim/reset && up=yes && break
    sleep 0.2
  done
  [ -n "$up" ] || failed "sim.launch did not offer /scara_sim/reset within 60 s (before: $before)"
  [ "$(value)" = true ] || failed "/use_sim_time is $(value) while sim.launch runs (before: $before)"
  kill -INT "$launch"
  for _ in $(seq 150); do kill -0 "$launch" 2> /dev/null || break; sleep 0.2; done
  kill -0 "$launch" 2> /dev/null && failed "sim.launch did not end within 30 s of SIGINT (before: $before)"
  wait "$launch"
  after="$(value)"
  echo "use_sim_time_restored: before $before, during true, after $after"
  [ "$after" = "$before" ] || failed "/use_sim_time was $before before sim.launch and is $after after it"
done
junit_result "$result" UseSimTime SimLaunchLeavesUseSimTimeAsItFoundIt passed
