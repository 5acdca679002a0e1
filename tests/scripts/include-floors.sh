#!/usr/bin/env bash
# The floors of docs/architecture.md, checked on every #include "..." of the sources:
#   control <- sim <- {record, study, ui, web} <- app, and record <- foxglove <- app
# and, inside sim/, an engine that reads only the plain mission (sim/mission/mission.hpp) and
# its limits (sim/mission/limits.hpp), never the mission's format, the live run or the reports.
# With --graph, prints the room-to-room include counts instead of checking.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"

# Every project include as "FILE INCLUDED" (paths from the root).
edges() {
    git ls-files -co --exclude-standard -- '*.cpp' '*.hpp' | while read -r f; do
        [ -f "$f" ] || continue
        sed -n 's/^#include "\([^"]*\)".*/\1/p' "$f" | while read -r inc; do echo "$f $inc"; done
    done
}
room() {  # control, sim/engine, sim/mission, ..., or the top folder
    case "$1" in
        sim/*/*) echo "$1" | cut -d/ -f1-2 ;;
        *) echo "$1" | cut -d/ -f1 ;;
    esac
}

if [ "${1:-}" = "--graph" ]; then
    edges | while read -r f inc; do echo "$(room "$f") -> $(room "$inc")"; done | sort | uniq -c |
        awk '$2 != $4'
    exit 0
fi

allowed() {  # room of the includer, included path
    local from="$1" inc="$2"
    case "$from" in
        control) [[ "$inc" == control/* ]] ;;
        sim/engine) [[ "$inc" == control/* || "$inc" == sim/engine/* ||
                       "$inc" == sim/mission/mission.hpp || "$inc" == sim/mission/limits.hpp ]] ;;
        sim/*) [[ "$inc" == control/* || "$inc" == sim/* ]] ;;
        record | study | web | ui) [[ "$inc" == control/* || "$inc" == sim/* || "$inc" == "$from"/* ]] ;;
        foxglove) [[ "$inc" == control/* || "$inc" == sim/* || "$inc" == record/* || "$inc" == foxglove/* ]] ;;
        *) true ;;
    esac
}

bad=0
while read -r f inc; do
    r=$(room "$f")
    if ! allowed "$r" "$inc"; then
        echo "include-floors: $f includes $inc, which $r may not (docs/architecture.md)" >&2
        bad=1
    fi
done < <(edges)
[ "$bad" -eq 0 ] && echo "include-floors: every include keeps to its floor"
exit "$bad"
