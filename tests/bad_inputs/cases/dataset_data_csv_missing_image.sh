. "$SRC/tests/bad_inputs/helpers.sh"
# an image listed in data.csv that is missing
make_euroc ds
rm ds/mav0/cam1/data/50000000.png
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/data/50000000\.png.*data\.csv line 3.*missing'; expect_absent out; expect_unchanged ds
