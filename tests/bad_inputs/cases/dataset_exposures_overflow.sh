. "$SRC/tests/bad_inputs/helpers.sh"
# exposure 1e999 (was "internal error: stod" without file or line)
make_euroc ds
sed -i 's/^0,0.004/0,1e999/' ds/mav0/cam1/exposures.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/exposures\.csv:2: key .exposure.*1e999'; expect_absent out; expect_unchanged ds
