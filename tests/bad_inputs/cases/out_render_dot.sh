# `mcvo render --out .` is refused before anything is rendered (it cannot be renamed into place).
mkdir w && cd w || fail "cd"
run_mcvo render "" --out . "${TINY_SETS[@]}"
expect_exit 2
expect_err "key '--out': names '\.', '\.\.' or '/'"
[ -z "$(ls -A)" ] || fail "render --out . left: $(ls -A)"
run_mcvo render "" --out .. "${TINY_SETS[@]}"
expect_exit 2
