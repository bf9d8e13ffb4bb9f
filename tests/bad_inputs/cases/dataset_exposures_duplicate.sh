. "$SRC/tests/bad_inputs/helpers.sh"
# two exposures for one image
make_euroc ds
printf '0,0.005\n' >> ds/mav0/cam0/exposures.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/exposures\.csv:5: .*line 2 already'; expect_absent out; expect_unchanged ds
