awk 'BEGIN { srand(3); print "t_ns,num_observations,pos_err_m,rot_err_deg"; for (i = 0; i < 5; i++) printf "%d,%d,%.4f,%.4f\n", i, 50 + int(100 * rand()), rand(), rand() }' > pf.csv
# fewer rows than the model has parameters per component
run_mcvo gmm pf.csv --k 4 --json g.json
expect_exit 2; expect_err 'pf\.csv.*K\*\(dimension\+1\)'; expect_absent g.json
