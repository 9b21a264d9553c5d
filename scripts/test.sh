#!/usr/bin/env bash
# The whole test suite on a fresh machine: install packages, build, run every test with CTest,
# then the project's robustness gate (gates/ci.yaml: a small study, JUnit in build/ci-gate).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" "$@"
rm -rf build/ci-gate
build/bin/sylva gate gates/ci.yaml --out build/ci-gate -j "$(nproc)" --junit build/ci-gate/junit.xml
