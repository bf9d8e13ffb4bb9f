# `mcvo render --threads -1` is refused before any work, naming the flag; nothing is written.
run_mcvo render "" --out out --threads -1
expect_exit 2
expect_err '--threads'
expect_absent out
