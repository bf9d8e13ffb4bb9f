# A front stereo pair on a slalom with suspension wobble: a short, attitude-rich sequence.
duration_s: 15
rig:
  preset: stereo
trajectory:
  preset: slalom
  length_m: 200
  slalom_amplitude_m: 2.5
  slalom_wavelength_m: 40
  speed_mps: 8
  wobble_deg: 0.3
