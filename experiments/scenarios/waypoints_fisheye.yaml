# Two explicit fisheye cameras (front and rear) following waypoints with arrival times.
duration_s: 12
rig:
  rate_hz: 20
  cameras:
    - model: kannala-brandt
      width: 640
      height: 480
      intrinsics: [200, 200, 319.5, 239.5]
      distortion: [0, 0, 0, 0]
      max_theta_deg: 95
      xyz: [0.5, 0, 1.6]
      quaternion: [-0.5, 0.5, -0.5, 0.5]    # camera z along body x (forward)
    - model: kannala-brandt
      width: 640
      height: 480
      intrinsics: [200, 200, 319.5, 239.5]
      distortion: [0, 0, 0, 0]
      max_theta_deg: 95
      xyz: [-0.5, 0, 1.6]
      quaternion: [0.5, 0.5, -0.5, -0.5]    # camera z along body -x (rearward)
trajectory:
  preset: waypoints
  start_speed_mps: 0
  waypoints:
    # A gentle S along the street y = 0 (the earlier path left the street and drove into a
    # building at t = 10.9 s, which mcvo render now refuses).
    - {xy: [0, 0], t_s: 0}
    - {xy: [30, 1.5], t_s: 5}
    - {xy: [70, -1.5], t_s: 9}
    - {xy: [100, 0], t_s: 12}
