. "$SRC/tests/bad_inputs/helpers.sh"

# a PNG whose image data fails its CRC: libpng prints "libpng error: IDAT: CRC error" itself;
# mcvo silences the library and reports one clean error naming the file
make_euroc ds
/usr/bin/python3 - ds/mav0/cam1/data/0.png <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
idat = chunk(b'IDAT', zlib.compress(b''.join(b'\0' + bytes([128]) * 32 for _ in range(24))))
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 32, 24, 8, 0, 0, 0, 0))
open(sys.argv[1], 'wb').write(png + idat[:-4] + b'\0\0\0\0' + chunk(b'IEND', b''))
PY
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/data/0\.png.*(decode|read)'; expect_absent out
! grep -qi 'libpng' stderr.txt || { echo "libpng noise on stderr"; cat stderr.txt; exit 1; }
[ "$(grep -c . stderr.txt)" -eq 1 ] || { echo "more than one error reported"; cat stderr.txt; exit 1; }
