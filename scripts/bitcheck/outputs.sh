#!/usr/bin/env bash
# outputs.sh SYLVA OUT: the runs and exports a behaviour-preserving change must leave identical,
# made with the sylva binary SYLVA into OUT: the shipped scenarios (run and export), the default
# (run, 20 s export) and every perturbation kind (run; 4 s export with cameras, -j 2). Compare two
# such folders with scripts/bitcheck/compare.py. About 8 minutes on 2 cores.
set -u
B=$(realpath "$1"); O=$2; R=$(cd "$(dirname "$0")/../.." && pwd); P=$R/scripts/bitcheck/every_perturbation.yaml
mkdir -p $O
run() { local name=$1; shift; "$B" "$@" -q > $O/$name.stdout 2> $O/$name.stderr; echo "$name rc=$?" >> $O/rc.txt; }
for s in over_canopy_lawnmower under_canopy_loop pine_rows_waypoints burned_clearing_loop; do
  run run_$s run $R/scenarios/$s.yaml --out $O/run_$s --no-report &
  run exp_$s export $R/scenarios/$s.yaml --out $O/exp_$s -j 1
  wait
done
run run_default run --out $O/run_default --no-report &
run run_perturbed run $P --out $O/run_perturbed --no-report
wait
run exp_perturbed_cams export $P --out $O/exp_perturbed_cams -j 2 --set duration_s=4 --set sim.cameras.enabled=true
run exp_default export --out $O/exp_default -j 2 --set duration_s=20
echo all done >> $O/rc.txt
