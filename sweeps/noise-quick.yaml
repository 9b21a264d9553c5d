# noise.yaml's quick variant: 60 s of the under-canopy loop, 5 levels x 2 stacks x 2 seeds = 20
# runs (the issue's 10-minute target with -j 2 on a 2-core machine). The stack loses the LiDAR
# from about 5 % (at 10 % nearly every scan is left unregistered), so the levels are dense there.
name: noise-quick
base: ../scenarios/under_canopy_loop.yaml
set:
  duration_s: 60
axes:
  - key: perturb.noise.range_noise_pct
    values: [0, 1, 2, 5, 10]
  - name: stack
    zip:
      system.back_end.enabled: [true, false]
    labels: [full, no_graph]
seeds: 2
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, latency_ms_median, resilience, throughput]
success: {ate_max_m: 1.0}
