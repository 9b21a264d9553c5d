# Waypoints over a pine plantation (rows: repetitive structure), climbing from 35 m to 45 m
# above the ground and back along the rows.
name: pine_rows_waypoints
seed: 7
scene:
  stand: pine_plantation
  size_m: [120, 80]
  params:
    row_angle_deg: 15
flight:
  plan: waypoints
  waypoints:
    speed_mps: 4
    z_above_ground: true
    closed: true
    points:
      - [-45, -25, 35]
      - [45, -25, 40]
      - [45, 25, 45]
      - [-45, 25, 40]
