#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs the pipeline on the built-in default
# scenario (config/scenarios/indoor_default.yaml) over DDS in real time, each service its own
# process under mmeloc-launch with the recorder recording, and ends with a summary of every topic
# seen (samples, rate, gaps, latency), of the recording, and the evaluation of the recording
# (mmeloc-evaluate recording: error, latency per stage, CPU and memory per service).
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

listen=$(awk -v d="$duration" 'BEGIN { print d + 10 }')  # + the launcher's 4 s sim start delay
"$bin/tools/topic-summary/mmeloc-topic-summary" --pad A --duration "$listen" --expect "${expect[@]}" &
summary_pid=$!
pids+=("$summary_pid")

# Every service its own process under mmeloc-launch (config/airport/default.yaml: consumers and
# the recorder first; the sources publish $duration s of sensor time and finish); it keeps them up,
# prefixes and keeps their logs, and stops the rest when the summary is done.
mkdir -p "$bin/recordings"
recording="$bin/recordings/main-$(date -u +%Y%m%dT%H%M%SZ).bag"
"$bin/tools/launcher/mmeloc-launch" run config/airport/default.yaml --build-dir "$bin" \
  --var duration="$duration" --var recording="$recording" --duration "$listen" \
  --log-dir "$bin/log/main-job" &
launch_pid=$!
pids+=("$launch_pid")

status=0
wait "$summary_pid" || status=$?
launch_status=0
wait "$launch_pid" || launch_status=$?
if [ -f "$recording" ]; then
  echo "main job: recording $recording"
  "$bin/services/recorder/node/mmeloc-recorder" info "$recording" || status=1
  # The run's figures from its recording: accuracy against the recorded ground truth, latency
  # per stage, CPU and memory per service, against the goals (tools/evaluate/README.md).
  "$bin/tools/evaluate/mmeloc-evaluate" recording "$recording" --json "${recording%.bag}.json" ||
    status=1
fi
echo "main job: finished with status $status (launcher: $launch_status)"
[ "$status" -ne 0 ] || status=$launch_status
exit "$status"
