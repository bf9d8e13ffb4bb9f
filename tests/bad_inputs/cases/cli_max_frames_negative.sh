# `mcvo run --max-frames -5` and `--max-frames 0` are refused naming the flag; nothing written.
render_tiny ds
run_mcvo run ds --out vo --max-frames -5
expect_exit 2
expect_err "--max-frames.*>= 1"
expect_absent vo
run_mcvo run ds --out vo --max-frames 0
expect_exit 2
expect_err "--max-frames.*>= 1"
expect_absent vo
