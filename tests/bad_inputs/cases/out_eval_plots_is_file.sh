# `mcvo eval --plots FILE`: exit 2 before scoring, FILE unchanged.
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > gt.tum
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > est.tum
echo data > f.txt
snapshot f.txt
run_mcvo eval --gt gt.tum --est est.tum --plots f.txt
expect_exit 2
expect_err "f.txt: key '--plots': exists and is not a folder"
expect_unchanged f.txt
