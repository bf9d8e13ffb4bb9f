. "$SRC/tests/bad_inputs/helpers.sh"
# a folder that is no dataset
make_euroc ds
rm -r ds/mav0 && touch ds/readme.txt
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'ds.*not a dataset'; expect_absent out; expect_unchanged ds
