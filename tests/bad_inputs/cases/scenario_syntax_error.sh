# unbalanced flow list: YAML syntax error with the line
printf 'duration_s: 1\nrig:\n  width: [64, 48\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:[0-9]+: .*syntax'
