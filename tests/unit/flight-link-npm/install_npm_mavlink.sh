#!/usr/bin/env bash
# Test fixture: installs the independent MAVLink implementation (npm package node-mavlink, pinned)
# into the build tree for the flight-link cross-check. Fails clearly without node and npm.
set -euo pipefail
prefix="$1"
version="2.3.0"
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "flight-link npm cross-check: node and npm are required (Debian packages nodejs, npm)" >&2
  exit 1
fi
if [[ -f "$prefix/node_modules/node-mavlink/package.json" ]] &&
   grep -q "\"version\": \"$version\"" "$prefix/node_modules/node-mavlink/package.json"; then
  echo "node-mavlink $version already in $prefix"
  exit 0
fi
mkdir -p "$prefix"
npm install --prefix "$prefix" --no-audit --no-fund --no-save "node-mavlink@$version"
test -f "$prefix/node_modules/node-mavlink/package.json"
echo "node-mavlink $version installed in $prefix"
