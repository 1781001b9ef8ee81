#!/usr/bin/env bash
# Configures and builds mmE-Loc into ./build (Release with debug info, 2 jobs: the project's
# machines have 2 cores). Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MMELOC_BUILD_DIR:-build}
generator=()
command -v ninja >/dev/null && [ ! -f "$build_dir/Makefile" ] && generator=(-G Ninja)
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build "$build_dir" -j "${MMELOC_JOBS:-2}"
