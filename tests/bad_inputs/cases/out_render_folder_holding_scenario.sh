# `mcvo render EXP/scen.yaml --out EXP` would delete the scenario file: refused, even with --force.
mkdir exp && cp "$SRC/experiments/scenarios/default.yaml" exp/scen.yaml
snapshot exp
run_mcvo render exp/scen.yaml --out exp --force "${TINY_SETS[@]}"
expect_exit 2
expect_err "exp: key '--out': holds the input 'exp/scen.yaml'"
expect_unchanged exp
