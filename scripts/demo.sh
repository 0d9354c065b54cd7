#!/usr/bin/env bash
# Installs what is missing, builds, and runs `guidefield demo` (results in out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/bin/guidefield demo --out out
