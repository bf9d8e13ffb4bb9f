. "$SRC/tests/bad_inputs/helpers.sh"

# duplicate key inside a nested map: named with its dotted path and the line of the repeat
small_scenario > s.yaml && printf '  width: 96\n' >> s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:6: key .rig\.width.*duplicate.*line 4'
