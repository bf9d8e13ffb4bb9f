# `mcvo frobnicate` names the unknown subcommand (not "A subcommand is required") and exits 2.
run_mcvo frobnicate
expect_exit 2
expect_err "unknown subcommand 'frobnicate'"
