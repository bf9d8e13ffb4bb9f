# `mcvo bench e2e --out /proc/x` refuses before rendering; `bench render --out FILE` keeps an existing file.
run_mcvo bench e2e --out /proc/x --work work
expect_exit 2
expect_err "/proc/x: key '--out': cannot be created"
expect_absent work
echo "# my notes" > notes.md
snapshot notes.md
run_mcvo bench render --out notes.md --frames 1
expect_exit 2
expect_err "notes.md: key '--out': exists; pass --force"
expect_unchanged notes.md
