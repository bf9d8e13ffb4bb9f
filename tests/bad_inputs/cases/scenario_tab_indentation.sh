# a tab used for indentation: said so, with its line (yaml-cpp says "illegal map value")
printf 'duration_s: 1\nrig:\n\twidth: 64\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:3: .*tab is not allowed for indentation'
