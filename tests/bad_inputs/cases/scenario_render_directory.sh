# render of a scenario path that is a directory: exit 2 and no dataset left behind
mkdir scen
run_mcvo render scen --out ds
expect_exit 2; expect_err 'scen.*is a directory'; expect_absent ds
