. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# cameras: [5] on a 2-camera rig
printf 'scenario: scen.yaml\ncameras: [5]\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:2: key .cameras\[0\].*2 camera'; expect_absent res; expect_absent work
