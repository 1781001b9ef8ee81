#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs the pipeline that exists on the
# built-in default scenario (config/scenarios/indoor_default.yaml) over DDS, in real time, and ends
# with a summary of every topic seen. Options: --duration S (scenario seconds, default 5).
set -euo pipefail
cd "$(dirname "$0")/.."
duration=5
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    *) echo "main.sh: unknown option $1 (expected --duration S)" >&2; exit 2 ;;
  esac
done

bash scripts/install-deps.sh
bash scripts/build.sh
bin=${MMELOC_BUILD_DIR:-build}

# Stale shared-memory segments of killed Fast DDS processes would otherwise be reused.
command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT INT TERM

listen=$(awk -v d="$duration" 'BEGIN { print d + 3 }')
"$bin/tools/topic-summary/mmeloc-topic-summary" --pad A --duration "$listen" \
  --expect mmeloc/imu mmeloc/ground_truth mmeloc/health &
summary_pid=$!
pids+=("$summary_pid")
sleep 1  # let the summary's readers be discovered before the sources start

"$bin/tools/world-sim/mmeloc-world-sim" --config config/world-sim/world_sim.yaml \
  --duration "$duration" --wait-subscribers 1 &
pids+=($!)

status=0
wait "$summary_pid" || status=$?
echo "main job: finished with status $status"
exit "$status"
