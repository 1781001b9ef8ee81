#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs the pipeline on the built-in default
# scenario (config/scenarios/indoor_default.yaml) over DDS in real time, each service its own
# process, and ends with a summary of every topic seen (samples, rate, gaps, latency).
# Options: --duration S (scenario seconds, default 12; the drone is fully in view from ~4 s).
# The drone_measurement and drone_location rows show how much of the time the drone was localised;
# the job's status checks that every sensor and service topic flowed.
set -euo pipefail
cd "$(dirname "$0")/.."
duration=12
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
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT INT TERM

expect=(mmeloc/events mmeloc/radar mmeloc/imu mmeloc/ground_truth mmeloc/object_tracks
        mmeloc/health)

listen=$(awk -v d="$duration" 'BEGIN { print d + 6 }')
"$bin/tools/topic-summary/mmeloc-topic-summary" --pad A --duration "$listen" --expect "${expect[@]}" &
summary_pid=$!
pids+=("$summary_pid")

# Consumers first, so that they see the sources' first samples.
"$bin/services/tracker/node/mmeloc-tracker" & pids+=($!)
if [ -x "$bin/services/optimizer/node/mmeloc-optimizer" ]; then
  "$bin/services/optimizer/node/mmeloc-optimizer" & pids+=($!)
fi
sleep 1
"$bin/tools/world-sim/mmeloc-world-sim" --duration "$duration" --wait-subscribers 1 & pids+=($!)
"$bin/services/radar-driver/node/mmeloc-radar-driver" --duration "$duration" --wait-subscribers 2 & pids+=($!)
"$bin/services/event-driver/node/mmeloc-event-driver" --duration "$duration" --wait-subscribers 2 & pids+=($!)

status=0
wait "$summary_pid" || status=$?
echo "main job: finished with status $status"
exit "$status"
