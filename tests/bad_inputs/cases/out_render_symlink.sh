# `mcvo render --out LINK` where LINK is a symbolic link to a user's folder: refused, folder kept.
mkdir mine && echo keep > mine/a.txt && ln -s mine link
snapshot mine
run_mcvo render "" --out link --force "${TINY_SETS[@]}"
expect_exit 2
expect_err "link: key '--out': is a symbolic link"
expect_unchanged mine
[ -L link ] || fail "the link was replaced"
