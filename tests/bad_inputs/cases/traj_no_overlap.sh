. "$SRC/tests/bad_inputs/helpers.sh"
# an estimate whose stamps never meet the ground truth
make_tum gt.tum 50
make_tum est.tum 50 0.01
awk 'NR>1 {$1 = $1 + 1000} {print}' est.tum > x && mv x est.tum
run_mcvo eval --gt gt.tum --est est.tum --json out.json
expect_exit 2; expect_err 'est\.tum.*gt\.tum'; expect_absent out.json
