#!/usr/bin/env bash
# GIVEN the event driver and a topic summary on a private DDS domain
# WHEN the driver publishes 0.3 s of the simulated indoor default in 1 ms slices, and then replays
#      a real EVT 3.0 recording
# THEN the summary receives event packets and health (its exit code says so), the simulator's 300
#      slices are published, and the recording decodes with 0 dropped slices.
set -euo pipefail
bin=$1
recording=$2
domain=$(( ($$ % 150) + 60 ))
out=$(mktemp); drv=$(mktemp); cfg=$(mktemp --suffix=.yaml)
trap 'rm -f "$out" "$drv" "$cfg"' EXIT
"$bin/tools/topic-summary/mmeloc-topic-summary" --pad T3 --domain "$domain" --duration 12 \
  --participant-profile mmeloc_participant_local --expect mmeloc/events mmeloc/health > "$out" &
summary=$!
sleep 1
"$bin/services/event-driver/node/mmeloc-event-driver" --pad T3 --domain "$domain" \
  --duration 0.3 --pacing realtime --wait-subscribers 1 | tee "$drv"
grep -q "published 300 slices" "$drv"
if [ -f "$recording" ]; then
  # The shipped config with the source switched to the recording.
  sed -e 's|^source: sim |source: raw |' -e "s|^  path: \"\" |  path: \"$recording\" |" \
    config/event-driver/event_driver.yaml > "$cfg"
  sed -i "s|\.\./scenarios/|$PWD/config/scenarios/|; s|\.\./calibration/|$PWD/config/calibration/|" "$cfg"
  "$bin/services/event-driver/node/mmeloc-event-driver" --config "$cfg" --pad T3 \
    --domain "$domain" --pacing fast --wait-subscribers 1 | tee -a "$drv"
  grep -q "events, 0 slices dropped" "$drv"
fi
wait "$summary"
cat "$out"
