#!/bin/bash
# ctest experiments.provenance.DemoLeavesAFreshCloneClean: `mcvo demo` run from the top of a fresh
# clone (what scripts/demo does after building) writes its report to build/demo, outside the
# tracked tree, and leaves `git status` clean; refreshing the committed copy takes an explicit
# --out results/demo. Tiny settings (one seed, 160x120, 1 s): the folders are what is tested.
# Environment: MCVO (the binary), SRC (the source tree, a git repository).
set -euo pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
git clone --quiet "$SRC" "$tmp/clone"
cd "$tmp/clone"
rc=0
"$MCVO" demo --quick --seeds 1 --jobs 2 --work "$tmp/work" --set rig.width=160 --set rig.height=120 \
  --set duration_s=1 > "$tmp/demo.log" 2>&1 || rc=$?
# 1 = some VO run failed at these tiny settings: still a report, still nothing tracked touched.
if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then
  cat "$tmp/demo.log" >&2
  echo "FAIL: mcvo demo exited $rc" >&2
  exit 1
fi
[ -f build/demo/README.md ] && [ -f build/demo/index.html ] || { echo "FAIL: no report in build/demo" >&2; exit 1; }
status=$(git status --porcelain --untracked-files=all)
if [ -n "$status" ]; then
  echo "FAIL: the demo changed the clone:" >&2
  echo "$status" >&2
  exit 1
fi
grep -q "with the binary" build/demo/README.md || { echo "FAIL: the report does not name the binary" >&2; exit 1; }
echo ok
