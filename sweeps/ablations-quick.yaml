# ablations.yaml's quick variant: 60 s under the canopy in the default stand, 2 seeds.
name: ablations-quick
base: ../scenarios/under_canopy_loop.yaml
set:
  duration_s: 60
axes:
  - name: stack
    zip:
      system.back_end.enabled: [true, false, true, true]
      system.loop_closure.enabled: [true, true, false, true]
      system.imu_factors.enabled: [true, true, true, false]
    labels: [full, no_graph, no_loop_closure, no_imu_factors]
seeds: 2
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, latency_ms_median]
