# Under-canopy loop back to the start (thesis ch. 6, Porto: ~1 m/s, ~50 m path), routed through
# the gaps between stems of a 1 ha mixed broadleaf forest, 4 m above the ground.
name: under_canopy_loop
seed: 1
scene:
  stand: mixed_broadleaf
  size_m: [100, 100]
flight:
  plan: loop
  loop:
    height_m: 4
    speed_mps: 1
    length_m: 50
    centre: [0, 0]
  clearance_m: 0.5
payload:
  mount_pitch_deg: 30
# No GNSS for the stack (under a dense canopy it would mislead more than help).
system:
  gps:
    enabled: false
