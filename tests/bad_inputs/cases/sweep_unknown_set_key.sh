. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a set: entry with an unknown key: the entry is named, not a job log
printf 'scenario: scen.yaml\nset:\n  - rig.bogus=1\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:3: key .set\[0\].*rig\.bogus.*unknown key'; expect_absent res; expect_absent work
