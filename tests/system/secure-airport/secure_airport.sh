#!/usr/bin/env bash
# The secure deployment profile (config/airport/secure.yaml) end to end, on loopback:
#  - with a folder lacking the certificates, mmeloc-launch refuses to start anything (exit 2,
#    the missing files named) and a service started alone with it refuses too, naming the file;
#  - with make-certs.sh's certificates, the whole pad A chain (world-sim, drivers, tracker,
#    optimizer) and the airport recorder run with DDS Security, each as its own identity, and the
#    recording holds pad A's sensor data, measurements and locations;
#  - meanwhile a monitor without certificates discovers none of the topics, and the monitor with
#    the airport's monitor identity sees every service healthy.
# Usage: secure_airport.sh BUILD_DIR   (from the repository root)
set -uo pipefail
build=$1
launch=$build/tools/launcher/mmeloc-launch
topic=$build/tools/topic-monitor/mmeloc-topic
recorder=$build/services/recorder/node/mmeloc-recorder
tracker=$build/services/tracker/node/mmeloc-tracker
evaluate=$build/tools/evaluate/mmeloc-evaluate
for p in "$launch" "$topic" "$recorder" "$tracker" "$evaluate"; do
  [ -x "$p" ] || { echo "FAIL: $p not built"; exit 1; }
done
tmp=$(mktemp -d)
launch_pid=
cleanup() { [ -n "$launch_pid" ] && kill -TERM "$launch_pid" 2>/dev/null; wait 2>/dev/null; [ -n "${KEEP_TMP:-}" ] && { echo "kept $tmp"; return; }; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$tmp/launch.out" ] && { echo "--- launcher output"; tail -n 60 "$tmp/launch.out"; }; exit 1; }

domain=$(( 150 + $$ % 80 ))
cat > "$tmp/pad_A.yaml" <<YAML
version: 1
dds:
  domain_id: $domain
  pad_id: A
  qos_file: config/qos/mmeloc_qos.xml
  participant_profile: mmeloc_participant_local
YAML
# The shipped secure description on a private domain and the loopback pad file; the simulated
# sources at half real time (one pad clock, so still in step), so that the whole pad, the recorder
# and security fit a loaded 2-core machine.
sed -e "s|^domain_id: 0|domain_id: $domain|" -e "s|config/pads/pad_A.yaml|$tmp/pad_A.yaml|g" \
    -e 's|"--duration", "${duration}"|"--duration", "${duration}", "--pacing", "0.5"|' \
  config/airport/secure.yaml > "$tmp/secure.yaml"
[ "$(grep -c '"--pacing", "0.5"' "$tmp/secure.yaml")" -eq 4 ] || fail "could not slow the sources down"
grep -q "domain_id: $domain" "$tmp/secure.yaml" || fail "could not retarget config/airport/secure.yaml"

# 1. No certificates: nothing starts.
mkdir -p "$tmp/empty"
"$launch" run "$tmp/secure.yaml" --build-dir "$build" --var security_dir="$tmp/empty" \
  --var recording="$tmp/refused.bag" --duration 5 > "$tmp/refused.out" 2>&1
rc=$?
cat "$tmp/refused.out"
[ "$rc" -eq 2 ] || fail "launcher without certificates exited $rc, expected 2"
grep -q "missing: $tmp/empty/identity_ca.pem" "$tmp/refused.out" || fail "identity_ca.pem not named"
grep -q "missing: $tmp/empty/permissions_A_tracker.p7s" "$tmp/refused.out" || fail "tracker permissions not named"
grep -q "missing: $tmp/empty/identity_airport_recorder.key" "$tmp/refused.out" || fail "recorder key not named"
[ ! -e "$tmp/refused.bag" ] || fail "the recorder ran although the profile was refused"

"$tracker" --config config/tracker/tracker.yaml --pad-config "$tmp/pad_A.yaml" \
  --calibration config/calibration/pad_default.yaml --security-dir "$tmp/empty" > "$tmp/alone.out" 2>&1
rc=$?
cat "$tmp/alone.out"
[ "$rc" -ne 0 ] || fail "a tracker without certificates started"
grep -q "$tmp/empty/identity_ca.pem" "$tmp/alone.out" || fail "the tracker did not name the missing file"

# 2. With the airport's certificates: the chain runs secured, the services started 1 s apart
# (secure.yaml start_interval_s). Debian's Fast DDS 2.9.1 now and then leaves a pair of secured
# participants whose handshake never completes (an upstream data race fixed in 2.9.2,
# eProsima/Fast-DDS#3362): 3 launches of 5 started all at once, rarer with the stagger, and under
# two busy loops several pairs in most launches. Each service watches its handshakes and restarts
# when one stalls (exit 75, restarted by the launcher), the monitor joins again: one launch must
# pass, whatever stalled on the way (the stalls and restarts are printed).
bash deploy/security/make-certs.sh --out "$tmp/certs" --pads A > /dev/null || fail "make-certs.sh"
grep -q "^start_interval_s: 1.0" "$tmp/secure.yaml" || fail "secure.yaml does not stagger the starts"
local_profile=(--domain "$domain" --participant-profile mmeloc_participant_local)
count() { awk -v t="$1" '$1 == t && $2 == "A" { n += $4 } END { print n + 0 }' "$tmp/info"; }
finding() {  # a launch in which some secured pair never matched
  echo "FINDING (attempt $1): $2"
  grep "not matched in time\|handshake" "$tmp/launch.out"
  [ -n "$launch_pid" ] && { wait "$launch_pid"; launch_pid=; }
  return 2
}
secure_run() {  # attempt: 0 = every check passed, 2 = something never matched, fails otherwise
  rm -rf "$tmp/secure.bag" "$tmp/log"
  "$launch" run "$tmp/secure.yaml" --build-dir "$build" --var security_dir="$tmp/certs" \
    --var duration=6 --var recording="$tmp/secure.bag" --duration 36 --sim-start-delay 4 \
    --log-dir "$tmp/log" > "$tmp/launch.out" 2>&1 &
  launch_pid=$!
  if ! "$topic" status --once --wait 60 "${local_profile[@]}" --security-dir "$tmp/certs" \
    --require A/tracker,A/optimizer,A/radar-driver,A/event-driver,A/world-sim > "$tmp/status" 2>&1; then
    cat "$tmp/status"
    finding "$1" "not every secured service reported healthy to the airport monitor"
    return 2
  fi
  "$topic" list --wait 4 "${local_profile[@]}" > "$tmp/intruder" 2>&1
  cat "$tmp/intruder"
  if grep -q "mmeloc/" "$tmp/intruder"; then fail "a monitor without certificates discovered topics"; fi
  wait "$launch_pid"
  local rc=$?
  launch_pid=
  [ "$rc" -eq 0 ] || fail "secure launch exited $rc"
  grep -q "services 1.0 s apart" "$tmp/launch.out" || fail "the launcher did not stagger the starts"
  "$recorder" info "$tmp/secure.bag" > "$tmp/info" || { cat "$tmp/info"; fail "recorder info"; }
  cat "$tmp/info"
  local t n missing=""
  # ground_truth: world-sim -> recorder, a pair of its own (the evaluation below needs it).
  for t in mmeloc/events mmeloc/radar mmeloc/imu mmeloc/ground_truth mmeloc/drone_measurement \
    mmeloc/drone_location; do
    n=$(count "$t")
    echo "secure recording (attempt $1): $t $n messages"
    [ "$n" -gt 0 ] || missing="$missing $t"
  done
  [ -z "$missing" ] && return 0
  finding "$1" "nothing on$missing in the secure recording"
}
secure_run 1 || fail "secured endpoints did not all match, stalled handshakes and restarts included"
echo "stalled handshakes recovered in this launch (restarts, a monitor joining again):"
grep "handshake with .* not complete\|restart [0-9]* of\|joining again" "$tmp/launch.out" "$tmp/status" || echo "  none"
# The secured run evaluated from its recording (the over-DDS evaluation): it located the drone,
# and every secured service's CPU and memory came through.
"$evaluate" recording "$tmp/secure.bag" > "$tmp/evaluation" 2>&1 ||
  { cat "$tmp/evaluation"; fail "mmeloc-evaluate recording failed"; }
cat "$tmp/evaluation"
med=$(sed -n 's/.*3D error mean [0-9.]* m, median \([0-9.]*\),.*/\1/p' "$tmp/evaluation")
awk -v m="$med" 'BEGIN { exit !(m != "" && m < 0.3) }' || fail "secured run: median error '$med' m"
for s in tracker optimizer radar-driver event-driver world-sim flight-link; do
  grep -q "^             A/$s " "$tmp/evaluation" || fail "no CPU / memory of A/$s in the evaluation"
done
echo "secure profile: refused without certificates, ran and recorded with them"
