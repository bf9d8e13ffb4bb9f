# text where a number belongs
printf 'duration_s: long\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:1: key .duration_s.*number'
