. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# an unknown key in a scenario variant's set
printf 'scenario: scen.yaml\nscenarios:\n  - {name: a}\n  - {name: b, set: [rig.nope=2]}\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:4: key .scenarios\[1\]\.set\[0\].*rig\.nope'; expect_absent res; expect_absent work
