# a list instead of a map at the top
printf -- '- duration_s: 1\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:1: .*map at the top level'
