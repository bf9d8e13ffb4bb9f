# a GMM table path that is a directory: named as a directory, not "file is empty"
mkdir pf.csv
run_mcvo gmm pf.csv --json g.json
expect_exit 2; expect_err 'pf\.csv.*directory'; expect_absent g.json
