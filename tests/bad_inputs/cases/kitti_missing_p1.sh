. "$SRC/tests/bad_inputs/helpers.sh"
# calib.txt without P1: the message names P1 (was reported as key P0)
make_kitti seq
printf 'P0: 30 0 16 0 0 30 12 0 0 0 1 0\nP2: 30 0 16 0 0 30 12 0 0 0 1 0\n' > seq/calib.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'calib\.txt: key .P1.*P1 is not given'; expect_absent out
