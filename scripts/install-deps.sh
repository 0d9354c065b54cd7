#!/usr/bin/env bash
# Installs guidefield's build and test dependencies from Debian 12 packages.
# Run as root (or through sudo). Safe to run again: installed packages are kept.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libembree-dev libceres-dev libglm-dev libopenmesh-dev libflann-dev liblz4-dev
  libtbb-dev nlohmann-json3-dev libcli11-dev libstb-dev
  libgtest-dev libbenchmark-dev gnuplot-nox
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
