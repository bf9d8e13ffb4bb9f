# Runs for the quality-indicator study (experiments/gmm/study.py drives it): per lighting, two
# sequences of the default 4-camera loop (seed 1 to train the GMM on, seed 2 held out), the VO on
# the full rig and on the front stereo pair, each scored three ways: against the exact ground
# truth, and against the simulated motion capture (mocap.tum: 120 Hz, clock offset, jitter,
# dropouts) with nearest-timestamp and with interpolating association.
name: gmm
scenario: ../scenarios/default.yaml
set:
  - rig.width=320
  - rig.height=240
  - duration_s=20
lighting: [day, nir, unlit]
seed: [1, 2]
cameras:
  - {name: full, cameras: all}
  - {name: stereo, cameras: [0, 1]}
evals:
  - {name: gt, gt: "", align: se3, assoc: nearest}
  - {name: mocap-nearest, gt: mocap.tum, align: se3, assoc: nearest}
  - {name: mocap-interp, gt: mocap.tum, align: se3, assoc: interp}
plot:
  x: lighting
  group: camera_set
  metrics: [success_rate, ate_trans_rmse_m]
