#!/usr/bin/env bash
# Configures (Release, Ninja, ccache) and builds Sylva into build/. Extra arguments go to CMake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja "$@" > build.configure.log 2>&1 || { cat build.configure.log; exit 1; }
rm -f build.configure.log
cmake --build build --parallel "$(nproc)"
