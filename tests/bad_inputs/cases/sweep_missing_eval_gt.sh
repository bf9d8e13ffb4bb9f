. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# an evaluation against a reference the dataset will not hold
printf 'scenario: scen.yaml\nevals:\n  - {name: gt}\n  - {name: m, gt: other.tum}\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:4: key .evals\[1\]\.gt.*other\.tum'; expect_absent res; expect_absent work
