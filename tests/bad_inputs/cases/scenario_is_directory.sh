# a scenario path that is a directory: clear error, not "basic_filebuf::underflow"
mkdir scen.yaml
run_mcvo scenario check scen.yaml
expect_exit 2; expect_err 'scen\.yaml.*is a directory'
! grep -q 'underflow\|internal error' stderr.txt || { echo "internal error leaked"; exit 1; }
