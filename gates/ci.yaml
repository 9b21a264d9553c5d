# The gate the project's CI runs after the test suite (scripts/test.sh): the stack under the
# canopy must track nominally and hold up to 1 % range noise. (No timing criterion: CI machines
# are shared; speed is checked by the benchmarks under bench/.)
name: ci
sweep: ../sweeps/ci-quick.yaml
criteria:
  - name: nominal ATE
    metric: ate_rmse_m
    level: 0
    max: 0.15
  - name: every run succeeds up to 1 % noise
    summary: auc_success
    min: 1.0
  - name: ATE at 1 % noise
    metric: ate_rmse_m
    level: 1
    max: 0.3
  - name: registration keeps its correspondences (P-Eq. 12)
    summary: resilience
    min: 0.5
