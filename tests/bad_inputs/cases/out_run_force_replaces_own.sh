# An earlier `mcvo run` output is replaced only with --force; the dataset is never touched.
render_tiny ds --set rig.width=160 --set rig.height=120 --set duration_s=0.5
snapshot ds
run_mcvo run ds --out vo --quiet
expect_exit 0
grep -qx "mcvo run" vo/.mcvo-output || fail "vo/.mcvo-output does not name mcvo run"
echo "a note" > vo/note.txt
snapshot vo
run_mcvo run ds --out vo --quiet
expect_exit 2
expect_err "vo: key '--out': holds an earlier .mcvo run. output; pass --force to replace it"
expect_unchanged vo
run_mcvo run ds --out vo --quiet --force
expect_exit 0
[ -e vo/note.txt ] && fail "--force kept the old folder's files"
expect_absent .vo.partial
expect_unchanged ds
