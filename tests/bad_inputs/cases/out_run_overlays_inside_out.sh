# `mcvo run --out R --overlays R/ov`: two outputs nested in each other are refused.
render_tiny ds
run_mcvo run ds --out r --overlays r/ov
expect_exit 2
expect_err "r/ov: key '--overlays'"
expect_absent r
