#!/usr/bin/env bash
# Configures and builds guidefield in build/ (Release, warnings as errors).
# GF_BUILD_DIR=<dir> builds elsewhere (default: build/ in the source tree).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${GF_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DGF_WERROR=ON > /dev/null
cmake --build "$build_dir" -j"$(nproc)"
