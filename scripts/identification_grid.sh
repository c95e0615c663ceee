#!/bin/bash
# The plant identified from a recording, over the grid of `experiment plants` (visual period
# 0.04, 0.08, 0.16 s x command delay 0..3 samples x lag pole 3, 6.5, 15 1/s): for each plant,
# `record_sweep.launch sweeps:=false` drives the simulated SCARA through the identification moves
# by camera_twist and records them, and `retrain --identify` finds the plant from the images;
# one table row per plant, the identified delay and pole beside the true ones. A benchmark, not a
# test (about 15 minutes on a 2-core machine): docs/record_retrain.md, "Identifying the plant on
# the robot", quotes it.
#
# usage: scripts/identification_grid.sh [PORT]
#   PORT  the ROS master's port (default 11472), so that it runs beside another master
# Needs the workspace sourced (source .ws/devel/setup.bash). Everything it writes goes to a
# temporary folder of its own, removed at the end.
set -euo pipefail

port=${1:-11472}
export ROS_MASTER_URI=http://localhost:${port}
pkg=$(rospack find fuzzy_visual_servo)
retrain=$(catkin_find --first-only fuzzy_visual_servo retrain 2>/dev/null || true)
[ -x "$retrain" ] || { echo "$0: retrain not found: source the workspace (source .ws/devel/setup.bash)" >&2; exit 2; }
work=$(mktemp -d /tmp/fvs_identification_grid.XXXXXX)
trap 'rm -rf "$work"' EXIT

echo "| visual period [s] | delay [samples] | lag pole [1/s] | identified delay | identified pole [1/s] | pole error | residual |"
echo "|---|---|---|---|---|---|---|"
for period in 0.16 0.08 0.04; do
  # 6.4 s of moves at every period; the per-sample limit at the paper's speed (11 mm / 0.16 s).
  samples=$(awk -v t="$period" 'BEGIN { printf "%d", 40 * 0.16 / t + 0.5 }')
  limit=$(awk -v t="$period" 'BEGIN { printf "%.6g", 0.011 * t / 0.16 }')
  for delay in 0 1 2 3; do
    for pole in 3 6.5 15; do
      scenario="$work/scenario.yaml"
      printf 'extends: %s/config/scenario_paper.yaml\ntiming:\n  visual_period: %s\n  command_delay_samples: %s\nmotion:\n  lag_pole: %s\n  max_translation_per_sample: %s\n' \
        "$pkg" "$period" "$delay" "$pole" "$limit" > "$scenario"
      rm -f "$work/moves.bag" "$work/trajectories.yaml"
      # A launch that cannot finish (a nodelet that did not load) is stopped after 5 minutes.
      timeout 300 roslaunch -p "$port" fuzzy_visual_servo record_sweep.launch sweeps:=false scenario:="$scenario" \
        sample_period:="$period" identification_samples:="$samples" bag:="$work/moves.bag" > "$work/launch.log" 2>&1 || true
      # The shipped library is recorded at 0.16 s: at another period retrain refuses to write it,
      # after it printed the identified plant, which is what is measured here.
      line=$("$retrain" --identify --bag "$work/moves.bag" --trajectories "$pkg/config/rules/trajectories.yaml" \
        --out "$work/trajectories.yaml" 2>&1 | grep "plant identified" || true)
      if [ -z "$line" ]; then
        echo "| $period | $delay | $pole | not identified | | | |"
        continue
      fi
      got_delay=$(sed -E 's/.*command delay ([0-9]+) sample.*/\1/' <<< "$line")
      got_pole=$(sed -E 's/.*lag pole ([0-9.e+-]+) 1\/s.*/\1/' <<< "$line")
      residual=$(sed -E 's/.*residual ([0-9.e+-]+) over.*/\1/' <<< "$line")
      error=$(awk -v a="$got_pole" -v b="$pole" 'BEGIN { printf "%+.1f %%", 100 * (a - b) / b }')
      echo "| $period | $delay | $pole | $got_delay | $got_pole | $error | $residual |"
    done
  done
done
