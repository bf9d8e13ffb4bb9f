. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a vo.config file that does not exist
printf 'scenario: scen.yaml\nvo:\n  config: novo.yaml\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:3: key .vo\.config.*novo\.yaml'; expect_absent res; expect_absent work
