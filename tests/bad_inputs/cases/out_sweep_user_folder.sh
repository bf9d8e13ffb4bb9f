# `mcvo sweep --out DIR` where DIR holds a user's files (no marker, no sweep.json): refused before any job.
mkdir mine && echo "keep" > mine/README.md
snapshot mine
run_mcvo sweep "$SRC/experiments/sweeps/cameras.yaml" --out mine --work work
expect_exit 2
expect_err "mine: key '--out': exists and is not an output of .mcvo sweep."
expect_unchanged mine
expect_absent work
