# --set of a key that does not exist
run_mcvo scenario check "" --set rig.bogus=3
expect_exit 2; expect_err 'key .rig\.bogus.*unknown key'
