#!/usr/bin/env bash
# The pipeline's real-time figures without the simulated sensors competing for the cores: the
# sensor topics of a recording (events, radar, IMU, ground truth; e.g. the main job's) are replayed
# in real time by `mmeloc-recorder replay --restamp`, which stands in for the drivers (stage stamps
# set as a driver's at publication), into a tracker, an optimizer and a recorder on a private
# domain; `mmeloc-evaluate recording` then reports the new recording's error, latency per stage
# (driver out -> tracker -> optimizer out) and CPU and memory per service. On a real pad the drivers
# read the sensors instead of a recording; the simulation of the main job is what this leaves out.
# Usage: bench/pipeline-replay/replay_latency.sh RECORDING [BUILD_DIR] [--duration S]
#        (from the repository root; S: how long to keep the pipeline up, default 25 s, more than
#        the recording's span plus 4 s of start-up)
set -uo pipefail
source=""
build=build
duration=25
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    *) if [ -z "$source" ]; then source=$1; else build=$1; fi; shift ;;
  esac
done
[ -n "$source" ] || { echo "usage: $0 RECORDING [BUILD_DIR] [--duration S]" >&2; exit 2; }
[ -e "$source" ] || { echo "replay_latency: recording $source not found" >&2; exit 2; }
launch=$build/tools/launcher/mmeloc-launch
recorder=$build/services/recorder/node/mmeloc-recorder
evaluate=$build/tools/evaluate/mmeloc-evaluate
for p in "$launch" "$recorder" "$evaluate"; do
  [ -x "$p" ] || { echo "replay_latency: $p not built" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
domain=$(( 150 + $$ % 80 ))
cat > "$tmp/pad_A.yaml" <<YAML
version: 1
dds: {domain_id: $domain, pad_id: A, qos_file: config/qos/mmeloc_qos.xml, participant_profile: mmeloc_participant_local}
YAML
# Consumers first; the replay waits for a subscriber on every topic, then 3 s for the others.
cat > "$tmp/replay.yaml" <<YAML
version: 1
name: replay
domain_id: $domain
pad_defaults:
  pad_config: $tmp/pad_A.yaml
  calibration: config/calibration/pad_default.yaml
  services:
    - {name: tracker}
    - {name: optimizer}
    - name: replay
      executable: $recorder
      args: [replay, "$source", --restamp, --pad-config, "$tmp/pad_A.yaml", --pads, A,
             --topics, mmeloc/events, mmeloc/radar, mmeloc/imu, mmeloc/ground_truth,
             --wait-subscribers, "1", --start-delay, "3"]
pads:
  - {id: A}
airport_services:
  - name: recorder
    args: [record, --config, config/recorder/recorder.yaml, --pad-config, "$tmp/pad_A.yaml",
           --pads, A, -o, "$tmp/replayed.bag"]
YAML
echo "replay_latency: $source replayed in real time into tracker + optimizer + recorder (domain $domain); load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$launch" run "$tmp/replay.yaml" --build-dir "$build" --duration "$duration" \
  --log-dir "$tmp/log" > "$tmp/launch.out" 2>&1
status=$?
grep -h "replay:" "$tmp/log/A_replay.log" 2>/dev/null | tail -1
if [ ! -f "$tmp/replayed.bag" ]; then
  cat "$tmp/launch.out"
  echo "replay_latency: nothing was recorded (launcher status $status)" >&2
  exit 1
fi
"$evaluate" recording "$tmp/replayed.bag"
