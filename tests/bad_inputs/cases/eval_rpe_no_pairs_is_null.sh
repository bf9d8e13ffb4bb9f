. "$SRC/tests/bad_inputs/helpers.sh"

# RPE with 0 pairs: written as null (not rmse 0.0, a perfect score), with a warning on stderr
make_tum gt.tum 20
make_tum est.tum 20 0.01
run_mcvo eval --gt gt.tum --est est.tum --delta 1000 --json out.json
expect_exit 0; expect_err 'warning: .*no RPE pair'
grep -q '"rpe_trans_rmse_m": null' out.json || { echo "rpe_trans_rmse_m is not null"; cat out.json; exit 1; }
