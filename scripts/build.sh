#!/usr/bin/env bash
# Configures and builds guidefield in build/ (Release, warnings as errors).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGF_WERROR=ON > /dev/null
cmake --build build -j"$(nproc)"
