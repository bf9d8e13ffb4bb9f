# Like default.yaml, but at walking-pace-to-town speed: 5 m/s (more overlap between frames).
duration_s: 20
rig:
  preset: surround-2x2
trajectory:
  preset: loop
  speed_mps: 5
