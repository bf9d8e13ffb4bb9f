# `mcvo demo --out /proc/x` refuses before the first job.
run_mcvo demo --quick --out /proc/x --work work
expect_exit 2
expect_err "/proc/x: key '--out': cannot be created"
expect_absent work
