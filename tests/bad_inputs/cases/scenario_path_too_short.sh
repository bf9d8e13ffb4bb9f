# a straight path shorter than the drive
printf 'duration_s: 20\ntrajectory:\n  preset: straight\n  length_m: 10\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:4: key .trajectory\.length_m.*lengthen the path'
