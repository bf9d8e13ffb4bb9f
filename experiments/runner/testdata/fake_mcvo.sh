#!/bin/bash
# Stand-in for the mcvo binary in the runner's tests: implements the render / run / eval CLI
# contracts with tiny deterministic outputs. Every call is appended to $FAKE_MCVO_CALLS if set
# (or to calls.txt beside the --out folder's job). Values:
#   render: a dataset with 10 camera folders (one PNG each if FAKE_MCVO_PNG is set), scenario.yaml
#           with the lighting and seed from --set; fails if any --set contains "render_fail".
#   run:    vo/trajectory.tum, frames.csv (track_ms = 10 * cameras), run.json (realtime_factor
#           = 10 / cameras); fails if the dataset's lighting is "unlit" and FAKE_MCVO_FAIL_UNLIT is set.
#   eval:   success_rate = cameras / 10, endpoint_drift_pct = 10 / cameras + seed,
#           resets = 0 for day, 1 otherwise; lighting and seed read from the dataset;
#           --per-frame gets a two-row table.
#   gmm:    a fixed JSON.
#   version --json: the identity of a binary, id "fake $FAKE_MCVO_ID" (default "fake 1"), not recorded in calls.
set -euo pipefail
cmd=$1; shift
if [ "$cmd" = version ]; then
  id=${FAKE_MCVO_ID:-1}
  printf '{"id": "fake %s", "commit": "fake%s", "dirty": false, "build_type": "Release", "compiler": "sh", "baseline_isa": "none"}\n' "$id" "$id"
  exit 0
fi
[ -n "${FAKE_MCVO_CALLS:-}" ] && echo "$cmd $*" >> "$FAKE_MCVO_CALLS"
case "$cmd" in
  render)
    out=""; lighting=day; seed=1; fail=0
    shift  # scenario file
    while [ $# -gt 0 ]; do
      case "$1" in
        --out) out=$2; shift 2;;
        --set) case "$2" in lighting=*) lighting=${2#lighting=};; seed=*) seed=${2#seed=};; esac
               case "$2" in *render_fail*) fail=1;; esac; shift 2;;
        *) shift;;
      esac
    done
    [ "$fail" = 1 ] && { echo "fake render: asked to fail" >&2; exit 3; }
    [ -n "${FAKE_MCVO_SLEEP:-}" ] && sleep "$FAKE_MCVO_SLEEP"
    for i in 0 1 2 3 4 5 6 7 8 9; do
      mkdir -p "$out/mav0/cam$i/data"
      if [ -n "${FAKE_MCVO_PNG:-}" ]; then cp "$FAKE_MCVO_PNG" "$out/mav0/cam$i/data/1000000000.png"; fi
    done
    printf 'lighting: %s\nseed: %s\ntrajectory:\n  preset: loop\n' "$lighting" "$seed" > "$out/scenario.yaml"
    echo "0 0 0 0 0 0 0 1" > "$out/groundtruth.tum"
    ;;
  run)
    dataset=$1; shift; out=""; cams="0,1,2,3,4,5,6,7,8,9"
    while [ $# -gt 0 ]; do
      case "$1" in --out) out=$2; shift 2;; --cameras) cams=$2; shift 2;; *) shift;; esac
    done
    if [ -n "${FAKE_MCVO_FAIL_UNLIT:-}" ] && grep -q 'lighting: unlit' "$dataset/scenario.yaml"; then
      echo "fake run: unlit" >&2; exit 4
    fi
    n=$(echo "$cams" | tr ',' '\n' | wc -l)
    mkdir -p "$out"
    echo "$n" > "$out/cameras.txt"
    echo "$dataset" > "$out/dataset.txt"
    echo "0 0 0 0 0 0 0 1" > "$out/trajectory.tum"
    printf 'timestamp_ns,quality,track_ms\n0,good,%d\n50000000,good,%d\n' $((10 * n)) $((10 * n)) > "$out/frames.csv"
    rtf=$(awk -v n="$n" 'BEGIN { printf "%.6g", 10 / n }')
    printf '{"input_duration_s": 10, "wall_s": %s, "realtime_factor": %s}\n' "$n" "$rtf" > "$out/run.json"
    ;;
  eval)
    gt=""; est=""; json=""; perframe=""
    while [ $# -gt 0 ]; do
      case "$1" in --gt) gt=$2; shift 2;; --est) est=$2; shift 2;; --json) json=$2; shift 2;;
                   --per-frame) perframe=$2; shift 2;; *) shift;; esac
    done
    [ -n "$perframe" ] && printf 't_ns,pos_err_m,photometric_rmse\n0,0.1,5\n1,0.2,6\n' > "$perframe"
    rundir=$(dirname "$est")
    n=$(cat "$rundir/cameras.txt")
    ds=$gt; [ -d "$ds" ] || ds=$(dirname "$gt")
    lighting=$(sed -n 's/^lighting: //p' "$ds/scenario.yaml")
    seed=$(sed -n 's/^seed: //p' "$ds/scenario.yaml")
    resets=1; [ "$lighting" = day ] && resets=0
    awk -v n="$n" -v s="$seed" -v r="$resets" 'BEGIN {
      printf "{\"ate_trans_rmse_m\": %.6g, \"success_rate\": %.6g, \"endpoint_drift_pct\": %.6g, \"resets\": %d, \"matched\": 2, \"kitti_t_err_pct\": null}\n",
             1 / n, n / 10, 10 / n + s, r }' > "$json"
    ;;
  gmm)
    json=""
    while [ $# -gt 0 ]; do case "$1" in --json) json=$2; shift 2;; *) shift;; esac; done
    echo '{"n_train": 2, "n_test": 2, "train_mean_loglik": -1.5, "test_mean_loglik": -2.5, "converged": true}' > "$json"
    ;;
  *) echo "fake mcvo: unknown command $cmd" >&2; exit 2;;
esac
