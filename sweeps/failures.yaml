# The paper's failure cases under the canopy: walking agents, a LiDAR half masked for 6 s
# (occlusion > 5 s), and high ambiguity (the same broadleaf stand planted in rows, 7 m x 5 m: a
# repeated structure; a pine plantation's 4 m rows leave no room for the loop) against the nominal case.
# A perturbation that a case does not use is placed after the flight (start_s 1e6: never active).
name: failures
base: ../scenarios/under_canopy_loop.yaml
set:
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
seeds: 5
metrics: [ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct, diverged, resilience]
