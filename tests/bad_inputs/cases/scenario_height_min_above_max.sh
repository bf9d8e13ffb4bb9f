# scene.height_min_m > scene.height_max_m is blamed on those keys, not on scene.block_m
printf 'scene:\n  block_m: 80\n  height_min_m: 40\n  height_max_m: 20\n' > s.yaml
run_mcvo scenario check s.yaml
expect_exit 2; expect_err 's\.yaml:3: key .scene\.height_min_m.*min <= max'
! grep -q 'block_m' stderr.txt || { echo "blamed on block_m"; exit 1; }
