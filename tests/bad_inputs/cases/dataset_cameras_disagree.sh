. "$SRC/tests/bad_inputs/helpers.sh"
# cameras that list different frames
make_euroc ds
sed -i '$ d' ds/mav0/cam1/data.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/data\.csv.*2 images.*cam0/data\.csv'; expect_absent out; expect_unchanged ds
