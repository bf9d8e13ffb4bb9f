. "$SRC/tests/bad_inputs/helpers.sh"
# times that go backwards
make_kitti seq
printf '0.1\n0.0\n' > seq/times.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'times\.txt:2: .*increase'; expect_absent out
