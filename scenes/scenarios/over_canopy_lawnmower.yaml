# Over-canopy survey (thesis ch. 6: ~30 m altitude, 3 m/s, 20 m line spacing) over the default
# 1 ha mixed broadleaf forest. This is also the flight `sylva run` makes with no file. The stack
# here departs from its defaults, which suit open ground better, in two ways: it keeps the LiDAR's
# weaker directions over the canopy (degeneracy threshold 10, not 100: ATE about half), and it
# registers every smooth point, not the smoothest few per subregion (all_plane_points: without
# GNSS, ATE 0.22-0.27 m against 0.77-1.9 m). On a bare clearing both would mislead.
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
