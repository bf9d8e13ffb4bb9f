. "$SRC/tests/bad_inputs/helpers.sh"

# a text file named .png
make_euroc ds
echo 'not an image' > ds/mav0/cam0/data/50000000.png
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/data/50000000\.png'; expect_absent out
! grep -qi 'libpng' stderr.txt || { echo "libpng noise on stderr"; exit 1; }
