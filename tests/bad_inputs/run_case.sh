#!/usr/bin/env bash
# Runs one bad-input case: tests/bad_inputs/run_case.sh CASE.sh
#
# The case is sourced in a fresh temporary folder (the current directory) with:
#   MCVO    the mcvo binary (from CMake; default build/experiments/mcvo)
#   SRC     the project root;  SHARED = $SRC/../shared
# and these helpers (a failed expectation prints expected vs got and exits 1; a case passes
# when it reaches its end):
#   run_mcvo ARGS...        run "$MCVO" ARGS; exit code in $RC, stderr in $ERR (= stderr.txt),
#                           stdout in stdout.txt
#   expect_exit N           $RC must be N
#   expect_err 'ERE'        stderr must match the extended regex (grep -E)
#   expect_absent PATH      nothing at PATH, and no staging siblings .NAME.partial-* / NAME.tmp-*
#   snapshot PATH           remember a recursive checksum of PATH (file or folder)
#   expect_unchanged PATH   PATH's checksum equals its snapshot
#   fail MESSAGE            fail the case
#   render_tiny DIR [ARGS]  render a 2-frame 64x48 dataset of the default scenario into DIR
#                           (ARGS are extra render arguments, e.g. --set lighting=nir); must succeed
#   TINY_SETS               the --set arguments render_tiny uses (an array)
set -uo pipefail

CASE=${1:?usage: run_case.sh CASE.sh}
CASE=$(cd "$(dirname "$CASE")" && pwd)/$(basename "$CASE")
SRC=${SRC:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
MCVO=${MCVO:-$SRC/build/experiments/mcvo}
SHARED=$SRC/../shared
export MCVO SRC SHARED

WORKDIR=$(mktemp -d "${TMPDIR:-/tmp}/mcvo-bad-input.XXXXXX")
# Keep the folder of a failed case for inspection; remove it when the case passes.
cleanup() {
  local rc=$?
  if [ "$rc" -eq 0 ]; then
    chmod -R u+w "$WORKDIR" 2>/dev/null
    rm -rf "$WORKDIR"
  else
    echo "case folder kept: $WORKDIR" >&2
  fi
}
trap cleanup EXIT
cd "$WORKDIR" || exit 1

RC=
ERR=$WORKDIR/stderr.txt
declare -A MCVO_SNAPSHOTS=()

fail() {
  echo "FAIL ($(basename "$CASE")): $*" >&2
  if [ -f "$ERR" ]; then
    echo "--- stderr of the last run_mcvo:" >&2
    head -c 4000 "$ERR" >&2
  fi
  exit 1
}

run_mcvo() {
  echo "+ mcvo $*" >&2
  "$MCVO" "$@" >"$WORKDIR/stdout.txt" 2>"$ERR"
  RC=$?
  return 0
}

expect_exit() {
  [ "$RC" = "$1" ] || fail "expected exit code $1, got $RC"
}

expect_err() {
  grep -Eq -e "$1" "$ERR" || fail "expected stderr to match /$1/, got: $(head -c 600 "$ERR")"
}

expect_absent() {
  local p=$1
  [ -e "$p" ] || [ -L "$p" ] && fail "expected nothing at '$p', found: $(ls -la "$p" 2>&1 | head -5)"
  local dir base
  dir=$(dirname "$p")
  base=$(basename "$p")
  [ -d "$dir" ] || return 0
  local left
  left=$(find "$dir" -maxdepth 1 \( -name ".$base.partial-*" -o -name "$base.tmp-*" \) 2>/dev/null)
  [ -z "$left" ] || fail "expected no staging leftovers beside '$p', found: $left"
}

checksum_of() {
  local p=$1
  if [ -d "$p" ]; then
    (cd "$p" && find . -print0 | LC_ALL=C sort -z | while IFS= read -r -d '' f; do
      if [ -f "$f" ]; then printf '%s %s\n' "$f" "$(sha256sum <"$f" | cut -d' ' -f1)"
      else printf '%s %s\n' "$f" "$(stat -c %F "$f")"; fi
    done) | sha256sum | cut -d' ' -f1
  elif [ -e "$p" ]; then
    sha256sum <"$p" | cut -d' ' -f1
  else
    echo absent
  fi
}

snapshot() {
  MCVO_SNAPSHOTS[$1]=$(checksum_of "$1")
}

expect_unchanged() {
  local before=${MCVO_SNAPSHOTS[$1]:-}
  [ -n "$before" ] || fail "expect_unchanged '$1' without a snapshot"
  local now
  now=$(checksum_of "$1")
  [ "$now" = "$before" ] || fail "expected '$1' unchanged (checksum $before), got $now: $(ls -la "$1" 2>&1 | head -8)"
}

TINY_SETS=(--set rig.width=64 --set rig.height=48 --set duration_s=0.1)
render_tiny() {
  local out=$1
  shift
  run_mcvo render "$SRC/experiments/scenarios/default.yaml" --out "$out" "${TINY_SETS[@]}" "$@"
  [ "$RC" = 0 ] || fail "render_tiny $out: exit $RC"
}

[ -x "$MCVO" ] || fail "mcvo binary not found at '$MCVO'"
# shellcheck source=/dev/null
source "$CASE"
