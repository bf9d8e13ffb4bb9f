# `mcvo eval --json /proc/x/eval.json`: exit 2 naming the given path.
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > gt.tum
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > est.tum
run_mcvo eval --gt gt.tum --est est.tum --json /proc/x/eval.json
expect_exit 2
expect_err "^mcvo: error: /proc/x/eval.json: key '--json': cannot be created"
