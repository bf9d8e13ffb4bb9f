. "$SRC/tests/bad_inputs/helpers.sh"
# a data.csv timestamp that is not an integer
make_euroc ds
sed -i 's/^50000000,/5e7,/' ds/mav0/cam0/data.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/data\.csv:3: .*integer nanoseconds.*5e7'; expect_absent out; expect_unchanged ds
