. "$SRC/tests/bad_inputs/helpers.sh"
# a projection matrix with 11 numbers
make_kitti seq
sed -i '1s/ 0$//' seq/calib.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'calib\.txt:1: key .P0.*12 numbers.*11'; expect_absent out
