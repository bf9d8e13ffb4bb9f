# `mcvo eval --json EST` would overwrite the input trajectory: exit 2, EST unchanged (also with --force).
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > gt.tum
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > est.tum
snapshot est.tum
run_mcvo eval --gt gt.tum --est est.tum --json est.tum --force
expect_exit 2
expect_err "est.tum: key '--json': is one of the command's inputs"
expect_unchanged est.tum
run_mcvo eval --gt gt.tum --est est.tum --csv ./gt.tum
expect_exit 2
expect_err "gt.tum: key '--csv': is one of the command's inputs"
