# Outlier proportion (the paper's 0-30 %): spurious LiDAR points as a share of each scan, under
# the canopy, with and without the graph back end, 5 seeds.
name: outliers
base: ../scenarios/under_canopy_loop.yaml
axes:
  - key: perturb.outliers.ratio
    values: [0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30]
  - name: stack
    zip:
      system.back_end.enabled: [true, false]
    labels: [full, no_graph]
seeds: 5
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, resilience, throughput]
