awk 'BEGIN { srand(3); print "t_ns,num_observations,pos_err_m,rot_err_deg"; for (i = 0; i < 60; i++) printf "%d,%d,%.4f,%.4f\n", i, 50 + int(100 * rand()), rand(), rand() }' > pf.csv
# --columns a,a would fit a singular model: refused
run_mcvo gmm pf.csv --k 2 --columns pos_err_m,pos_err_m --json g.json
expect_exit 2; expect_err 'columns.*pos_err_m.*twice'; expect_absent g.json
