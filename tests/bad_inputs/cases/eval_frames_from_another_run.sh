. "$SRC/tests/bad_inputs/helpers.sh"

# --frames whose stamps do not match the estimate (another run): a warning on stderr
make_tum gt.tum 30
make_tum est.tum 30 0.01
awk 'BEGIN { print "timestamp_ns,quality"; for (i = 0; i < 30; i++) printf "%.0f,good\n", i * 100000000 + 3000000 }' > frames.csv
run_mcvo eval --gt gt.tum --est est.tum --frames frames.csv
expect_exit 0; expect_err 'warning: .*frames\.csv.*another run'
