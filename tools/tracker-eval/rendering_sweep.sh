#!/usr/bin/env bash
# CCT across the simulator's drone rendering: one variant at a time of the shipped configuration
# (blade count, rotor speed, blade chord, how much the body fires, ON/OFF balance, background
# noise), the Mini 3 Pro on the indoor default's trajectory, 2 s with the drone in view, through
# the simulators and CCT (mmeloc-tracker-eval, deterministic). Prints one markdown row per
# variant: where CCT holds and where it breaks.
#
# Usage (from the repository root): tools/tracker-eval/rendering_sweep.sh [BUILD_DIR] [SECONDS]
set -euo pipefail
build=${1:-build}
seconds=${2:-2}
eval_bin="$build/tools/tracker-eval/mmeloc-tracker-eval"
[[ -x $eval_bin ]] || { echo "rendering_sweep: no $eval_bin (build first)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

scenario=config/scenarios/indoor_default.yaml
n_variant=0
driver=config/event-driver/event_driver.yaml

# variant NAME SCENARIO_SED DRIVER_SED: sed expressions applied to copies of the shipped files
# (empty: unchanged); each must change its file, so a renamed key fails loudly.
variant() {
  local name=$1 sc_sed=$2 dr_sed=$3
  n_variant=$((n_variant + 1))
  local sc="$work/$n_variant.scenario.yaml" dr="$work/$n_variant.driver.yaml"
  cp "$scenario" "$sc"
  # the driver file's paths are relative to its own folder: made absolute for the copy
  sed "s#: \.\./#: $PWD/config/#" "$driver" >"$dr"
  if [[ -n $sc_sed ]]; then
    sed -i "$sc_sed" "$sc"
    cmp -s "$scenario" "$sc" && { echo "rendering_sweep: '$sc_sed' changed nothing" >&2; exit 1; }
  fi
  if [[ -n $dr_sed ]]; then
    sed -i "$dr_sed" "$dr"
    local before="$work/before.yaml"
    sed "s#: \.\./#: $PWD/config/#" "$driver" >"$before"
    cmp -s "$before" "$dr" && { echo "rendering_sweep: '$dr_sed' changed nothing" >&2; exit 1; }
  fi
  local out
  out=$("$eval_bin" --scenario "$sc" --event-driver-config "$dr" --seconds "$seconds" \
          --in-view 50 2>&1) || { echo "rendering_sweep: $name failed: $out" >&2; exit 1; }
  # After the warm-up: identification recall / precision of events and radar points, tracked
  # slices, box centre error.
  local ev rd tracked box first
  ev=$(awk '/^after the warm-up/{a=1} a&&/^events /{print $14" / "$17; exit}' <<<"$out")
  rd=$(awk '/^after the warm-up/{a=1} a&&/^radar /{print $14" / "$17; exit}' <<<"$out")
  tracked=$(sed -n 's/^after warm-up.*(\([0-9.]*\) %).*/\1/p' <<<"$out")
  box=$(awk '/^box centre error/{print $5; exit}' <<<"$out")
  first=$(awk '/^first measurement/{print $3; exit}' <<<"$out")
  printf '| %s | %s %% | %s %% | %s %% | %s | %s |\n' "$name" "$ev" "$rd" "$tracked" \
    "${box:--}" "${first:--}"
}

rotor_override='s/^  model: dji_mini_3_pro$/  model: dji_mini_3_pro\n  blade_count: BLADES\n  rotor_rev_per_s: REV/'
drone_keys() { sed "s/BLADES/$1/; s/REV/$2/" <<<"$rotor_override"; }

echo "| variant | events recall / precision | radar recall / precision | tracked slices | box centre median [px] | first measurement [s] |"
echo "|---|---|---|---|---|---|"
variant "shipped (2 blades, 142 rev/s)" "" ""
variant "3 blades" "$(drone_keys 3 142.0)" ""
variant "2 blades, 60 rev/s" "$(drone_keys 2 60.0)" ""
variant "2 blades, 100 rev/s" "$(drone_keys 2 100.0)" ""
variant "2 blades, 200 rev/s" "$(drone_keys 2 200.0)" ""
variant "3 blades, 200 rev/s" "$(drone_keys 3 200.0)" ""
variant "narrow blades (chord 0.10 / 0.04 r)" "" \
  's/root_chord_fraction: 0.20 /root_chord_fraction: 0.10 /; s/tip_chord_fraction: 0.08 /tip_chord_fraction: 0.04 /'
variant "wide blades (chord 0.30 / 0.15 r)" "" \
  's/root_chord_fraction: 0.20 /root_chord_fraction: 0.30 /; s/tip_chord_fraction: 0.08 /tip_chord_fraction: 0.15 /'
variant "no body to speak of (fuselage 0.05, arms 2 mm)" "" \
  's/fuselage_length_fraction: 0.55 /fuselage_length_fraction: 0.05 /; s/fuselage_width_fraction: 0.25 /fuselage_width_fraction: 0.05 /; s/arm_width_m: 0.012 /arm_width_m: 0.002 /'
variant "ON threshold 0.35, OFF 0.20 (polarity imbalance)" "" \
  's/contrast_on: 0.25 /contrast_on: 0.35 /; s/contrast_off: 0.25 /contrast_off: 0.20 /'
variant "background activity x4 (3.2 Hz/px)" "" 's/rate_hz: 0.8 /rate_hz: 3.2 /'
variant "background activity x10 (8 Hz/px)" "" 's/rate_hz: 0.8 /rate_hz: 8.0 /'
# beyond the airframes' range, to find the edge
variant "2 blades, 30 rev/s" "$(drone_keys 2 30.0)" ""
variant "hair-thin blades (chord 0.05 / 0.02 r)" "" \
  's/root_chord_fraction: 0.20 /root_chord_fraction: 0.05 /; s/tip_chord_fraction: 0.08 /tip_chord_fraction: 0.02 /'
variant "ON threshold 0.50, OFF 0.15" "" \
  's/contrast_on: 0.25 /contrast_on: 0.50 /; s/contrast_off: 0.25 /contrast_off: 0.15 /'
variant "background activity x30 (24 Hz/px)" "" 's/rate_hz: 0.8 /rate_hz: 24.0 /'
