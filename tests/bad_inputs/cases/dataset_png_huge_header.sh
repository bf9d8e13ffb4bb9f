. "$SRC/tests/bad_inputs/helpers.sh"

# a 138-byte PNG whose header claims 10^6 x 10^6 pixels: refused from the header against sensor.yaml,
# naming the image (was std::bad_alloc, no file named)
make_euroc ds
/usr/bin/python3 - ds/mav0/cam1/data/50000000.png <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 10**6, 10**6, 8, 0, 0, 0, 0))
png += chunk(b'IDAT', zlib.compress(b'\0' * 64)[:93]) + chunk(b'IEND', b'')
open(sys.argv[1], 'wb').write(png)
PY
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/data/50000000\.png.*1000000x1000000.*cam1/sensor\.yaml'; expect_absent out
! grep -q 'bad_alloc\|internal error' stderr.txt || { echo "internal error leaked"; exit 1; }
