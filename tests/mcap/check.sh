#!/usr/bin/env bash
# The independent MCAP check (tests/mcap/check.js, Foxglove's @mcap/core) on recordings shoal
# writes: a headless run, and a live session with an offset and a delay edit, with messages.
# Then it must fail on damage: a flipped byte in a chunk, and a file cut short.
# Usage: tests/mcap/check.sh SHOAL_BINARY MISSION
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
shoal="$1"
mission="$2"
source "$here/../support/node_session.sh"

install_node_client "$here"

"$shoal" run "$mission" --t-end 60 --record "$work/run.mcap" >/dev/null

# A live session: serve, two edits mid-run through the API, stop with SIGTERM.
"$shoal" serve "$mission" --port 0 --console none --rtf 20 --record "$work/live.mcap" --record-messages \
  >"$work/serve.out" 2>"$work/serve.err" &
server=$!
for _ in $(seq 100); do grep -q "listening on" "$work/serve.out" && break; sleep 0.1; done
url="$(sed -n 's/^listening on //p' "$work/serve.out")"
[ -n "$url" ] || { cat "$work/serve.err"; exit 1; }
sleep 1
curl -sf -X PUT "$url/api/v1/followers/AUV1/offset" -H "Content-Type: application/json" -d "[0, 30, 0, 0, 0]" >/dev/null
sleep 1
curl -sf -X PUT "$url/api/v1/channel/delay" -H 'Content-Type: application/json' \
  -d '{"model":"constant","value":3}' >/dev/null
sleep 1
kill -TERM "$server"
wait "$server"
server=""

node "$here/check.js" "$work/run.mcap" "$work/live.mcap"
"$shoal" replay "$work/live.mcap" --verify
# The replay console drawn at session time 20 s (the recorded sample there; the session is about
# 60 s long at rtf 20, and a time beyond its end is refused).
"$shoal" snapshot "$work/live.mcap" --at 20 --out "$work/live-t20.png" --size 800x600
[ "$(head -c 8 "$work/live-t20.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] || { echo "no PNG"; exit 1; }

# Damage must be caught: one byte flipped in the middle of the file (inside a chunk) ...
cp "$work/run.mcap" "$work/flipped.mcap"
size=$(stat -c %s "$work/flipped.mcap")
at=$((size / 2))
byte=$(dd if="$work/flipped.mcap" bs=1 skip="$at" count=1 2>/dev/null | od -An -tu1 | tr -d ' ')
printf "$(printf '\\%03o' $(((byte + 1) % 256)))" | dd of="$work/flipped.mcap" bs=1 seek="$at" conv=notrunc 2>/dev/null
if node "$here/check.js" "$work/flipped.mcap"; then echo "check.js accepted a damaged file"; exit 1; fi
# ... and so must a file cut short.
head -c $((size * 2 / 3)) "$work/run.mcap" >"$work/cut.mcap"
if node "$here/check.js" "$work/cut.mcap"; then echo "check.js accepted a cut file"; exit 1; fi
echo "mcap check: shoal's recordings pass @mcap/core; damaged ones fail it"
