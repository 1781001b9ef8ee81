#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit, integration, system).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir "${MMELOC_BUILD_DIR:-build}" -j 2 --output-on-failure --timeout 300 "$@"
