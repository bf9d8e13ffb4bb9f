# VO options for `mcvo run DATASET --out DIR --config experiments/configs/vo.yaml`.
# Every key is optional: absent keys keep the defaults of vo::VoOptions (docs/vo.md lists all),
# unknown keys are an error naming this file and line. --set key=value overrides this file.
selection:
  points_per_camera: 1500   # at 640x480; scaled with image area
depth:
  source: mapper            # mapper (stereo partner) | groundtruth (CameraImage::depth_m; tests only)
photometric:
  # The rig's own light in the images. Rigs that list their lamps (every `nir` dataset that
  # mcvo renders) turn it on by themselves through rig_lamps; set this true only for a rig
  # that carries a lamp without listing it (the lamp is then put at each camera centre).
  active_illumination: false
  rig_lamps: true           # lamps listed in the rig's calibration are on (turns active_illumination on)
mapper:
  enabled: true
  threaded: false           # inline: bit-identical repeats
  window: 7
