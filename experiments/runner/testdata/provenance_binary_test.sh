#!/bin/bash
# ctest experiments.provenance.EveryResultNamesTheBinary: render -> run -> eval of a tiny dataset;
# the "binary" object of render.json, run.json and the eval JSON must equal what the binary says
# of itself (`mcvo version --json`), and `mcvo --version` must print the same source.
# Environment: MCVO (the binary), SRC (the source tree).
set -euo pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$MCVO" version --json > version.json
"$MCVO" --version > version.txt
sets=(--set rig.width=160 --set rig.height=120 --set duration_s=1)
"$MCVO" render "$SRC/experiments/scenarios/default.yaml" --out ds "${sets[@]}" > render.log 2>&1
"$MCVO" run ds --out run --cameras 0,1 > run.log 2>&1 || true  # run.json is written even if tracking fails
"$MCVO" eval --gt ds --est run/trajectory.tum --frames run/frames.csv --json eval.json > eval.log 2>&1
/usr/bin/python3 - <<'PY'
import json, re, sys
want = json.load(open("version.json"))
for key in ("id", "commit", "commit_full", "dirty", "build_type", "compiler", "baseline_isa"):
    if key not in want:
        sys.exit(f"version --json lacks {key}: {want}")
if not re.fullmatch(r"[0-9a-f]{7}|unknown", want["commit"]):
    sys.exit(f"commit is not a short hash: {want['commit']!r}")
if want["dirty"] != (want["diff_hash"] != ""):
    sys.exit(f"dirty {want['dirty']} but diff_hash {want['diff_hash']!r}")
for path, get in (("ds/render.json", lambda j: j["binary"]), ("run/run.json", lambda j: j["binary"]),
                  ("eval.json", lambda j: j["binary"])):
    got = get(json.load(open(path)))
    if got != want:
        sys.exit(f"{path}: binary {got} != version --json {want}")
first = open("version.txt").readline().strip()
source = want["commit"] + (("-dirty." + want["diff_hash"]) if want["dirty"] else "")
if first != "mcvo " + source:
    sys.exit(f"--version says {first!r}, expected 'mcvo {source}'")
if want["id"] not in open("version.txt").read():
    sys.exit("--version does not print the id")
print("ok:", want["id"])
PY
