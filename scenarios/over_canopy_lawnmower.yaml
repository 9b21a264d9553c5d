# Over-canopy survey (thesis ch. 6: ~30 m altitude, 3 m/s, 20 m line spacing) over the default
# 1 ha mixed broadleaf forest. This is also the flight `sylva run` makes with no file. The stack
# here departs from its defaults, which suit open ground or the understorey better, in three ways:
# - it keeps the LiDAR's weaker directions over the canopy (degeneracy threshold 10, not 100:
#   ATE about half);
# - it registers every smooth point, not the smoothest few per subregion (all_plane_points:
#   without GNSS, ATE 0.22-0.27 m against 0.77-1.9 m);
# - it trusts the LiDAR's rotation over the gyro's (IMU factor rotation floor 2 mrad, not
#   0.5): the gyro's scale factor and misalignment err with one sign through each 180-degree
#   turn, and at the tight floor that error yaws the map against the track, which shows as a
#   sideways offset of the whole line (ATE on seeds 1-3 0.08-0.09 m against 0.09-0.24 m).
# On a bare clearing the first two would mislead; under the canopy the third does worse.
name: over_canopy_lawnmower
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
