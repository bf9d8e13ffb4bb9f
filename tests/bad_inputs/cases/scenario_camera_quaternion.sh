# an explicit camera whose quaternion is not a unit quaternion
printf 'rig:\n  cameras:\n    - {quaternion: [0, 0, 0, 2]}\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:3: key .rig\.cameras\[0\]\.quaternion.*unit'
