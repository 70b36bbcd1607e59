#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Installs every Debian package the project uses (build, tests, plots, fuzzing, video, API
# documentation, the Debian package by CPack).
# Called by scripts/test.sh and scripts/reproduce.sh; safe to run again.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git
  libvisp-dev libeigen3-dev libopencv-dev
  libbullet-dev libbullet-extras-dev
  libyaml-cpp-dev libcli11-dev libboost-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev
  clang libclang-rt-14-dev
  python3 python3-matplotlib python3-numpy
  libopenmpi-dev openmpi-bin
  doxygen libjs-mathjax dpkg-dev file
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
