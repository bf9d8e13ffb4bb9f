#!/bin/bash
# ctest experiments.provenance.KittiReportIsGeneratedFromItsFiles: experiments/report/kitti_report.py
# on the real KITTI 06 frames writes README.md whose figures are those of the run.json and eval
# JSONs beside it and whose binary is the one they record; a folder with foreign files is refused.
# Environment: MCVO, SRC.
set -euo pipefail
data="$SRC/../shared/reference/kitti06_stereo_0-50"
[ -d "$data" ] || { echo "no $data: skipped"; exit 77; }  # ctest SKIP_RETURN_CODE
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 "$SRC/experiments/report/kitti_report.py" --mcvo "$MCVO" --data "$data" --out "$tmp/out" > "$tmp/log" 2>&1 ||
  { cat "$tmp/log" >&2; echo "FAIL: kitti_report.py failed" >&2; exit 1; }
/usr/bin/python3 - "$tmp/out" "$MCVO" <<'PY'
import json, subprocess, sys
out, mcvo = sys.argv[1], sys.argv[2]
md = open(f"{out}/README.md").read()
se3 = json.load(open(f"{out}/eval_se3.json"))
first = json.load(open(f"{out}/eval_first.json"))
run = json.load(open(f"{out}/run.json"))
want = json.loads(subprocess.run([mcvo, "version", "--json"], capture_output=True, text=True, check=True).stdout)
for name, j in (("run.json", run), ("eval_se3.json", se3), ("eval_first.json", first)):
    if j.get("binary") != want:
        sys.exit(f"{name} binary {j.get('binary')} != version --json {want}")
src = want["commit"] + (("-dirty." + want["diff_hash"]) if want["dirty"] else "")
checks = [f"with the binary `{src}`",
          f"| ATE translation rmse | {se3['ate_trans_rmse_m']:.3g} m | {first['ate_trans_rmse_m']:.3g} m |",
          f"| end-point drift | {se3['endpoint_drift_pct']:.3g} % | {first['endpoint_drift_pct']:.3g} % |",
          f"{se3['kitti_t_err_pct']:.3g} % | {first['kitti_t_err_pct']:.3g} % |",
          f"| keyframes | {run['counts']['keyframes']} |",
          f"| real-time factor (run.json) | {run['realtime_factor']:.3g} |"]
for c in checks:
    if c not in md:
        sys.exit(f"README lacks {c!r}:\n{md}")
print("ok")
PY
# Refuses a folder holding files it did not write.
mkdir "$tmp/foreign" && echo x > "$tmp/foreign/notes.txt"
if /usr/bin/python3 "$SRC/experiments/report/kitti_report.py" --mcvo "$MCVO" --data "$data" --out "$tmp/foreign" > "$tmp/log2" 2>&1; then
  echo "FAIL: wrote into a folder with foreign files" >&2; exit 1
fi
[ -f "$tmp/foreign/notes.txt" ] && [ ! -e "$tmp/foreign/README.md" ] || { echo "FAIL: touched the foreign folder" >&2; exit 1; }
echo ok
