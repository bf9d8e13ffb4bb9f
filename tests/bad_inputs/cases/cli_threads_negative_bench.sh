# `mcvo bench render --threads -1` is refused naming the flag.
run_mcvo bench render --threads -1 --frames 1
expect_exit 2
expect_err "--threads.*>= 0"
