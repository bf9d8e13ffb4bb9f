# `mcvo run DS --out /proc/x`: exit 2 naming /proc/x, before the VO starts.
render_tiny ds
run_mcvo run ds --out /proc/x
expect_exit 2
expect_err "^mcvo: error: /proc/x: key '--out': cannot be created"
run_mcvo run ds --out vo --overlays /proc/y
expect_exit 2
expect_err "/proc/y: key '--overlays'"
expect_absent vo
