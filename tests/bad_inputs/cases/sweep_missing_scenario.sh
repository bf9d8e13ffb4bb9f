. "$SRC/tests/bad_inputs/helpers.sh"
small_scenario > scen.yaml
# a sweep whose scenario does not exist: refused before any job
printf 'name: t\nscenario: nope.yaml\n' > sw.yaml
run_mcvo sweep sw.yaml --out res --work work
expect_exit 2; expect_err 'sw\.yaml:2: key .scenario.*nope\.yaml'; expect_absent res; expect_absent work
