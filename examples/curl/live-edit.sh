#!/usr/bin/env bash
# An operator's session with curl only (docs/api.md), against a running `shoal serve`:
# loads missions/paper.json, runs it at 100x real time, changes the delay of the leader's link
# to AUV1 and AUV1's formation offset mid-run, watches both take effect in /state and
# /events, and fetches the metrics. Exits non-zero at the first failure.
#
#   examples/curl/live-edit.sh [BASE_URL]     default http://127.0.0.1:8080
#
# SHOAL_TOKEN, when set, is sent as the bearer token (a server started with --token needs it for
# every route, reads included).
set -euo pipefail

BASE=${1:-http://127.0.0.1:8080}
API=$BASE/api/v1
HERE=$(cd "$(dirname "$0")" && pwd)
MISSION=${MISSION:-$HERE/../../missions/paper.json}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

AUTH=()
if [ -n "${SHOAL_TOKEN:-}" ]; then AUTH=(-H "Authorization: Bearer $SHOAL_TOKEN"); fi

fail() {
  echo "live-edit: $*" >&2
  exit 1
}
# -f: an HTTP error status fails the call, and with it the script.
get() { curl -fsS "${AUTH[@]}" "$API$1"; }
send() {   # METHOD PATH BODY
  curl -fsS -X "$1" "${AUTH[@]}" -H "Content-Type: application/json" --data-binary "$3" "$API$2"
}
# The number after the first "KEY": of a one-line JSON text (in /state the top-level keys come
# first). awk reads its whole input, so no upstream curl dies of a closed pipe.
field() {
  awk -v key="\"$1\":" '{ i = index($0, key)
    if (i) { s = substr($0, i + length(key)); match(s, /^-?[0-9][0-9.eE+-]*/); print substr(s, 1, RLENGTH); exit } }'
}
# Component K (1-based) of AUV1's formation error: vehicles are in order, and AUV1's comes first.
formation_error() {
  awk -v k="$1" '{ i = index($0, "\"formation_error\":[")
    if (i) { s = substr($0, i + 19); split(substr(s, 1, index(s, "]") - 1), a, ","); print a[k]; exit } }'
}
# Polls /state until simulated time reaches $1 s.
wait_until() {
  for _ in $(seq 1 400); do
    t=$(get /state | field t)
    if awk -v t="$t" -v want="$1" 'BEGIN { exit !(t >= want) }'; then return 0; fi
    sleep 0.05
  done
  fail "simulated time did not reach $1 s (stuck at $t s)"
}

echo "1. load $MISSION (replaces the mission, resets the world, paused)"
send PUT /mission "@$MISSION" > "$WORK/put.json"
revision=$(field revision < "$WORK/put.json")
[ -n "$revision" ] || fail "PUT /mission answered without a revision: $(cat "$WORK/put.json")"
echo "   revision $revision"

echo "2. start at 100x real time"
send POST /control '{"action": "speed", "rtf": 100}' > /dev/null
send POST /control '{"action": "start"}' > /dev/null
wait_until 100
echo "   t = $(get /state | field t) s, measured rtf $(get /state | field measured_rtf)"

echo "3. the leader's link to AUV1 (follower 1 hears sender 0) gets a constant 0.8 s delay"
edit=$(send PUT /channel/links/1/0 '{"delay": {"model": "constant", "value": 0.8}}')
delay_revision=$(field revision <<< "$edit")
[ "$delay_revision" -gt "$revision" ] || fail "the delay edit did not bump the revision: $edit"
# The mission's own delay is an expression: a constant 0.8 s can only be the new override.
mission=$(get /mission)
grep -q '"model":"constant","processing":0.0,"sound_speed":1500.0,"value":0.8}' <<< "$mission" ||
  fail "GET /mission does not show the link override"
echo "   revision $delay_revision"

echo "4. AUV1's offset moves 5 m along y, from (0, 25) to (0, 30)"
t_before=$(get /state | field t)
edit=$(send PUT /followers/AUV1/offset '[0, 30, 0, 0, 0]')
offset_revision=$(field revision <<< "$edit")
[ "$offset_revision" -gt "$delay_revision" ] || fail "the offset edit did not bump the revision: $edit"
state=$(get /state)
[ "$(field revision <<< "$state")" = "$offset_revision" ] || fail "/state is not at revision $offset_revision"
t_edit=$(field t <<< "$state")
echo "   applied between t = $t_before s and t = $t_edit s, revision $offset_revision"

echo "5. watch AUV1 move into its new slot: its formation error in y jumps to about -5 m, then closes"
wait_until "$(awk -v t="$t_edit" 'BEGIN { print t + 30 }')"
curl -fsS "${AUTH[@]}" -H "Accept: text/csv" "$API/history?series=formation_error&since=$t_before" > "$WORK/history.csv"
head -n 1 "$WORK/history.csv" | grep -q '^t,AUV1_x,AUV1_y,' || fail "unexpected history columns: $(head -c 200 "$WORK/history.csv")"
# Column 3 is AUV1_y: the largest deviation after the edit, and the latest value.
read -r worst latest < <(awk -F, 'NR > 1 { if (NR == 2 || $3 < worst) worst = $3; latest = $3 } END { print worst, latest }' \
  "$WORK/history.csv")
echo "   e_y: worst $worst m after the edit, $latest m at t = $(get /state | field t) s"
awk -v e="$worst" 'BEGIN { exit !(e < -4) }' || fail "the new offset never showed in the formation error (worst $worst m)"
awk -v e="$latest" 'BEGIN { exit !(e > -0.5 && e < 0.5) }' || fail "AUV1 did not reach its new slot (e_y = $latest m)"

echo "6. one second of /events: state at 5 Hz and every trigger event"
status=0
curl -fs -N --max-time 1 "${AUTH[@]}" "$API/events?rate=5" > "$WORK/events.txt" || status=$?
[ "$status" -eq 28 ] || fail "the event stream ended early (curl exit $status)"   # 28: our --max-time
states=$(grep -c '^event: state$' "$WORK/events.txt" || true)
triggers=$(grep -c '^event: trigger$' "$WORK/events.txt" || true)
auv1=$(grep -c '^data: {"follower":1,' "$WORK/events.txt" || true)
echo "   $states states, $triggers trigger events ($auv1 from AUV1)"
[ "$states" -ge 3 ] || fail "expected about 5 state events in a second, got $states"
[ "$triggers" -ge 1 ] || fail "no trigger events while running"
last_state=$(grep -A1 '^event: state$' "$WORK/events.txt" | tail -n 1)
[ "$(field revision <<< "$last_state")" = "$offset_revision" ] || fail "the streamed state is not at revision $offset_revision"

echo "7. the run's metrics so far"
get /metrics > "$WORK/metrics.json"
grep -q '"followers":\[{' "$WORK/metrics.json" || fail "GET /metrics has no followers: $(head -c 300 "$WORK/metrics.json")"
echo "   t_end $(field t_end < "$WORK/metrics.json") s, AUV1 saving rate $(field saving_rate < "$WORK/metrics.json")"
send POST /control '{"action": "pause"}' > /dev/null
echo "live-edit: ok"
