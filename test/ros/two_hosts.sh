#!/bin/bash
# The demo servo across two hosts (issue 15): two network namespaces joined by a veth pair, each
# with its own address and ROS_IP. Host "robot" runs the ROS master and the simulator
# (sim.launch); host "workstation" runs the feature extractor, the estimator and the controller
# (workstation.launch) and test_servo_demo, which servos from A1 through them and compares with
# the headless runner image for image (1 nm, as demo_servo.test does in one process).
#
#   test/ros/two_hosts.sh RESULT.xml    (as root; catkin's run_tests target passes RESULT.xml)
#   FVS_LATENCY_IMAGES=1000 test/ros/two_hosts.sh /tmp/r.xml   (also measures the latency)
#
# The namespaces and every process in them are removed on exit, whatever happens. Where network
# namespaces cannot be made (no CAP_NET_ADMIN), the result says so as a skipped test.
set -u
result="${1:?usage: two_hosts.sh RESULT.xml}"
mkdir -p "$(dirname "$result")"
suffix="$$"
robot="fvs_robot_$suffix"
workstation="fvs_ws_$suffix"
robot_ip=10.231.$((suffix % 200)).1
workstation_ip=10.231.$((suffix % 200)).2
master="http://$robot_ip:11311"
logs="$(mktemp -d /tmp/fvs_two_hosts.XXXXXX)"
package="$(cd "$(dirname "$0")/../.." && pwd)"

in_ns() {  # in_ns NAMESPACE IP COMMAND...: a command on that host, its ROS environment set
  local ns="$1" ip="$2"
  shift 2
  # ROS_HOSTNAME wins over ROS_IP: one from the caller's environment would name every node by it.
  ip netns exec "$ns" env -u ROS_HOSTNAME ROS_IP="$ip" ROS_MASTER_URI="$master" ROS_HOME="$logs/ros_home_$ns" "$@"
}

cleanup() {
  for ns in "$robot" "$workstation"; do
    if ip netns pids "$ns" > /dev/null 2>&1; then
      pids=$(ip netns pids "$ns")
      [ -n "$pids" ] && kill -INT $pids 2> /dev/null
    fi
  done
  sleep 2
  for ns in "$robot" "$workstation"; do
    pids=$(ip netns pids "$ns" 2> /dev/null)
    [ -n "$pids" ] && kill -KILL $pids 2> /dev/null
    ip netns del "$ns" 2> /dev/null
  done
  rm -rf "$logs"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# shellcheck source=junit.sh
. "$(dirname "$0")/junit.sh"

skipped() {  # a JUnit result with one skipped test naming why
  junit_result "$result" TwoHosts DemoServoAcrossTwoHosts skipped "$1"
  echo "two_hosts: skipped: $1"
  exit 0
}

failed() {  # a JUnit result with one failed test, and the hosts' logs
  echo "two_hosts: $1"
  for f in "$logs"/*.log; do echo "== $f"; tail -30 "$f"; done
  junit_result "$result" TwoHosts DemoServoAcrossTwoHosts failed "$1"
  exit 1
}

command -v ip > /dev/null || skipped "iproute2 (ip) is not installed"
ip netns add "$robot" 2> "$logs/netns.err" || skipped "cannot make network namespaces: $(cat "$logs/netns.err")"
ip netns add "$workstation" || failed "cannot make the second namespace"
ip link add "veth_r$suffix" type veth peer name "veth_w$suffix" || failed "cannot make a veth pair"
ip link set "veth_r$suffix" netns "$robot"
ip link set "veth_w$suffix" netns "$workstation"
ip -n "$robot" addr add "$robot_ip/24" dev "veth_r$suffix"
ip -n "$workstation" addr add "$workstation_ip/24" dev "veth_w$suffix"
for ns in "$robot" "$workstation"; do ip -n "$ns" link set lo up; done
ip -n "$robot" link set "veth_r$suffix" up
ip -n "$workstation" link set "veth_w$suffix" up

scenario="$package/config/scenario_paper.yaml"
# The robot: master, simulator (standalone sim.launch sets /use_sim_time).
in_ns "$robot" "$robot_ip" roslaunch fuzzy_visual_servo sim.launch bond:=false scenario:="$scenario" \
  > "$logs/robot.log" 2>&1 &
for _ in $(seq 300); do
  in_ns "$workstation" "$workstation_ip" rosparam get /use_sim_time > /dev/null 2>&1 && break
  sleep 0.2
done
in_ns "$workstation" "$workstation_ip" rosparam get /use_sim_time > /dev/null 2>&1 || \
  failed "the workstation does not see the robot's master at $master"
# The workstation: extractor, estimator, controller, each in its own process.
in_ns "$workstation" "$workstation_ip" roslaunch fuzzy_visual_servo workstation.launch bond:=false \
  > "$logs/workstation.log" 2>&1 &
# ... and the test, on the workstation too.
in_ns "$workstation" "$workstation_ip" timeout 300 "$(catkin_find --first-only fuzzy_visual_servo test_servo_demo)" \
  --gtest_output="xml:$result" __name:=servo_demo_two_hosts _scenario_file:="$scenario" \
  _urdf_file:="$package/urdf/scara.urdf" _rules_dir:="$package/config/rules" _learned_dir:="$package/config/rules" \
  _final_error_tolerance:=0.001 _parity_tolerance:=0.001 _sample_parity_tolerance:=1e-9 > "$logs/test.log" 2>&1
status=$?
cat "$logs/test.log"
[ -s "$result" ] || failed "test_servo_demo wrote no result (exit $status)"
if [ $status -ne 0 ]; then
  for f in "$logs/robot.log" "$logs/workstation.log"; do echo "== $f"; tail -30 "$f"; done
fi
# Both hosts really took part: their nodes registered with their own addresses.
uris=$(in_ns "$workstation" "$workstation_ip" rosnode list --all 2>&1 | grep -E '[[:space:]]/(scara_sim|servo_controller)$')
in_ns "$workstation" "$workstation_ip" rosnode list --all > "$logs/nodes.txt" 2>&1; cat "$logs/nodes.txt"
echo "two_hosts: nodes: $(echo $uris)"
echo "$uris" | grep -q "$robot_ip" && echo "$uris" | grep -q "$workstation_ip" || \
  failed "the simulator and the controller did not run on the two hosts ($uris)"
# With FVS_LATENCY_IMAGES=N, also the image -> camera_motion latency across the hosts
# (pipeline_latency; the README's two-host row), the simulator running on from where the servo ended.
if [ $status -eq 0 ] && [ -n "${FVS_LATENCY_IMAGES:-}" ]; then
  in_ns "$workstation" "$workstation_ip" rosservice call /scara_sim/unpause_physics > /dev/null
  in_ns "$workstation" "$workstation_ip" "$(catkin_find --first-only fuzzy_visual_servo pipeline_latency)" \
    --images "$FVS_LATENCY_IMAGES" --timeout 300 || status=1
fi
exit $status
