# Sensor sets over the canopy (the paper's multimodal vs single-modality success), at three
# noise levels. The stack runs on LiDAR + IMU (+ GNSS); the paper's stereo + IMU and mono + IMU
# sets wait for a visual front end, which the stack does not have yet.
name: sensors
base: ../scenarios/over_canopy_lawnmower.yaml
axes:
  - key: perturb.noise.range_noise_pct
    values: [0, 10, 20]
  - name: sensors
    zip:
      system.gps.enabled: [true, false, false]
      system.imu_factors.enabled: [true, true, false]
    labels: [lidar_imu_gnss, lidar_imu, lidar]
seeds: 5
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged]
success: {ate_max_m: 1.0}
