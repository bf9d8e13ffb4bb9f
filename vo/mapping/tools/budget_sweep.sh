#!/bin/sh
# Accuracy vs cost of the window's point budget (mapper.max_points_per_camera): one `mcvo run` per
# camera count and budget on one dataset, scored by `mcvo eval`; prints a markdown table.
# Usage: vo/mapping/tools/budget_sweep.sh MCVO DATASET OUTDIR [camera lists] [budgets]
#   e.g. vo/mapping/tools/budget_sweep.sh build/experiments/mcvo work/bench-e2e/datasets/default/dataset \
#        /tmp/budget "0,1 0,1,2,3" "200 400 800 1600"
set -eu
M=$1
D=$2
OUT=$3
CAMS=${4:-"0,1 0,1,2,3"}
BUDGETS=${5:-"200 400 800 1600"}
mkdir -p "$OUT"
echo "| cameras | budget per camera | ATE rmse (mm) | RPE trans rmse (mm) | mapper (s) | keyframes | wall (s) | RTF |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
for cams in $CAMS; do
  n=$(echo "$cams" | tr ',' '\n' | wc -l)
  for b in $BUDGETS; do
    o="$OUT/c${n}_b$b"
    rm -rf "$o"
    "$M" run "$D" --out "$o" --cameras "$cams" --set mapper.max_points_per_camera="$b" --quiet > "$o.log" 2>&1
    "$M" eval --gt "$D" --est "$o/trajectory.tum" > "$o.eval" 2>&1
    ate=$(awk '/^ATE trans/ {print $5 * 1000}' "$o.eval")
    rpe=$(awk '/^RPE/ {for (i = 1; i <= NF; ++i) if ($i == "rmse") {print $(i + 1) * 1000; exit}}' "$o.eval")
    python3 - "$o/run.json" "$n" "$b" "$ate" "$rpe" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = d["timings_ms"]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {float(sys.argv[4]):.2f} | {float(sys.argv[5]):.2f} | {t['mapper_total'] / 1000:.1f} | "
      f"{t['mapper_runs']} | {d['wall_s']:.1f} | {d['realtime_factor']:.4f} |")
PY
  done
done
