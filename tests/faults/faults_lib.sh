# Helpers for the fault cases (sourced by each case after run_case.sh's helpers).

# start_mcvo ARGS...: starts "$MCVO" ARGS in the background; its pid in $PID, stderr in bg.err.
start_mcvo() {
  echo "+ mcvo $* &" >&2
  # Job control on: the job gets its own process group and SIGINT is not ignored for it.
  set -m
  "$MCVO" "$@" >bg.out 2>bg.err &
  PID=$!
  set +m
}

# wait_for_glob 'PATTERN' SECONDS: waits until a path matches (find -path), else fails.
wait_for_glob() {
  local pattern=$1 limit=$2 waited=0
  while [ -z "$(find . -path "$pattern" -print -quit 2>/dev/null)" ]; do
    kill -0 "$PID" 2>/dev/null || fail "mcvo ended (exit $(wait "$PID"; echo $?)) before '$pattern' appeared: $(tail -3 bg.err)"
    sleep 0.05
    waited=$((waited + 1))
    [ "$waited" -lt $((limit * 20)) ] || fail "'$pattern' did not appear within $limit s"
  done
}

# kill_and_reap SIGNAL: sends SIGNAL to $PID and stores its exit code in $KILLED_RC.
kill_and_reap() {
  kill -s "$1" "$PID"
  wait "$PID"
  KILLED_RC=$?
}

# A render long enough to be killed midway, tiny enough to finish in seconds when rerun.
SLOW_SETS=(--set rig.width=64 --set rig.height=48 --set duration_s=5)

# write_tiny_sweep FILE: a one-dataset, one-run sweep (160x120, 1 s, front pair) for the sweep faults.
write_tiny_sweep() {
  cat > "$1" <<YAML
name: tiny
scenario: $SRC/experiments/scenarios/default.yaml
set: [rig.width=160, rig.height=120, duration_s=1]
lighting: [day]
trajectory: [loop]
seed: [1]
cameras: [2]
evals:
  - {name: gt, align: se3, assoc: nearest}
plot: {x: num_cameras, group: lighting, metrics: [success_rate]}
YAML
}
