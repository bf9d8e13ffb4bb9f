. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a lighting given twice (was an internal error "duplicate job id" after creating the work folder)
printf 'scenario: scen.yaml\nlighting: [day, day]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:2: key .lighting\[1\].*twice'; expect_absent res; expect_absent work
