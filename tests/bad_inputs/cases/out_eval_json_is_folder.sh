# `mcvo eval --json DIR`: exit 2 before scoring, no DIR.tmp-* left behind.
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > gt.tum
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > est.tum
mkdir d
run_mcvo eval --gt gt.tum --est est.tum --json d
expect_exit 2
expect_err "d: key '--json': is a folder"
[ -z "$(ls -A d)" ] || fail "d not empty"
[ -z "$(find . -maxdepth 1 -name 'd.tmp-*')" ] || fail "staging file left: $(ls -A)"
run_mcvo eval --gt gt.tum --est est.tum --md new/
expect_exit 2
expect_err "new/: key '--md': names a folder"
expect_absent new
