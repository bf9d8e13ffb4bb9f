. "$SRC/tests/bad_inputs/helpers.sh"

# an image width below the bound
small_scenario | sed 's/width: 64/width: 4/' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:4: key .rig\.width.*outside'
