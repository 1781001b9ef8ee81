#!/usr/bin/env bash
# CTest fixture: installs the official MCAP reader and Foxglove's OMG IDL / CDR decoder from the npm
# registry into the build tree (pinned versions). Fails, naming what is missing, without node/npm.
set -euo pipefail
prefix="$1"
for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "npm_setup: '$tool' is not installed; the MCAP reader check needs Node.js with npm" \
         "(Debian: nodejs + npm, see scripts/install-deps.sh)" >&2
    exit 1
  fi
done
mkdir -p "$prefix"
npm install --prefix "$prefix" --no-audit --no-fund --loglevel=error \
  @mcap/core@2.2.2 @foxglove/omgidl-parser@1.1.0 @foxglove/omgidl-serialization@1.0.3
test -d "$prefix/node_modules/@mcap/core"
