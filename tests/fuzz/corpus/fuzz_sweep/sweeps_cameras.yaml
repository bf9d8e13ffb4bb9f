# Camera-count sweep: success rate and drift for 2, 4, 6, 8 and 10 cameras of one surround-5x2
# rig (5 stereo pairs at 0, 72, 144, 216, 288 degrees), by day, NIR and unlit, two seeds.
# Each of the 6 datasets is rendered once with all 10 cameras; the VO runs on the first N.
#   mcvo sweep experiments/sweeps/cameras.yaml --out results/cameras --jobs 2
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
seed: [1, 2]
cameras: [2, 4, 6, 8, 10]
evals:
  - {name: gt, align: se3, assoc: nearest}
plot:
  x: num_cameras
  group: lighting
  metrics: [success_rate, endpoint_drift_pct, kitti_t_err_pct, realtime_factor]
