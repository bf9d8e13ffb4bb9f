# `mcvo render --out FILE` where FILE is a regular file: refused, the file kept.
echo "a user's file" > file.txt
snapshot file.txt
run_mcvo render "" --out file.txt "${TINY_SETS[@]}"
expect_exit 2
expect_err "file.txt: key '--out': exists and is not a folder"
expect_unchanged file.txt
