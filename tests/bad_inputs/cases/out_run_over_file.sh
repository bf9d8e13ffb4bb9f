# `mcvo run DS --out FILE` where FILE is a regular file: refused, the file kept.
render_tiny ds
echo "a user's file" > file.txt
snapshot file.txt
run_mcvo run ds --out file.txt --force
expect_exit 2
expect_err "file.txt: key '--out': exists and is not a folder"
expect_unchanged file.txt
