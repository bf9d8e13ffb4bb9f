. "$SRC/tests/bad_inputs/helpers.sh"

# a PNG with a broken body: one clean error naming the file, no libpng noise around it
make_euroc ds
head -c 60 ds/mav0/cam0/data/0.png > x && mv x ds/mav0/cam0/data/0.png
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/data/0\.png'; expect_absent out
! grep -qi 'libpng' stderr.txt || { echo "libpng noise on stderr"; cat stderr.txt; exit 1; }
