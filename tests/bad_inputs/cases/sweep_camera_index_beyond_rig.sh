. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a named camera set with an index the rig does not have
printf 'scenario: scen.yaml\ncameras:\n  - {name: side, cameras: [0, 3]}\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:3: key .cameras\[0\].*got 3'; expect_absent res; expect_absent work
