#!/usr/bin/env bash
# `shoal serve --foxglove` against Foxglove's own client library (tests/foxglove/client.js on
# @foxglove/ws-protocol, pinned; `npm ci` at test time): channels, a decoded SceneUpdate, a
# parameter set and the mission revision it made, a refusal (docs/console.md, "Foxglove").
# Usage: tests/foxglove/check.sh SHOAL_BINARY MISSION
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
shoal="$1"
mission="$2"
source "$here/../support/node_session.sh"

install_node_client "$here"

"$shoal" serve "$mission" --port 0 --console none --rtf 5 --autosave off --foxglove 0 \
  >"$work/serve.out" 2>"$work/serve.err" &
server=$!
for _ in $(seq 100); do grep -q "listening on" "$work/serve.out" && break; sleep 0.1; done
ws="$(sed -n 's/^foxglove on //p' "$work/serve.out")"
[ -n "$ws" ] || { cat "$work/serve.err"; exit 1; }
node "$here/client.js" "$ws"
kill -TERM "$server"
wait "$server"
server=""
