# #6's accuracy check: the default 4-camera rig (surround-2x2) at 640x480 and 20 Hz driving the
# default city loop (2 x 2 blocks of 80 m, about 10 m/s after a 3 s pull-away) for 60 s, about
# 570 m, by day and under NIR; the front stereo pair on the same datasets for comparison.
#   mcvo sweep experiments/sweeps/loop500.yaml --out results/loop500 --jobs 2
# About 20 minutes on 2 cores at the VO's present speed (real-time factor about 0.1 for 4 cameras).
name: loop500
scenario: ../scenarios/default.yaml
set:
  - duration_s=60
lighting: [day, nir]
trajectory: [loop]
seed: [1]
cameras: [2, 4]
evals:
  - {name: gt, align: se3, assoc: nearest}
plot:
  x: num_cameras
  group: lighting
  metrics: [success_rate, endpoint_drift_pct, kitti_t_err_pct, kitti_r_err_deg_per_m]
