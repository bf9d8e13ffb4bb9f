. "$SRC/tests/bad_inputs/helpers.sh"
# a data.csv that is a directory
make_euroc ds
rm ds/mav0/cam0/data.csv && mkdir ds/mav0/cam0/data.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/data\.csv.*directory'; expect_absent out; expect_unchanged ds
