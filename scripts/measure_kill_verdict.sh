#!/bin/bash
# How long the demo takes to say that a part of its pipeline is gone: runs
# `demo.launch split:=true real_time_factor:=1` (one process per component) on a master of its
# own, kills one component with SIGKILL in A3's A->D (after the 25th A_TO_D servo_state: A1 and
# A2 take 19), and prints the wall time from the kill to demo_supervisor's verdict ("... are not
# run" or its summary). The table of docs/reliability.md was measured with it, one run per
# component, on an otherwise idle machine.
#
# usage: scripts/measure_kill_verdict.sh VICTIM [PORT]
#   VICTIM  scara_sim, feature_extractor, fuzzy_estimator or servo_controller
#   PORT    the ROS master's port (default 11471), so that it runs beside another master
# Needs the workspace sourced (source .ws/devel/setup.bash).
set -euo pipefail

victim=${1:-}
port=${2:-11471}
case "$victim" in
  scara_sim | feature_extractor | fuzzy_estimator | servo_controller) ;;
  *)
    echo "usage: $0 scara_sim|feature_extractor|fuzzy_estimator|servo_controller [PORT]" >&2
    exit 2
    ;;
esac
command -v roslaunch > /dev/null || { echo "$0: roslaunch not found: source .ws/devel/setup.bash first" >&2; exit 2; }

log=$(mktemp /tmp/fvs_kill_verdict_XXXXXX.log)
export ROS_MASTER_URI=http://localhost:$port
roslaunch -p "$port" fuzzy_visual_servo demo.launch split:=true real_time_factor:=1 > "$log" 2>&1 &
launch=$!
states=
cleanup() {
  [ -n "$states" ] && kill "$states" 2> /dev/null || true
  kill -INT "$launch" 2> /dev/null || true
  wait "$launch" 2> /dev/null || true
}
trap cleanup EXIT

# Count the A_TO_D states as they come (phase 1).
phases=$(mktemp /tmp/fvs_kill_phases_XXXXXX.txt)
until rostopic list 2> /dev/null | grep -q "^/servo_state$"; do sleep 0.2; done
rostopic echo -p /servo_state/phase > "$phases" 2> /dev/null &
states=$!
deadline=$((SECONDS + 120))
until [ "$(grep -c '^[0-9]*,1$' "$phases" || true)" -ge 25 ]; do
  [ $SECONDS -lt $deadline ] || { echo "$0: no 25 A_TO_D states within 120 s (log: $log)" >&2; exit 1; }
  sleep 0.02
done

pid=$(pgrep -f "__name:=${victim}( |$)" | head -1 || true)
[ -n "$pid" ] || { echo "$0: no process of $victim (log: $log)" >&2; exit 1; }
killed=$(date +%s.%N)
kill -9 "$pid"
deadline=$((SECONDS + 400))
until grep -qE "are not run|finished its" "$log"; do
  [ $SECONDS -lt $deadline ] || { echo "$0: no verdict within 400 s (log: $log)" >&2; exit 1; }
  sleep 0.05
done
verdict=$(date +%s.%N)
awk -v v="$victim" -v a="$killed" -v b="$verdict" 'BEGIN { printf "%s killed: verdict after %.1f s of wall time\n", v, b - a }'
grep -E "demo_supervisor: A[0-9]+:" "$log" | head -1 || true
rm -f "$phases"
