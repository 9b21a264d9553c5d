# outliers.yaml's quick variant: 60 s, 4 levels x 2 stacks x 2 seeds.
name: outliers-quick
base: ../scenarios/under_canopy_loop.yaml
set:
  duration_s: 60
axes:
  - key: perturb.outliers.ratio
    values: [0, 0.1, 0.2, 0.3]
  - name: stack
    zip:
      system.back_end.enabled: [true, false]
    labels: [full, no_graph]
seeds: 2
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, resilience, throughput]
