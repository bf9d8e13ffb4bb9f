. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a misspelt sweep key
printf 'scenario: scen.yaml\nseeds: [1]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:2: key .seeds.*unknown key'; expect_absent res; expect_absent work
