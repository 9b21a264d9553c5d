# Over-canopy survey (thesis ch. 6: ~30 m altitude, 3 m/s, 20 m line spacing) over the default
# 1 ha mixed broadleaf forest. This is also the flight `sylva run` makes with no file; the stack
# here keeps the LiDAR's weaker directions over the canopy (degeneracy threshold 10, not 100:
# ATE about half), which the default does not (on a bare clearing they would mislead).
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
