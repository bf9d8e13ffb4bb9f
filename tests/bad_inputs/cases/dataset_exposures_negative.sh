. "$SRC/tests/bad_inputs/helpers.sh"
# a negative exposure
make_euroc ds
sed -i 's/^50000000,0.004/50000000,-5/' ds/mav0/cam0/exposures.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/exposures\.csv:3: key .exposure.*-5'; expect_absent out; expect_unchanged ds
