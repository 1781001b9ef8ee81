#!/usr/bin/env bash
# The cost of DDS Security for a whole pad: the main job's airport (config/airport/default.yaml)
# and its secure profile (config/airport/secure.yaml, make-certs.sh's default governance: sensors
# SIGN, estimates and discovery ENCRYPT) run back to back on the same scenario span, each on its own
# private domain, and for each it prints
#   - the CPU of every service together (user + system time of the launcher's children / wall),
#   - each topic's delivery latency p50 / p99 (mmeloc-topic-summary, source timestamp to arrival)
#     and the sample counts, so a loss would show.
# Usage: bench/dds-security/pad_cost.sh [BUILD_DIR] [--duration S] [--sensor-protection NONE|SIGN|ENCRYPT]
#        (from the repository root; --sensor-protection is make-certs.sh's switch, default SIGN)
set -uo pipefail
build=build
duration=10
sensor_protection=SIGN
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --sensor-protection) sensor_protection=$2; shift 2 ;;
    *) build=$1; shift ;;
  esac
done
launch=$build/tools/launcher/mmeloc-launch
summary=$build/tools/topic-summary/mmeloc-topic-summary
for p in "$launch" "$summary"; do [ -x "$p" ] || { echo "pad_cost: $p not built" >&2; exit 1; }; done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bash deploy/security/make-certs.sh --out "$tmp/certs" --pads A \
  --sensor-protection "$sensor_protection" > /dev/null || exit 1
listen=$(awk -v d="$duration" 'BEGIN { print d + 10 }')  # + the launcher's 4 s sim start delay
echo "pad_cost: $duration s of the indoor default per run, sensor topics $sensor_protection when secure; load average $(cut -d' ' -f1-3 /proc/loadavg)"
for mode in plain secure; do
  domain=$(( 150 + ($$ + ${#mode}) % 80 ))
  cat > "$tmp/pad_A.yaml" <<YAML
version: 1
dds: {domain_id: $domain, pad_id: A, qos_file: config/qos/mmeloc_qos.xml, participant_profile: mmeloc_participant_local}
YAML
  src=config/airport/default.yaml
  [ "$mode" = secure ] && src=config/airport/secure.yaml
  sed -e "s|^domain_id: 0|domain_id: $domain|" -e "s|config/pads/pad_A.yaml|$tmp/pad_A.yaml|g" \
    "$src" > "$tmp/$mode.yaml"
  monitor=(--pad A --domain "$domain" --participant-profile mmeloc_participant_local)
  vars=(--var duration="$duration" --var recording="$tmp/$mode.bag")
  if [ "$mode" = secure ]; then
    monitor+=(--security-dir "$tmp/certs")
    vars+=(--var security_dir="$tmp/certs")
  fi
  "$summary" "${monitor[@]}" --duration "$listen" > "$tmp/$mode.summary" 2>&1 &
  summary_pid=$!
  start=$(date +%s.%N)
  # `times` after the launcher: CPU of the shell's children, i.e. the launcher and every service.
  (
    "$launch" run "$tmp/$mode.yaml" --build-dir "$build" "${vars[@]}" --duration "$listen" \
      > "$tmp/$mode.launch" 2>&1 || echo "pad_cost: $mode launch failed: $(tail -n 3 "$tmp/$mode.launch")" >&2
    times
  ) > "$tmp/$mode.times" 2>&1
  end=$(date +%s.%N)
  wait "$summary_pid"
  # `times` prints two lines: the shell's own, then its children's "XmY.YYYs XmZ.ZZZs".
  cpu=$(awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$tmp/$mode.times")
  echo
  echo "== $mode: every service together $(awk -v c="$cpu" -v a="$start" -v b="$end" 'BEGIN { printf "%.2f cores (%.1f CPU s over %.1f s)", c / (b - a), c, b - a }')"
  grep -E '^(topic|mmeloc/)' "$tmp/$mode.summary" || { echo "no summary:"; cat "$tmp/$mode.summary"; }
done
