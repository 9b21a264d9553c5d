# Noise sensitivity (the paper's 0-30 % additive noise): extra white LiDAR range noise in % of
# range, under the canopy, with and without the graph back end, 5 seeds.
name: noise
base: ../scenarios/under_canopy_loop.yaml
axes:
  - key: perturb.noise.range_noise_pct
    values: [0, 1, 2, 3, 5, 10, 15, 20, 25, 30]
  - name: stack
    zip:
      system.back_end.enabled: [true, false]
    labels: [full, no_graph]
seeds: 5
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, latency_ms_median, resilience, throughput]
success: {ate_max_m: 1.0}
