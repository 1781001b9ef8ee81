#!/usr/bin/env bash
# mmeloc-launch's supervisor on small shell programs: a crash loop gives up with status 1 after
# the allowed restarts; a service that fails once is restarted and the airport keeps running;
# SIGTERM stops every service (each sees its SIGTERM) with status 0; a finished service is not
# restarted; a configuration error (exit 2) is not retried; a service that ignores SIGTERM is
# killed and the launch reports it; --duration ends the launch; a missing program is status 2;
# under policy always a clean exit is rerun without counting as a failure; a service's request
# restarts a peer.
# Usage: launcher_supervision.sh MMELOC_LAUNCH TEST_SOURCE_DIR   (run from the repository root)
set -uo pipefail
launch=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# describe NAME POLICY MAX_RESTARTS SERVICES_YAML: writes $tmp/NAME.yaml
describe() {
  cat > "$tmp/$1.yaml" <<YAML
version: 1
name: $1
domain_id: 0
restart: {policy: $2, max_restarts: $3, backoff_initial_s: 0.05, backoff_max_s: 0.2,
          stable_after_s: 600, stop_timeout_s: 2.0}
pad_defaults:
  pad_config: config/pads/pad_A.yaml
  calibration: config/calibration/pad_default.yaml
  services:
$4
pads:
  - {id: T}
YAML
}
# wait_for FILE PATTERN: until PATTERN is in FILE (bounded: 30 s)
wait_for() { timeout 30 bash -c "until grep -qF -- '$2' '$1' 2>/dev/null; do sleep 0.05; done"; }

# 1. Crash loop: 1 start + 2 restarts, then status 1.
describe crash on-failure 2 '    - {name: crasher, executable: bash, args: ["-c", "echo crashing; exit 3"]}'
"$launch" run "$tmp/crash.yaml" --log-dir "$tmp/log1" > "$tmp/out1" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "crash loop: status $rc, expected 1"
n=$(grep -c '^crashing$' "$tmp/log1/T_crasher.log")
[ "$n" -eq 3 ] || fail "crash loop: $n runs, expected 3"
grep -q '\[T/crasher\] crashing' "$tmp/out1" || fail "crash loop: no prefixed output"
grep -q 'cannot be kept up' "$tmp/out1" || fail "crash loop: no give-up message"

# 2. Fails once, restarted; a second service traps SIGTERM; SIGTERM to the launcher stops both.
describe keep on-failure 3 "    - {name: flaky, executable: bash, args: [\"-c\", \"if [ ! -e $tmp/once ]; then touch $tmp/once; exit 1; fi; echo flaky-ready; exec sleep 1000\"]}
    - {name: polite, executable: bash, args: [\"-c\", \"trap 'echo got-term; exit 0' TERM; echo polite-ready; sleep 1000 & wait\"]}"
"$launch" run "$tmp/keep.yaml" --log-dir "$tmp/log2" > "$tmp/out2" 2>&1 &
pid=$!
wait_for "$tmp/out2" '[T/flaky] flaky-ready' || fail "restart: flaky never came back"
wait_for "$tmp/out2" '[T/polite] polite-ready' || fail "polite never started"
kill -TERM "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 0 ] || fail "SIGTERM stop: status $rc, expected 0"
grep -q 'got-term' "$tmp/log2/T_polite.log" || fail "polite did not get SIGTERM"
grep -q 'start #2' "$tmp/log2/T_flaky.log" || fail "flaky was not restarted"
grep -q 'start #3' "$tmp/log2/T_flaky.log" && fail "flaky restarted more than once"

# 3. A service that finishes (exit 0) under on-failure is not restarted; the launch ends with 0.
describe finish on-failure 3 '    - {name: job, executable: bash, args: ["-c", "echo done-job; exit 0"]}'
"$launch" run "$tmp/finish.yaml" --log-dir "$tmp/log3" > "$tmp/out3" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "finished job: status $rc, expected 0"
[ "$(grep -c '^done-job$' "$tmp/log3/T_job.log")" -eq 1 ] || fail "finished job ran more than once"

# 4. Exit 2 (configuration error) is not retried.
describe config always 5 '    - {name: badcfg, executable: bash, args: ["-c", "echo bad-config; exit 2"]}'
"$launch" run "$tmp/config.yaml" --log-dir "$tmp/log4" > "$tmp/out4" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "config error: status $rc, expected 1"
[ "$(grep -c '^bad-config$' "$tmp/log4/T_badcfg.log")" -eq 1 ] || fail "config error was retried"

# 5. A service that ignores SIGTERM is killed after stop_timeout_s; the launch says so (status 1).
describe stubborn always 1 "    - {name: stubborn, executable: bash, args: [\"-c\", \"trap '' TERM; echo stubborn-ready; exec sleep 1000\"]}"
"$launch" run "$tmp/stubborn.yaml" > "$tmp/out5" 2>&1 &
pid=$!
wait_for "$tmp/out5" '[T/stubborn] stubborn-ready' || fail "stubborn never started"
kill -INT "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 1 ] || fail "stubborn: status $rc, expected 1"
grep -q 'SIGKILL' "$tmp/out5" || fail "stubborn: not killed"

# 6. --duration ends a launch of long-running services with status 0.
describe timed always 1 '    - {name: sleeper, executable: sleep, args: ["1000"]}'
"$launch" run "$tmp/timed.yaml" --duration 0.5 > "$tmp/out6" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "--duration: status $rc, expected 0"
grep -q 'duration reached' "$tmp/out6" || fail "--duration: not the reason for stopping"

# 7. A catalogue service whose program is not built: status 2 before anything starts.
describe missing always 1 '    - {name: tracker}'
"$launch" run "$tmp/missing.yaml" --build-dir "$tmp/nowhere" > "$tmp/out7" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "missing program: status $rc, expected 2"
grep -q 'is missing' "$tmp/out7" || fail "missing program: not named"

# 8. Under policy always, a program that finishes cleanly is run again without counting as a
#    failure: more runs than max_restarts allows, and the launch ends by --duration with status 0.
describe again always 1 '    - {name: ticker, executable: bash, args: ["-c", "echo tick; exit 0"]}'
"$launch" run "$tmp/again.yaml" --duration 1.5 --log-dir "$tmp/log8" > "$tmp/out8" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "always + clean exits: status $rc, expected 0"
[ "$(grep -c '^tick$' "$tmp/log8/T_ticker.log")" -ge 3 ] || fail "always + clean exits: not rerun"

# 9. start_interval_s: services start one after another, at least the interval apart, in order;
#    --start-interval overrides it. Each prints the monotonic time at which it ran.
describe stagger on-failure 1 '    - {name: first, executable: bash, args: ["-c", "read u rest < /proc/uptime; echo $u; exec sleep 1000"]}
    - {name: second, executable: bash, args: ["-c", "read u rest < /proc/uptime; echo $u; exec sleep 1000"]}
    - {name: third, executable: bash, args: ["-c", "read u rest < /proc/uptime; echo $u; exec sleep 1000"]}'
sed -i 's/^domain_id: 0$/domain_id: 0\nstart_interval_s: 0.4/' "$tmp/stagger.yaml"
"$launch" run "$tmp/stagger.yaml" --duration 2.5 --log-dir "$tmp/log9" > "$tmp/out9" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { cat "$tmp/out9"; fail "stagger: status $rc, expected 0"; }
grep -q 'starting 3 services 0.4 s apart' "$tmp/out9" || fail "stagger: not announced"
t1=$(grep -m1 -E '^[0-9.]+$' "$tmp/log9/T_first.log")
t2=$(grep -m1 -E '^[0-9.]+$' "$tmp/log9/T_second.log")
t3=$(grep -m1 -E '^[0-9.]+$' "$tmp/log9/T_third.log")
awk -v a="$t1" -v b="$t2" -v c="$t3" 'BEGIN { exit !(b - a >= 0.35 && c - b >= 0.35) }' ||
  fail "stagger: started at $t1, $t2, $t3 (expected 0.4 s apart; /proc/uptime has 10 ms steps)"
"$launch" run "$tmp/stagger.yaml" --duration 1.0 --start-interval 0 > "$tmp/out9b" 2>&1 ||
  fail "stagger override: launch failed"
grep -q 'starting 3 services$' "$tmp/out9b" || fail "--start-interval 0 did not override"

# 10. A service asks for a peer's restart ("@mmeloc restart-peer T/stuck", as a service whose
#     security handshake with the peer keeps stalling does): the peer is stopped and started again
#     although it exits 0 and its policy is on-failure; twice at most per launch; each start sees
#     its start number (MMELOC_START_NUMBER); a request naming no service of the launch is noted.
describe peer on-failure 1 "    - {name: stuck, executable: bash, args: [\"-c\", \"trap 'exit 0' TERM; echo stuck-start \$MMELOC_START_NUMBER; sleep 1000 & wait\"]}
    - {name: asker, executable: bash, args: [\"-c\", \"sleep 0.5; for k in 1 2 3; do echo '@mmeloc restart-peer T/stuck'; sleep 0.7; done; echo '@mmeloc restart-peer T/none'; exec sleep 1000\"]}"
"$launch" run "$tmp/peer.yaml" --duration 4 --log-dir "$tmp/log10" > "$tmp/out10" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { cat "$tmp/out10"; fail "peer restart: status $rc, expected 0"; }
for k in 1 2 3; do
  grep -q "^stuck-start $k$" "$tmp/log10/T_stuck.log" || { cat "$tmp/out10"; fail "peer restart: no start $k"; }
done
grep -q "^stuck-start 4$" "$tmp/log10/T_stuck.log" && fail "peer restart: more than two"
grep -q "restarting at T/asker's request" "$tmp/out10" || fail "peer restart: not announced"
grep -q "not restarted at T/asker's request" "$tmp/out10" || fail "peer restart: third not refused"
grep -q "asks for a restart of T/none, which this launch does not run" "$tmp/out10" ||
  fail "peer restart: unknown peer not noted"

echo "launcher supervision: all cases passed"
