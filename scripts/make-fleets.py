#!/usr/bin/env python3
"""Writes the shipped fleet missions missions/scale/fleet-{10,100,1000,10000}.json:
the practical configuration of missions/paper.json (docs/scenario.md sections 9 and 10: local
coupling, predict, ...) on a generated fleet, so that each file stays a few kilobytes at any N.

    python3 scripts/make-fleets.py

Each fleet: a square grid of slots 10 m apart (the leader ahead of its first row), started 2 m
and 0.05 rad from its slot at most (seeded), on the grid's 4-neighbour links (2 to 4 per
follower), with a leader link to every 2nd follower so that every follower hears the leader
directly or through one neighbour (docs/missions.md: the FxTSO's delayed, predicted relays add a
bias per hop, and with a link every 4th follower fleet-100 ends 0.19-0.33 m off its slots).
4 neighbours rather than 8: every FxTSO link costs 10 fractional powers a step, and on 4
neighbours the fleets settle as well (fleet-1000: within 0.2 m by 14 s, steady 0.034 m at worst,
against 13.5 s and 0.062 m on 8; docs/missions.md). fleet-10 is the same family at the size of
scripts/bench-scale.sh's smallest point, so that its per-follower ratios compare like with like.
"""
import copy
import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
MISSIONS = ROOT / "missions"

paper = json.loads((MISSIONS / "paper.json").read_text())

for count in (10, 100, 1000, 10000):
    m = copy.deepcopy(paper)
    m["name"] = f"fleet-{count}"
    m["description"] = (
        f"{count} followers on a 10 m grid with 4-neighbour links and a leader link to every "
        "2nd follower, under the practical switches of paper.json "
        "(docs/scenario.md sections 9-10)."
    )
    vehicles = m["vehicles"]
    del vehicles["followers"]
    vehicles["fleet"] = {
        "count": count,
        "name_prefix": "AUV",
        "formation": {"pattern": "grid", "spacing": 10.0, "columns": 0,
                      "half_angle": 0.7853981633974483, "orientation": 0.0},
        "start": {"eta": None, "nu": None},
        "scatter": {"position": 2.0, "angle": 0.05, "seed": 1},
        "overrides": [],
    }
    m["topology"] = {
        "generator": {"pattern": "grid", "neighbours": 4, "columns": 0, "radius": 0.0,
                      "probability": 1.0, "seed": 1, "weight": 1.0},
        "leader_links": {"every": 2, "weight": 1.0},
        "edges": [],
    }
    out = MISSIONS / "scale" / f"fleet-{count}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(m, indent=2) + "\n")
    print(out.relative_to(ROOT), out.stat().st_size, "bytes")
