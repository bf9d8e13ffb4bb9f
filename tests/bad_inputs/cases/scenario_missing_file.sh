# a scenario file that does not exist
run_mcvo scenario check nope.yaml
expect_exit 2; expect_err 'nope\.yaml.*not found'
