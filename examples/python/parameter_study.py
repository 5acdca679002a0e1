#!/usr/bin/env python3
"""A parameter study with shoal_client: the trigger's kappa5 (eq. 33's threshold gain) at three
values, each mission run on a private server for 100 s (shoal_client.run), and a table of
events, saving rate and settling time per value. A larger threshold must give fewer events
(docs/scenario.md section 5: the trigger fires when the measured error passes it); the script
exits 1 when it does not.

    PYTHONPATH=python examples/python/parameter_study.py [missions/paper.json] [--shoal build/shoal]
"""
import argparse
import copy
import json

import shoal_client

parser = argparse.ArgumentParser()
parser.add_argument("mission", nargs="?", default="missions/paper.json")
parser.add_argument("--shoal", help="the shoal binary (else $SHOAL, else shoal on PATH)")
parser.add_argument("--t-end", type=float, default=100.0)
args = parser.parse_args()

with open(args.mission) as f:
    base = json.load(f)

rows = []
for kappa5 in (0.05, 0.2, 0.8):
    mission = copy.deepcopy(base)
    mission["name"] = f"{base['name']}-kappa5-{kappa5}"
    mission["trigger"]["kappa5"] = kappa5
    result = shoal_client.run(mission, t_end=args.t_end, shoal=args.shoal,
                              series=["formation_error", "events"])
    m = result.metrics
    events = sum(f["events"] for f in m["followers"])
    saving = sum(f["saving_rate"] for f in m["followers"]) / len(m["followers"])
    fe = result.history["formation_error"]          # [sample, follower, x y z theta psi]
    last_error = float(abs(fe[-1, :, :3]).max())
    rows.append((kappa5, events, saving, m["settling"]["formation_position"],
                 m["settled"]["formation_position"], last_error, result.exit_code))

print(f"{'kappa5':>7} {'events':>7} {'saving':>7} {'settling (s)':>12} {'settled':>7} "
      f"{'|e| at end (m)':>14} {'exit':>4}")
for kappa5, events, saving, settling, settled, last_error, code in rows:
    time = "-" if settling is None else f"{settling:.1f}"
    print(f"{kappa5:>7} {events:>7} {saving:>7.3f} {time:>12} {str(settled):>7} "
          f"{last_error:>14.4f} {code:>4}")

if not rows[0][1] > rows[-1][1]:
    raise SystemExit(f"parameter_study: kappa5 {rows[-1][0]} gave no fewer events than "
                     f"{rows[0][0]} ({rows[-1][1]} vs {rows[0][1]})")
if any(code != 0 for *_, code in rows):
    raise SystemExit("parameter_study: a private server did not stop cleanly")
print("parameter_study: ok")
