# `mcvo run PARENT/data --out PARENT` would delete the dataset with the folder: refused, even with --force.
render_tiny parent/data
snapshot parent
run_mcvo run parent/data --out parent --force
expect_exit 2
expect_err "parent: key '--out': holds the input 'parent/data'"
expect_unchanged parent
