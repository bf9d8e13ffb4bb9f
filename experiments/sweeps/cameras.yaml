# Camera-count sweep: success rate and drift for 2, 4, 6, 8 and 10 cameras of one surround-5x2
# rig (5 stereo pairs at 0, 72, 144, 216, 288 degrees), by day, NIR and unlit, five seeds (each
# seed is another city and other noise; tables give the mean and a 95 % Student-t interval).
# Each of the 6 datasets is rendered once with all 10 cameras; the VO runs on the first N.
#   mcvo sweep experiments/sweeps/cameras.yaml --out results/sweep --jobs 2
# Low resolution and 10 s sequences keep it to tens of minutes on 2 cores; raise rig.width /
# rig.height / duration_s (e.g. --set 'set=[...]') for a closer look.
name: cameras
scenario: ../scenarios/default.yaml
set:
  - rig.preset=surround-5x2
  - rig.width=320
  - rig.height=240
  - duration_s=10
lighting: [day, nir, unlit]
trajectory: [loop]
seed: [1, 2, 3, 4, 5]
cameras: [2, 4, 6, 8, 10]
evals:
  - {name: gt, align: se3, assoc: nearest}
plot:
  x: num_cameras
  group: lighting
  metrics: [success_rate, endpoint_drift_pct, kitti_t_err_pct, realtime_factor]
report:
  description:
    - >-
      The default scenario (urban loop, 10 s, pulling away from standstill to 10 m/s) with the
      surround-5x2 rig (five stereo pairs at 0, 72, 144, 216 and 288 degrees, 320x240), by day, NIR
      and unlit night, five seeds (a seed changes the city and the noise). Each dataset is rendered
      once with all ten cameras; the VO runs on the first N (N = 2: the front pair; 4: front and
      front-left pairs; ...), in synchronous mode, so every figure repeats for a given binary and
      CPU. Scored against the exact ground truth (SE(3) alignment).
  compare: {column: num_cameras, baseline: "2"}
