# `mcvo sweep FILE --out /proc/x` refuses before the first job (no dataset rendered).
run_mcvo sweep "$SRC/experiments/sweeps/cameras.yaml" --out /proc/x --work work
expect_exit 2
expect_err "/proc/x: key '--out': cannot be created"
expect_absent work
