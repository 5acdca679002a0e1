#!/usr/bin/env bash
# The floors of docs/architecture.md, checked on every #include "..." of the sources:
#   control <- sim <- {record, study, ui, web} <- app, and record <- foxglove <- app
# and, inside sim/, an engine that reads only the plain mission (sim/mission/mission.hpp) and
# its limits (sim/mission/limits.hpp), never the mission's format, the live run or the reports.
# With --graph, prints the room-to-room include counts instead of checking.
# One grep and one awk over every file (a process per include took a minute on a loaded machine).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"

# Every project include as "FILE INCLUDED" (paths from the root).
edges() {
    git ls-files -z -co --exclude-standard -- '*.cpp' '*.hpp' |
        xargs -0 -r grep -H '^#include "' 2>/dev/null |
        sed -n 's/^\([^:]*\):#include "\([^"]*\)".*/\1 \2/p' || true
}
# The rooms: sim/engine, sim/mission, ... inside sim/, else the top folder.
rooms='function room(p,   a) { split(p, a, "/"); return (a[1] == "sim" && p ~ /^sim\/[^\/]+\//) ? a[1] "/" a[2] : a[1] }'

if [ "${1:-}" = "--graph" ]; then
    edges | awk "$rooms"' { print room($1) " -> " room($2) }' | sort | uniq -c | awk '$2 != $4'
    exit 0
fi

edges | awk "$rooms"'
function allowed(from, inc) {
    if (from == "control") return inc ~ /^control\//
    if (from == "sim/engine")
        return inc ~ /^(control|sim\/engine)\// || inc == "sim/mission/mission.hpp" ||
               inc == "sim/mission/limits.hpp"
    if (from ~ /^sim\//) return inc ~ /^(control|sim)\//
    if (from == "record" || from == "study" || from == "web" || from == "ui")
        return inc ~ /^(control|sim)\// || index(inc, from "/") == 1
    if (from == "foxglove") return inc ~ /^(control|sim|record|foxglove)\//
    return 1
}
{
    if (!allowed(room($1), $2)) {
        printf "include-floors: %s includes %s, which %s may not (docs/architecture.md)\n", $1, $2, room($1) > "/dev/stderr"
        bad = 1
    }
}
END {
    if (bad) exit 1
    print "include-floors: every include keeps to its floor"
}'
