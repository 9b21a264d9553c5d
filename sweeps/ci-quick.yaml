# The project's own CI study (gates/ci.yaml): 30 s of the under-canopy loop at three
# small noise levels, 2 seeds: 6 runs, about a minute with -j 2. (At 2 % range noise the stack
# already loses track: ATE 1.6 and 3.9 m on seeds 1 and 2.)
name: ci-quick
base: ../scenarios/under_canopy_loop.yaml
set:
  duration_s: 30
axes:
  - key: perturb.noise.range_noise_pct
    values: [0, 0.5, 1]
seeds: 2
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, latency_ms_median, resilience, throughput]
success: {ate_max_m: 0.5}
