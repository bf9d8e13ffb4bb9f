. "$SRC/tests/bad_inputs/helpers.sh"
# exposures.csv without a row for one image (was exposure 0, silently)
make_euroc ds
sed -i '$ d' ds/mav0/cam0/exposures.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/exposures\.csv.*none for 100000000.*data\.csv line 4'; expect_absent out; expect_unchanged ds
