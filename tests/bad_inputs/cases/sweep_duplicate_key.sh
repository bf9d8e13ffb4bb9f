. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a duplicate key in a sweep file
printf 'scenario: scen.yaml\nseed: [1]\nseed: [2]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:3: key .seed.*duplicate'; expect_absent res; expect_absent work
