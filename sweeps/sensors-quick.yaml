# sensors.yaml's quick variant: 60 s over the canopy, no extra noise, 2 seeds.
name: sensors-quick
base: ../scenarios/over_canopy_lawnmower.yaml
set:
  duration_s: 60
axes:
  - name: sensors
    zip:
      system.gps.enabled: [true, false, false]
      system.imu_factors.enabled: [true, true, false]
    labels: [lidar_imu_gnss, lidar_imu, lidar]
seeds: 2
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged]
