#!/usr/bin/env bash
# Record a synthetic pad, export it as MCAP, and read it back with @mcap/core (mcap_check.cjs):
# same channels, schemas and message counts as the recording (read with the sqlite3 shell), every
# message decoded from its omgidl schema. Judged by exit codes.
set -euo pipefail
build="$1"
here="$(cd "$(dirname "$0")" && pwd)"
recorder="$build/services/recorder/node/mmeloc-recorder"
feed="$build/tests/integration/recorder/mmeloc-test-recorder-feed"
command -v node > /dev/null || { echo "mcap_check: node is not installed" >&2; exit 1; }
command -v sqlite3 > /dev/null || { echo "mcap_check: sqlite3 is not installed" >&2; exit 1; }
tmp="$(mktemp -d)"
rec_pid=""
cleanup() { [ -n "$rec_pid" ] && kill -9 "$rec_pid" 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
domain=$(( $$ % 200 + 10 ))
dds=(--domain "$domain" --participant-profile mmeloc_participant_local)

"$recorder" record -o "$tmp/run.db3" "${dds[@]}" &
rec_pid=$!
"$feed" --domain "$domain" --duration 1 --health
kill -TERM "$rec_pid"
wait "$rec_pid"
rec_pid=""

"$recorder" export "$tmp/run.db3" --format mcap -o "$tmp/run.mcap"
sqlite3 -json "$tmp/run.db3" \
  "SELECT t.name, t.pad, t.type_name, t.idl, count(m.id) AS count FROM topics t
   JOIN messages m ON m.topic_id = t.id GROUP BY t.id ORDER BY t.id" > "$tmp/expected.json"
node "$here/mcap_check.cjs" "$build/npm/node_modules" "$tmp/run.mcap" "$tmp/expected.json"
