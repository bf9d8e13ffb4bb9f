. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a scenario variant whose file does not exist
printf 'scenario: scen.yaml\nscenarios:\n  - {name: a, file: gone.yaml}\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:3: key .scenarios\[0\]\.file.*gone\.yaml'; expect_absent res; expect_absent work
