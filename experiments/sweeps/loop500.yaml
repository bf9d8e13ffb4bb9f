# #6's accuracy check: the default 4-camera rig (surround-2x2) at 640x480 and 20 Hz driving the
# default city loop (2 x 2 blocks of 80 m, about 10 m/s after a 3 s pull-away) for 60 s, about
# 570 m, by day and under NIR, five seeds; the front stereo pair on the same datasets for comparison.
#   mcvo sweep experiments/sweeps/loop500.yaml --out results/loop500 --jobs 2
# Each seed costs about as much as the whole sweep did with one (the report states this
# invocation's time); --set 'seed=[1]' for a single-seed look.
name: loop500
scenario: ../scenarios/default.yaml
set:
  - duration_s=60
lighting: [day, nir]
trajectory: [loop]
seed: [1, 2, 3, 4, 5]
cameras: [2, 4]
evals:
  - {name: gt, align: se3, assoc: nearest}
plot:
  x: num_cameras
  group: lighting
  metrics: [success_rate, endpoint_drift_pct, kitti_t_err_pct, kitti_r_err_deg_per_m]
report:
  description:
    - >-
      Issue #6's accuracy check: the default rig (surround-2x2, 4 cameras, 640x480, 20 Hz) driving the
      default loop of the procedural city for 60 s (a 3 s pull-away, then about 10 m/s round 2 x 2
      blocks of 80 m, four corners), by day and under NIR, five seeds; the VO on all four cameras and
      on the front stereo pair (cameras 0, 1) of the same images, checked against issue #6's
      targets (the Targets section; the real-time factor target, >= 1 for 4 cameras, is in the
      RTF column).
  compare: {column: num_cameras, baseline: "2"}
  targets:
    - {label: "day, 4 cameras: t_err <= 1 %", where: {lighting: day, num_cameras: 4}, metric: kitti_t_err_pct, max: 1.0}
    - {label: "day, 4 cameras: t_err aim 0.3 %", where: {lighting: day, num_cameras: 4}, metric: kitti_t_err_pct, max: 0.3}
    - {label: "day, 4 cameras: r_err <= 0.005 deg/m", where: {lighting: day, num_cameras: 4}, metric: kitti_r_err_deg_per_m, max: 0.005}
    - {label: "nir, 4 cameras: t_err <= 2 %", where: {lighting: nir, num_cameras: 4}, metric: kitti_t_err_pct, max: 2.0}
