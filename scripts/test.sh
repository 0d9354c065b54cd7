#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite through ctest.
# GF_BUILD_DIR=<dir> builds and tests elsewhere (default: build/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir "${GF_BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
