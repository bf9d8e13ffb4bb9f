# Cut-down run of paper.yaml (4-6 s per dataset instead of 20-40 s) that fits one session on 2 cores:
#   mcvo sweep experiments/paper/paper_short.yaml --out results/paper --jobs 2
# The paper-style comparison (after Liu et al., IROS 2018): five scenarios, each driven with one
# stereo pair (cameras 0, 1: the front pair) and with the full surround-5x2 rig (5 pairs) on
# the same images. One table (t_err, r_err, ATE, success, resets, RTF) and plots:
#   mcvo sweep experiments/paper/paper.yaml --out results/paper --jobs 2
# See README.md beside this file for the scenario definitions and the reading.
name: paper-short
scenario: ../scenarios/default.yaml
set:
  - rig.preset=surround-5x2
  - rig.width=320
  - rig.height=240
  - trajectory.preset=loop
# Five seeds per scenario (another city, other noise): every table gives the mean and a 95 %
# Student-t interval over them.
seed: [1, 2, 3, 4, 5]
scenarios:
  - name: day-slow
    set: [lighting=day, trajectory.speed_mps=5, duration_s=4]
  - name: day-fast-long
    set: [lighting=day, trajectory.speed_mps=15, duration_s=6]
  - name: nir
    set: [lighting=nir, trajectory.speed_mps=10, duration_s=4]
  - name: nir-fast
    set: [lighting=nir, trajectory.speed_mps=15, duration_s=4]
  - name: unlit
    set: [lighting=unlit, trajectory.speed_mps=10, duration_s=4]
cameras:
  - {name: stereo, cameras: [0, 1]}
  - {name: full, cameras: all}
evals:
  - {name: gt, align: se3, assoc: nearest, plots: true}
plot:
  x: scenario
  group: camera_set
  metrics: [success_rate, kitti_t_err_pct, kitti_r_err_deg_per_m, ate_trans_rmse_m, realtime_factor]
report:
  description:
    - >-
      The paper-style comparison after Liu et al., IROS 2018: five scenarios (day-slow 5 m/s,
      day-fast-long 15 m/s, nir 10 m/s, nir-fast 15 m/s, unlit 10 m/s; the sweep file's scenarios), cut down to 4 s per dataset (6 s for day-fast-long) instead of 20-40 s; the vehicle pulls away from standstill over the first 3 s, so "fast" and "long" are only nominal here.
      Each dataset: surround-5x2 rig (10 cameras, 320x240), five seeds; the VO on the front stereo
      pair (cameras 0, 1) and on all ten cameras of the same images. The paper's finding to check:
      the full rig drifts less than one stereo pair, most of all at night. The comparison below
      gives, per scenario, how many times the pair's error is the rig's and whether the 95 %
      intervals separate.
  compare: {column: camera_set, baseline: stereo}
