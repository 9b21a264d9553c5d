# failures.yaml's quick variant: 60 s, 2 seeds.
name: failures-quick
base: ../scenarios/under_canopy_loop.yaml
set:
  duration_s: 60
  scene.params.row_spacing_m: 7     # the rows of the high-ambiguity case (random layouts ignore it)
  scene.params.tree_spacing_m: 5
axes:
  - name: case
    zip:
      perturb.dynamic_agents.count: [0, 20, 0, 0]
      perturb.occlusion.start_s: [1000000, 1000000, 20, 1000000]
      perturb.occlusion.end_s: [1000001, 1000001, 26, 1000001]
      perturb.occlusion.azimuth_deg: ['[0, 180]', '[0, 180]', '[0, 180]', '[0, 180]']
      scene.params.layout: [random, random, random, rows]
    labels: [nominal, dynamic_agents, occlusion_6s, high_ambiguity]
seeds: 2
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, resilience]
