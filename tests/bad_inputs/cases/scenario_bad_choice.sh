# a lighting that does not exist
printf 'lighting: dusk\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:1: key .lighting.*dusk.*day\|nir\|unlit'
