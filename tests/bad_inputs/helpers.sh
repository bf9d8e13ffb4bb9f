# Helpers shared by the bad-input cases (sourced by a case: . "$SRC/tests/bad_inputs/helpers.sh").
# Everything is written by hand into the current (temporary) folder, so no case needs a render.

# make_png FILE W H : an 8-bit grey PNG (written directly: oiiotool takes most of a second).
make_png() {
  /usr/bin/python3 - "$@" <<'PY'
import struct, sys, zlib
w, h = int(sys.argv[2]), int(sys.argv[3])
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
raw = b''.join(b'\0' + bytes([128]) * w for _ in range(h))
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) +
                             chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
PY
}

# sensor_yaml INDEX PARTNER : mcvo's sensor.yaml for a 32x24 pinhole camera 0.2 m right of the last.
sensor_yaml() {
  cat <<YAML
sensor_type: camera
comment: hand-made camera $1
T_BS:
  cols: 4
  rows: 4
  data: [0, 0, 1, 0,
         -1, 0, 0, $(awk "BEGIN{print -0.2*$1}"),
         0, -1, 0, 1.5,
         0, 0, 0, 1]
rate_hz: 20
resolution: [32, 24]
camera_model: pinhole
intrinsics: [30, 30, 16, 12]
distortion_model: none
distortion_coefficients: []
name: cam$1
stereo_partner: $2
YAML
}

# make_euroc DIR : a 2-camera stereo dataset, 3 frames at 20 Hz, with exposures and ground truth.
make_euroc() {
  local d=$1 i t
  make_png "$d.grey.png" 32 24
  for i in 0 1; do
    mkdir -p "$d/mav0/cam$i/data"
    sensor_yaml "$i" "$((1 - i))" > "$d/mav0/cam$i/sensor.yaml"
    printf '#timestamp [ns],filename\n' > "$d/mav0/cam$i/data.csv"
    printf '#timestamp [ns],exposure [s]\n' > "$d/mav0/cam$i/exposures.csv"
    for t in 0 50000000 100000000; do
      cp "$d.grey.png" "$d/mav0/cam$i/data/$t.png"
      printf '%s,%s.png\n' "$t" "$t" >> "$d/mav0/cam$i/data.csv"
      printf '%s,0.004\n' "$t" >> "$d/mav0/cam$i/exposures.csv"
    done
  done
  rm "$d.grey.png"
  printf 'comment: hand-made body\nilluminators: []\n' > "$d/mav0/body.yaml"
  mkdir -p "$d/mav0/state_groundtruth_estimate0"
  printf '#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n0,0,0,0,1,0,0,0\n50000000,0.5,0,0,1,0,0,0\n100000000,1,0,0,1,0,0,0\n' \
    > "$d/mav0/state_groundtruth_estimate0/data.csv"
}

# make_kitti DIR : a KITTI odometry layout with 2 stereo pairs at 32x24.
make_kitti() {
  local d=$1 k
  mkdir -p "$d/image_0" "$d/image_1"
  printf 'P0: 30 0 16 0 0 30 12 0 0 0 1 0\nP1: 30 0 16 -15 0 30 12 0 0 0 1 0\n' > "$d/calib.txt"
  make_png "$d/image_0/000000.png" 32 24
  cp "$d/image_0/000000.png" "$d/image_0/000001.png"
  cp "$d/image_0/000000.png" "$d/image_1/000000.png"
  cp "$d/image_0/000000.png" "$d/image_1/000001.png"
  printf '0.0\n0.1\n' > "$d/times.txt"
}

# make_tum FILE N [DX] : N poses at 10 Hz along a circle (DX shifts x, for an "estimate").
make_tum() {
  awk -v n="$2" -v dx="${3:-0}" 'BEGIN { print "# t tx ty tz qx qy qz qw";
    for (i = 0; i < n; i++) { a = 0.1 * i; printf "%.1f %.6f %.6f 0 0 0 0 1\n", a, cos(a) + dx, sin(a) } }' > "$1"
}

# A minimal scenario (small, short) and a sweep header using it.
small_scenario() {
  cat <<YAML
duration_s: 0.1
rig:
  preset: stereo
  width: 64
  height: 48
YAML
}
