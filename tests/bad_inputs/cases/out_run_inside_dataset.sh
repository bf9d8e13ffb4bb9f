# `mcvo run DS --out DS/vo` would write into the input dataset: refused, DS unchanged.
render_tiny ds
snapshot ds
run_mcvo run ds --out ds/vo
expect_exit 2
expect_err "ds/vo: key '--out': lies inside the input folder 'ds'"
expect_unchanged ds
