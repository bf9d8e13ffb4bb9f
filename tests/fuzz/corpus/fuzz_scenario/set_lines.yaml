# The default scenario: a 4-camera surround rig (two stereo pairs, front and back) driving a
# loop around 2x2 city blocks at 10 m/s by day. Every key not given here keeps its built-in
# default; `mcvo scenario check experiments/scenarios/default.yaml` prints them all and
# docs/scenario.md lists every key.
duration_s: 20
seed: 1
lighting: day
rig:
  preset: surround-2x2
  model: pinhole
  width: 640
  height: 480
  hfov_deg: 90
  baseline_m: 0.5
  mount_height_m: 1.6
  rate_hz: 20
trajectory:
  preset: loop
  speed_mps: 10
  start_speed_mps: 0
  ramp_s: 3
  block_m: 80          # must match the scene's street grid
  loop_blocks_x: 2
  loop_blocks_y: 2
dataset:
  write_depth: false
mocap:
  enabled: true
  rate_hz: 120
%%
rig.preset=ring-3
duration_s=2
lighting=nir
