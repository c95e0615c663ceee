#!/bin/bash
# The camera table of issue 23 (docs/results.md, "Another camera, the same tables") from one
# command: for each camera, light and noise setting, `experiment benchmark` from the same seeded
# starts with the shipped tables (made with the paper's 7.5 mm, 750 px camera), and one markdown
# table row of its summary.json: the predictive law's successes with their 95 % Wilson interval,
# its false arrivals (ARRIVED reported with the ground truth beyond the tolerance), samples and
# final errors, and ViSP's IBVS beside it where the setting does not depend on D. A benchmark, not
# a test: about 1.5 minutes for 100 starts on a 2-core machine.
#
# usage: scripts/camera_table.sh [STARTS] [SEED]     (default 100 starts, seed 1)
# Needs the workspace sourced (source .ws/devel/setup.bash). Everything it writes goes to a
# temporary folder of its own, removed at the end.
set -euo pipefail

starts=${1:-100}
seed=${2:-1}
pkg=$(rospack find fuzzy_visual_servo)
experiment=$(catkin_find --first-only fuzzy_visual_servo experiment 2>/dev/null || true)
[ -x "$experiment" ] || { echo "$0: experiment not found: source the workspace (source .ws/devel/setup.bash)" >&2; exit 2; }
work=$(mktemp -d /tmp/fvs_camera_table.XXXXXX)
trap 'rm -rf "$work"' EXIT

# A scenario that extends the paper's with one block: NAME BLOCK KEY VALUE [KEY VALUE ...]
scenario() {
  local name=$1 block=$2
  shift 2
  {
    echo "extends: $pkg/config/scenario_paper.yaml"
    echo "$block:"
    while [ $# -gt 0 ]; do
      echo "  $1: $2"
      shift 2
    done
  } > "$work/$name.yaml"
  echo "$work/$name.yaml"
}

# One row: LABEL CONTROLLERS SCENARIO [experiment options ...]
row() {
  local label=$1 controllers=$2 file=$3
  shift 3
  local out="$work/out"
  rm -rf "$out"
  "$experiment" benchmark --starts "$starts" --seed "$seed" --controllers "$controllers" --scenario "$file" "$@" \
    --out "$out" > "$work/log" 2>&1 || { echo "| $label | failed: $(tail -1 "$work/log") | | | | |"; return; }
  python3 - "$out/summary.json" "$label" <<'PY'
import json, sys
summary = json.load(open(sys.argv[1]))
by = {c["controller"]: c for c in summary["controllers"]}
f = by["fuzzy-predictive"]
def pct(c):
    return "%d [%.1f, %.1f]" % (c["successes"], 100 * c["wilson_low"], 100 * c["wilson_high"])
def samples(c):
    return "%.0f / %.0f" % (c["samples_median"], c["samples_p90"]) if c["successes"] else "–"
ibvs = by.get("ibvs")
ibvs_cell = "%d, %s" % (ibvs["successes"], samples(ibvs)) if ibvs else "–"
print("| %s | %s | %d | %s | %.3f / %.3f | %s |" % (sys.argv[2], pct(f), f["false_arrivals"], samples(f),
      f["final_error_median_mm"], f["final_error_max_mm"], ibvs_cell))
PY
}

paper="$pkg/config/scenario_paper.yaml"
echo "| camera | fuzzy-predictive [95 % Wilson] | false arrivals | samples median / p90 | final error median / max [mm] | ibvs (successes, samples median / p90) |"
echo "|---|---|---|---|---|---|"
row "the paper's (f = 7.5 mm, 750 px)" fuzzy-predictive,ibvs "$paper"
row "f = 6 mm (600 px)" fuzzy-predictive,ibvs "$(scenario f6 camera focal_length 0.006)"
row "f = 10 mm (1000 px)" fuzzy-predictive,ibvs "$(scenario f10 camera focal_length 0.010)"
row "f = 5 mm (500 px)" fuzzy-predictive,ibvs "$(scenario f5 camera focal_length 0.005)"
row "1280 x 720 (750 px)" fuzzy-predictive,ibvs \
  "$(scenario hd camera width 1280 height 720 sensor_width 0.0128 sensor_height 0.0072)"
row "fx != fy (fy = 800 px)" fuzzy-predictive,ibvs "$(scenario fy800 camera sensor_height 0.0045)"
row "barrel distortion k1 = -0.3" fuzzy-predictive,ibvs "$pkg/config/scenario_distorted_camera.yaml"
row "light -2 EV two images after D" fuzzy-predictive "$paper" --fault exposure=-2@D+2
row "light +1.5 EV two images after D" fuzzy-predictive "$paper" --fault exposure=1.5@D+2
row "image noise sigma = 6, the square tracked" fuzzy-predictive,ibvs "$paper" --fault noise=6
row "image noise sigma = 6, whole-frame search" fuzzy-predictive "$paper" --fault noise=6 --full-frame
row "vignetting 40 %" fuzzy-predictive "$(scenario vig render vignetting 0.4)"
row "motion blur, 20 ms exposure" fuzzy-predictive "$(scenario blur render exposure_time 0.02)"
row "shot noise, full well 10000" fuzzy-predictive "$(scenario fw10k render full_well 10000)"
row "shot noise, full well 3000" fuzzy-predictive "$(scenario fw3k render full_well 3000)"
