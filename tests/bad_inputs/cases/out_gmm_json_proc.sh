# `mcvo gmm T.csv --json /proc/x/gmm.json`: exit 2 naming the given path; --json T.csv refused too.
{ echo "num_observations,pos_err_m,rot_err_deg"; for i in $(seq 1 40); do echo "$((i * 7 % 50)),0.0$((i % 9)),0.$((i % 5))"; done; } > t.csv
run_mcvo gmm t.csv --json /proc/x/gmm.json
expect_exit 2
expect_err "^mcvo: error: /proc/x/gmm.json: key '--json': cannot be created"
snapshot t.csv
run_mcvo gmm t.csv --per-frame t.csv --force
expect_exit 2
expect_err "t.csv: key '--per-frame': is one of the command's inputs"
expect_unchanged t.csv
