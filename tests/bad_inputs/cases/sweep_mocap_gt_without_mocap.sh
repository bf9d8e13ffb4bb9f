. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# an evaluation against mocap.tum while the scenario writes no mocap
printf 'scenario: scen.yaml\nset: [mocap.enabled=false]\nevals:\n  - {name: m, gt: mocap.tum}\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:4: key .evals\[0\]\.gt.*mocap\.enabled'; expect_absent res; expect_absent work
