#!/usr/bin/env bash
# Installs every Debian package Sylva builds, tests or runs with. Idempotent: when everything is
# already installed it only checks and returns (a second or so). Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git clang-format clang-tidy
  # simulation: physics, ray casting, offscreen rendering (EGL, surfaceless Mesa)
  libmujoco-dev libqhull-dev libembree-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgles-dev
  # maths, config, CLI, logging, parallelism
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev libtbb-dev
  # the SLAM back end (nonlinear least squares)
  libceres-dev
  # sweep results database
  libsqlite3-dev sqlite3
  # geodesy (WGS84 <-> local ENU for GNSS)
  libgeographiclib-dev
  # pictures (top-down maps with legend and scale bar)
  libcairo2-dev libpng-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # reports: plots and the headless browser that checks them
  python3-matplotlib chromium
)
# Opt-in: a real single-node Slurm for the Slurm test (SYLVA_SLURM=1; scripts/slurm_local.sh).
if [[ "${SYLVA_SLURM:-0}" == 1 ]]; then PACKAGES+=(slurm-wlm munge); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
