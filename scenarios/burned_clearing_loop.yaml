# A loop at 8 m among the snags of a burned stand (dead standing trees, logs, ash ground).
name: burned_clearing_loop
seed: 3
duration_s: 60
scene:
  stand: sparse_burned
  size_m: [80, 80]
flight:
  plan: loop
  loop:
    height_m: 8
    speed_mps: 1.5
    length_m: 60
