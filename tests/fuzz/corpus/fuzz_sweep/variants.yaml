name: fz
scenario: scenario.yaml
set: [duration_s=1]
scenarios:
  - {name: a, set: [seed=2]}
  - {name: b, file: scenario.yaml}
lighting: [day, nir]
seed: [1, 2]
cameras: [2, {name: st, cameras: [0, 1]}]
evals:
  - {name: gt, align: se3}
  - {name: mocap, gt: mocap.tum, align: sim3, assoc: interp}
%%
name=fz2
plot.x=lighting
