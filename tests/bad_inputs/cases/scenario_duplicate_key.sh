# duplicate top-level key in a scenario: refused (yaml-cpp alone would keep the first), naming file, line, key
cp "$SRC/experiments/scenarios/default.yaml" s.yaml && printf 'duration_s: 2\nduration_s: 3\n' >> s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:[0-9]+: key .duration_s.*duplicate'
