. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a set: value the scenario refuses (width out of range)
printf 'scenario: scen.yaml\nset: [rig.width=2]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:2: key .set\[0\].*rig\.width'; expect_absent res; expect_absent work
