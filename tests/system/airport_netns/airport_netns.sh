#!/usr/bin/env bash
# An airport of three network namespaces on one bridge (its own namespace): pad A's services
# (world-sim, tracker, optimizer) under mmeloc-launch in one, pad B's in another, the airport
# server's monitor in a third; one DDS domain, multicast discovery, UDPv4 only (a copy of the
# shipped QoS file without the shared-memory transport, so nothing crosses outside the links).
#  - the airport namespace sees every service of both pads (ServiceHealth through pad.*);
#  - inside pad A, pad B's IMU stream is reachable on the domain, yet pad A's partition gets none
#    of it (and the reverse);
#  - mmeloc-topic hz / bw in the airport namespace measure each pad's IMU stream;
#  - cutting pad A's link: the airport loses A and keeps B; reconnecting: A comes back.
# All addresses are 10.77.0.0/24 inside the namespaces this test creates and deletes.
# Usage: airport_netns.sh BUILD_DIR   (from the repository root; root and `ip` needed, else 77)
set -uo pipefail
build=$1
[ "$(id -u)" -eq 0 ] && command -v ip >/dev/null || { echo "needs root and iproute2: skipped"; exit 77; }
launch=$build/tools/launcher/mmeloc-launch
topic=$build/tools/topic-monitor/mmeloc-topic
for p in "$launch" "$topic" "$build/services/tracker/node/mmeloc-tracker" \
         "$build/services/optimizer/node/mmeloc-optimizer" "$build/tools/world-sim/mmeloc-world-sim"; do
  [ -x "$p" ] || { echo "FAIL: $p not built"; exit 1; }
done
id=$$
sw=mmsw$id; nsa=mma$id; nsb=mmb$id; nsr=mmr$id
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  for n in "$nsa" "$nsb" "$nsr" "$sw"; do ip netns del "$n" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/launch_*.out; do echo "--- $f"; tail -n 20 "$f"; done; exit 1; }

# ---- the network: a bridge in $sw, one veth link per namespace --------------------------------
ip netns add "$sw" || { echo "cannot create network namespaces: skipped"; exit 77; }
ip netns exec "$sw" ip link add br0 type bridge mcast_snooping 0
ip netns exec "$sw" ip link set br0 up
addr=1
for n in a b r; do
  ns=mm$n$id
  ip netns add "$ns"
  ip link add "ve$n" netns "$ns" type veth peer name "sw$n" netns "$sw"
  ip netns exec "$sw" ip link set "sw$n" master br0
  ip netns exec "$sw" ip link set "sw$n" up
  ip netns exec "$ns" ip link set lo up
  ip netns exec "$ns" ip addr add "10.77.0.$addr/24" dev "ve$n"
  ip netns exec "$ns" ip link set "ve$n" up
  ip netns exec "$ns" ip route add 224.0.0.0/4 dev "ve$n"   # multicast discovery on the link
  addr=$((addr + 1))
done

# ---- configuration: UDP only, one domain ------------------------------------------------------
domain=$(( 150 + id % 80 ))
# The shared-memory transport out of every participant's userTransports (its descriptor may stay).
sed -e '/<userTransports>/,/<\/userTransports>/{/mmeloc_shm/d}' config/qos/mmeloc_qos.xml > "$tmp/qos_udp.xml"
sed -n '/<userTransports>/,/<\/userTransports>/p' "$tmp/qos_udp.xml" | grep -q mmeloc_shm &&
  fail "SHM still used in the QoS copy"
cat > "$tmp/pad.yaml" <<YAML
version: 1
dds: {domain_id: $domain, pad_id: A, qos_file: $tmp/qos_udp.xml, participant_profile: mmeloc_participant}
YAML
sed -e "s|^  qos_file: .*|  qos_file: $tmp/qos_udp.xml|" -e "s|^  participant_profile: .*|  participant_profile: mmeloc_participant|" \
    config/world-sim/world_sim.yaml > "$tmp/world_sim.yaml"
cat > "$tmp/airport.yaml" <<YAML
version: 1
name: netns
domain_id: $domain
discovery: {mode: multicast}
restart: {policy: always, max_restarts: 3, backoff_initial_s: 0.2, backoff_max_s: 1.0,
          stable_after_s: 20, stop_timeout_s: 5.0}
pad_defaults:
  pad_config: $tmp/pad.yaml
  calibration: config/calibration/pad_default.yaml
  services:
    - {name: tracker}
    - {name: optimizer}
    - {name: world-sim, config: $tmp/world_sim.yaml, extra_args: ["--duration", "600"]}
pads:
  - {id: A}
  - {id: B}
YAML
for pad in A B; do
  ns=mm$(echo "$pad" | tr AB ab)$id
  ip netns exec "$ns" "$launch" run "$tmp/airport.yaml" --pads "$pad" --build-dir "$build" \
    > "$tmp/launch_$pad.out" 2>&1 &
  pids+=($!)
done
mon=(--domain "$domain" --qos-file "$tmp/qos_udp.xml" --participant-profile mmeloc_participant)
in_r() { ip netns exec "$nsr" "$topic" "$@"; }
in_a() { ip netns exec "$nsa" "$topic" "$@"; }

# ---- 1. the airport namespace sees every service of both pads ---------------------------------
in_r status --once --wait 40 "${mon[@]}" --require A/tracker,A/optimizer,B/tracker,B/optimizer \
  > "$tmp/status1" || { cat "$tmp/status1"; fail "airport does not see both pads' services"; }

# ---- 2. pad B's sensor stream reaches pad A's namespace, pad A's partition gets none of it -----
# Pad B's samples asked for by name: with '*' and a sample count, pad A's local samples could fill
# the count before pad B is discovered across the link (a race seen in CI).
in_a echo mmeloc/imu --pad B -n 50 --duration 20 "${mon[@]}" > "$tmp/imu_all" ||
  fail "no IMU of pad B in pad A's namespace"
grep -q ' pad=B ' "$tmp/imu_all" || fail "pad B's IMU does not reach pad A's namespace (test is void)"
in_a echo mmeloc/imu --pad A -n 400 --duration 10 "${mon[@]}" > "$tmp/imu_a" ||
  fail "pad A's partition gets no IMU"
grep -q ' pad=B ' "$tmp/imu_a" && fail "pad A's partition received pad B's IMU"
grep -q ' pad=A ' "$tmp/imu_a" || fail "pad A's partition: no pad A IMU"
ip netns exec "$nsb" "$topic" echo mmeloc/imu --pad B -n 200 --duration 10 "${mon[@]}" > "$tmp/imu_b" ||
  fail "pad B's partition gets no IMU"
grep -q ' pad=A ' "$tmp/imu_b" && fail "pad B's partition received pad A's IMU"

# ---- hz / bw from the airport namespace: both pads' IMU, per pad --------------------------------
in_r hz mmeloc/imu --duration 3 "${mon[@]}" > "$tmp/hz" || fail "hz: no IMU samples"
grep -q '^mmeloc/imu pad A: rate ' "$tmp/hz" && grep -q '^mmeloc/imu pad B: rate ' "$tmp/hz" ||
  { cat "$tmp/hz"; fail "hz: not both pads"; }
in_r bw mmeloc/imu --duration 3 "${mon[@]}" > "$tmp/bw" || fail "bw: no IMU samples"
grep -q '^mmeloc/imu pad B: .* kB/s' "$tmp/bw" || { cat "$tmp/bw"; fail "bw: no pad B bandwidth"; }

# ---- 3. cut pad A off: the airport keeps B and loses A; reconnect: A is back ------------------
ip netns exec "$sw" ip link set swa down
in_r status --once --wait 15 "${mon[@]}" --require B/tracker,B/optimizer > /dev/null ||
  fail "pad B lost while pad A is cut off"
in_r status --once --wait 5 "${mon[@]}" --require A/tracker > /dev/null &&
  fail "pad A still seen while cut off"
ip netns exec "$sw" ip link set swa up
in_r status --once --wait 60 "${mon[@]}" --require A/tracker,A/optimizer,B/tracker > "$tmp/status3" ||
  { cat "$tmp/status3"; fail "pad A did not come back after reconnection"; }

for p in "${pids[@]}"; do kill -TERM "$p"; done
for p in "${pids[@]}"; do
  wait "$p" || fail "a pad's launcher stopped with status $?"
done
pids=()
echo "airport over network namespaces: all checks passed"
