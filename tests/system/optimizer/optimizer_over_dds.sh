#!/usr/bin/env bash
# GIVEN the optimizer node and a topic summary on a private DDS domain (pad T4)
# WHEN a test helper publishes 300 noise-free measurements (150 Hz) of a drone on a straight line
#      3.5 m above the camera, plus one NaN measurement
#      and then stops for 1.6 s (longer than the optimizer's 1 s lost timeout)
# THEN the helper gets 300 DroneLocations, the last within 5 cm of the truth, then predictions on
#      the line with growing covariance ending in one Lost (its exit code), the summary sees
#      DroneLocation (its exit code), and the optimizer, stopped by SIGTERM, exits 0 reporting
#      301 measurements in, 300 locations out, 1 skipped.
set -euo pipefail
bin=$1
domain=$(( ($$ % 150) + 60 ))
tmp=$(mktemp -d)
opt_pid=""
cleanup() {
  if [ -n "$opt_pid" ] && kill -0 "$opt_pid" 2>/dev/null; then kill -KILL "$opt_pid" || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
cat > "$tmp/pad_T4.yaml" <<YAML
version: 1
dds:
  domain_id: $domain
  pad_id: T4
  qos_file: config/qos/mmeloc_qos.xml
  participant_profile: mmeloc_participant_local
YAML

"$bin/services/optimizer/node/mmeloc-optimizer" --pad-config "$tmp/pad_T4.yaml" --pad T4 \
  --domain "$domain" > "$tmp/optimizer.out" 2> "$tmp/optimizer.err" &
opt_pid=$!
"$bin/tools/topic-summary/mmeloc-topic-summary" --pad T4 --domain "$domain" --duration 11 \
  --participant-profile mmeloc_participant_local --expect mmeloc/drone_location > "$tmp/summary.out" &
summary=$!
sleep 1
feed_rc=0
"$bin/tests/system/optimizer/mmeloc-test-measurement-feed" --pad T4 --domain "$domain" \
  --participant-profile mmeloc_participant_local --count 300 --rate 150 --nan-at 150 \
  --tolerance 0.05 --silence 1.6 || feed_rc=$?
summary_rc=0
wait "$summary" || summary_rc=$?
kill -TERM "$opt_pid"
opt_rc=0
wait "$opt_pid" || opt_rc=$?
opt_pid=""
cat "$tmp/summary.out"
cat "$tmp/optimizer.out" "$tmp/optimizer.err"
echo "feed exit $feed_rc, summary exit $summary_rc, optimizer exit $opt_rc"
[ "$feed_rc" -eq 0 ] && [ "$summary_rc" -eq 0 ] && [ "$opt_rc" -eq 0 ]
grep -q "optimizer: 301 measurements in, 300 locations out, 1 skipped" "$tmp/optimizer.out"
cat "$tmp/optimizer.out" "$tmp/optimizer.err" | grep -q "measurement seq 150 skipped: event box centre not finite"
grep -q "track lost" "$tmp/optimizer.err" "$tmp/optimizer.out"
