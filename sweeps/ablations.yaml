# Ablations across stand types, under and over the canopy: the whole stack, no graph
# optimisation (front end alone), no loop closure, no IMU factors. The paper's "no probabilistic
# model" and "no learned features" switch parts of the landmark association, which the stack
# does not have yet.
name: ablations
base: ../scenarios/under_canopy_loop.yaml
axes:
  - name: stack
    zip:
      system.back_end.enabled: [true, false, true, true]
      system.loop_closure.enabled: [true, true, false, true]
      system.imu_factors.enabled: [true, true, true, false]
    labels: [full, no_graph, no_loop_closure, no_imu_factors]
  - key: scene.stand
    values: [mixed_broadleaf, pine_plantation, dense_understory, sparse_burned]
  - name: canopy
    zip:
      flight.plan: [loop, lawnmower]
      system.gps.enabled: [false, true]
      system.front_end.degenerate_eigenvalue: [100, 10]
    labels: [under, over]
seeds: 3
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, latency_ms_median]
