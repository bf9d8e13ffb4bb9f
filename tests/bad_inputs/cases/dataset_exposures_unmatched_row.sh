. "$SRC/tests/bad_inputs/helpers.sh"
# an exposures.csv row for a time no image has
make_euroc ds
printf '12345,0.004\n' >> ds/mav0/cam1/exposures.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/exposures\.csv:5: key .timestamp.*12345'; expect_absent out; expect_unchanged ds
