#!/bin/bash
# The robot's learning workflow, run on simulated plants that are not the paper's (issue 24,
# item 3; issue 22): for each plant of a grid at the paper's visual period (command delay 0..3
# samples x lag pole 3, 6.5, 15 1/s), `record_sweep.launch sweeps:=false` drives the simulated
# SCARA by camera_twist through the identification moves and the linear moves L1..L4 -> T and
# records them; `retrain --identify` finds the plant from the images, `retrain --linear-moves`
# makes F3^R and the initial networks from the images and TF, and `retrain --mode closed-loop`
# learns the networks along them on that plant. Both the tables made so and `experiment train`'s
# own tables on that plant (its linear moves executed by the simulator's controller, its ground
# truth distances) then run `experiment benchmark` (100 seeded starts, the predictive law). One
# table row per plant. A benchmark, not a test (about 6 minutes on a 2-core machine):
# docs/record_retrain.md, "Learning the desired trajectories on the robot", quotes it.
#
# usage: scripts/robot_workflow_table.sh [PORT]
#   PORT  the ROS master's port (default 11473), so that it runs beside another master
# Needs the workspace sourced (source .ws/devel/setup.bash). Everything it writes goes to a
# temporary folder of its own, removed at the end.
set -euo pipefail

port=${1:-11473}
export ROS_MASTER_URI=http://localhost:${port}
pkg=$(rospack find fuzzy_visual_servo)
retrain=$(catkin_find --first-only fuzzy_visual_servo retrain 2>/dev/null || true)
experiment=$(catkin_find --first-only fuzzy_visual_servo experiment 2>/dev/null || true)
[ -x "$retrain" ] && [ -x "$experiment" ] ||
  { echo "$0: retrain or experiment not found: source the workspace (source .ws/devel/setup.bash)" >&2; exit 2; }
work=$(mktemp -d /tmp/fvs_robot_workflow.XXXXXX)
trap 'rm -rf "$work"' EXIT
common=(--urdf "$pkg/urdf/scara.urdf" --rules-dir "$pkg/config/rules")

# "successes / starts, false arrivals, median / p90 samples" of a benchmark's fuzzy-predictive row.
row() {
  /usr/bin/python3 - "$1" <<'EOF'
import json, sys
for c in json.load(open(sys.argv[1]))["controllers"]:
    if c["controller"] == "fuzzy-predictive":
        print("%d / %d | %d | %s / %s" % (c["successes"], c["starts"], c.get("false_arrivals", 0),
                                         c["samples_median"], c["samples_p90"]))
EOF
}

echo "| delay [samples] | lag pole [1/s] | identified | from the recording: successes | false arrivals | median / p90 | experiment train's own: successes | false arrivals | median / p90 |"
echo "|---|---|---|---|---|---|---|---|---|"
for delay in 0 1 2 3; do
  for pole in 3 6.5 15; do
    scenario="$work/scenario.yaml"
    printf 'extends: %s/config/scenario_paper.yaml\ntiming:\n  command_delay_samples: %s\nmotion:\n  lag_pole: %s\n' \
      "$pkg" "$delay" "$pole" > "$scenario"
    rm -rf "$work/out" && mkdir -p "$work/out"
    o="$work/out"
    # A launch that cannot finish (a nodelet that did not load) is stopped after 5 minutes.
    timeout 300 roslaunch -p "$port" fuzzy_visual_servo record_sweep.launch sweeps:=false scenario:="$scenario" \
      bag:="$o/moves.bag" \
      linear_move_starts:="[[0.130, 0.558, 0.108], [0.150, 0.558, 0.108], [0.170, 0.558, 0.108], [0.190, 0.558, 0.108]]" \
      > "$o/launch.log" 2>&1 || true
    if ! "$retrain" --identify --bag "$o/moves.bag" --trajectories "$pkg/config/rules/trajectories.yaml" \
           --out "$o/plant.yaml" > "$o/identify.log" 2>&1 ||
       ! "$retrain" --linear-moves --bag "$o/moves.bag" --trajectories "$o/plant.yaml" --out "$o/trajectories.yaml" \
           --table "$pkg/config/rules/fmfnn.yaml" --table-out "$o/initial.yaml" > "$o/moves.log" 2>&1 ||
       ! "$retrain" --bag "$o/moves.bag" --mode closed-loop --table "$o/initial.yaml" --trajectories "$o/trajectories.yaml" \
           --out "$o/fmfnn.yaml" --scenario "$scenario" "${common[@]}" > "$o/train.log" 2>&1; then
      echo "| $delay | $pole | – | refused: $(tail -n 1 "$o"/*.log | tr '|\n' '/ ' | cut -c1-160) | | | | | |"
      continue
    fi
    identified=$(grep -o 'command delay [0-9]* sample(s), lag pole [0-9.]*' "$o/identify.log" | head -1 |
                 sed 's/command delay \([0-9]*\) sample(s), lag pole \([0-9.]*\)/\1, \2/')
    "$experiment" benchmark --controllers fuzzy-predictive --scenario "$scenario" "${common[@]}" \
      --fmfnn "$o/fmfnn.yaml" --trajectories "$o/trajectories.yaml" --out "$o/recorded" > /dev/null 2>&1
    "$experiment" train --scenario "$scenario" "${common[@]}" --out "$o/train" --date 2026-01-01 > /dev/null 2>&1
    "$experiment" benchmark --controllers fuzzy-predictive --scenario "$scenario" "${common[@]}" \
      --fmfnn "$o/train/fmfnn.yaml" --trajectories "$o/train/trajectories.yaml" --out "$o/own" > /dev/null 2>&1
    echo "| $delay | $pole | $identified | $(row "$o/recorded/summary.json") | $(row "$o/own/summary.json") |"
  done
done
