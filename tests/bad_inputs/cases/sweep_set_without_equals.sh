. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a set: entry without '=': refused with its line before any job
printf 'scenario: scen.yaml\nset:\n  - duration_s=0.1\n  - rig.width\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:4: key .set\[1\].*key\.path=value'; expect_absent res; expect_absent work
