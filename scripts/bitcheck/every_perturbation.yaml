# Every perturbation kind at once, for scripts/bitcheck/outputs.sh (not a shipped scenario).
name: perturbed
seed: 1
scene:
  stand: mixed_broadleaf
  size_m: [100, 100]
flight:
  plan: lawnmower
  lawnmower:
    altitude_m: 30
    speed_mps: 3
    line_spacing_m: 20
    margin_m: 10
payload:
  mount_pitch_deg: 30
system:
  front_end:
    degenerate_eigenvalue: 10
    all_plane_points: true
  imu_factors:
    min_sigma_rad: 0.002
duration_s: 40
perturb:
  - {type: noise, sensors: [lidar, imu, gnss], start_s: 5, end_s: 15, scale: 2, range_noise_pct: 0.5}
  - {type: occlusion, start_s: 0, end_s: 12, azimuth_deg: [0, 90]}
  - {type: occlusion, start_s: 1, end_s: 18, azimuth_deg: [300, 30], body_m: 2}
  - {type: outliers, start_s: 10, end_s: 20, ratio: 0.05}
  - {type: dropout, sensors: [lidar], start_s: 20, end_s: 21}
  - {type: dropout, sensors: [imu, stereo], start_s: 2, end_s: 2.5}
  - {type: clock, sensors: [lidar], start_s: 25, end_s: 30, offset_step_s: 0.01, drift_ppm: 50}
  - {type: clock, sensors: [gnss, imu], start_s: 1, end_s: 30, offset_step_s: 0.002}
  - {type: gnss_denial, start_s: 26, end_s: 32}
  - {type: low_light, start_s: 0, end_s: 3, scale: 0.3}
  - {type: blur, sensors: [multispectral], start_s: 1, end_s: 4, blur_px: 7}
  - {type: dynamic_agents, count: 5}
