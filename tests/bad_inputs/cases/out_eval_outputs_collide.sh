# Two outputs of one eval naming the same file are refused.
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > gt.tum
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > est.tum
run_mcvo eval --gt gt.tum --est est.tum --json m.out --md ./m.out
expect_exit 2
expect_err "m.out: key '--md': is the same path"
expect_absent m.out
