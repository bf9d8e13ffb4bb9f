# `mcvo render "" --out DIR` where DIR holds a user's files: refused (also with --force), files kept.
mkdir -p mine/sub && echo "keep me" > mine/notes.txt && echo 1 > mine/sub/a.csv
snapshot mine
run_mcvo render "" --out mine "${TINY_SETS[@]}"
expect_exit 2
expect_err "mine: key '--out': exists and was not made by .mcvo render."
expect_unchanged mine
run_mcvo render "" --out mine --force "${TINY_SETS[@]}"
expect_exit 2
expect_unchanged mine
