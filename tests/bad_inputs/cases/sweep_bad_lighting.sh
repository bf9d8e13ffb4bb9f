. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a lighting value that does not exist
printf 'scenario: scen.yaml\nlighting: [dusk]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml.*dusk'; expect_absent res; expect_absent work
