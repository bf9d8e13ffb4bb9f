. "$SRC/tests/bad_inputs/helpers.sh"
# an EuRoC CSV cell that is not a number
make_tum gt.tum 50
make_tum est.tum 50 0.01
printf '#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n0,0,0,0,1,0,0,0\n100000000,0,zero,0,1,0,0,0\n' > e.csv
run_mcvo eval --gt e.csv --est est.tum --json out.json
expect_exit 2; expect_err 'e\.csv:3: key .p_y'; expect_absent out.json
