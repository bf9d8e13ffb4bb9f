. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a trajectory axis value that is no preset: blamed on the trajectory key
printf 'scenario: scen.yaml\ntrajectory: [circle]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:2: key .trajectory.*circle'; expect_absent res; expect_absent work
