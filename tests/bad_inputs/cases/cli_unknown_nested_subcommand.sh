# `mcvo bench frobnicate` and `mcvo scenario frob` name the unknown word.
run_mcvo bench frobnicate
expect_exit 2
expect_err "unknown subcommand 'frobnicate'"
run_mcvo scenario frob x
expect_exit 2
expect_err "unknown subcommand 'frob'"
run_mcvo --help
expect_exit 0
