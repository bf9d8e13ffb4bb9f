# `mcvo run DS --out DS` must not delete the input dataset: exit 2 naming DS, DS unchanged.
render_tiny ds
snapshot ds
run_mcvo run ds --out ds
expect_exit 2
expect_err "ds: key '--out': is one of the command's inputs"
expect_unchanged ds
run_mcvo run ds --out ds --force
expect_exit 2
expect_unchanged ds
