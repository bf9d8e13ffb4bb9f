. "$SRC/tests/bad_inputs/helpers.sh"
# a left image without its right image
make_kitti seq
rm seq/image_1/000001.png
run_mcvo run seq --out out
expect_exit 2; expect_err 'image_1.*1 images.*image_0.*2'; expect_absent out
