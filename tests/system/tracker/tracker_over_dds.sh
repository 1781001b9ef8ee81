#!/usr/bin/env bash
# GIVEN only the tracker node on a private DDS domain (pad T5, loopback participant profile)
# WHEN a test helper publishes 1 s of the indoor default's simulated EventPackets (1 ms) and
#      RadarScans (200 Hz) from the first window in which the drone stays in view
# THEN the helper gets DroneMeasurements for >= 80 % of the slices under one track id, their box
#      centres within 3 px (median) of the drone's true image centre, and ObjectTrackArrays whose
#      landing track sits on the drone (its exit code); the tracker, stopped by SIGTERM, exits 0.
# Usage: tracker_over_dds.sh BUILD_DIR [mmeloc-test-tracker-feed options, default: 1 s, 3 px, 0.8]
set -euo pipefail
bin=$1
shift
domain=$(( ($$ % 150) + 60 ))
tmp=$(mktemp -d)
trk_pid=""
cleanup() {
  if [ -n "$trk_pid" ] && kill -0 "$trk_pid" 2>/dev/null; then kill -KILL "$trk_pid" || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
cat > "$tmp/pad_T5.yaml" <<YAML
version: 1
dds:
  domain_id: $domain
  pad_id: T5
  qos_file: config/qos/mmeloc_qos.xml
  participant_profile: mmeloc_participant_local
YAML

"$bin/services/tracker/node/mmeloc-tracker" --pad-config "$tmp/pad_T5.yaml" --pad T5 \
  --domain "$domain" > "$tmp/tracker.out" 2> "$tmp/tracker.err" &
trk_pid=$!
feed_rc=0
[ $# -gt 0 ] || set -- --seconds 1.0 --tolerance-px 3 --min-fraction 0.8
"$bin/tests/system/tracker/mmeloc-test-tracker-feed" --pad T5 --domain "$domain" \
  --participant-profile mmeloc_participant_local "$@" || feed_rc=$?
kill -TERM "$trk_pid"
trk_rc=0
wait "$trk_pid" || trk_rc=$?
trk_pid=""
cat "$tmp/tracker.out" "$tmp/tracker.err"
echo "feed exit $feed_rc, tracker exit $trk_rc"
[ "$feed_rc" -eq 0 ] && [ "$trk_rc" -eq 0 ]
