#!/usr/bin/env bash
# The main job on a fresh machine: install packages, build, run the built-in default scenario
# (a 1 ha mixed_broadleaf forest flown by an over-canopy lawn-mower) into runs/default/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/bin/sylva run "$@"
