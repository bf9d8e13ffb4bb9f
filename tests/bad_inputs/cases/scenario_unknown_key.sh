# a misspelt key is refused with the known keys listed
printf 'duration_s: 1\nduraton_s: 2\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:2: key .duraton_s.*unknown key'
