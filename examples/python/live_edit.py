#!/usr/bin/env python3
"""A live edit with shoal_client, as examples/curl/live-edit.sh does with curl: run the paper
mission at 100x, move AUV1's offset 5 m along y with a read-modify-write (client.edit()) while
another operator's edit slips in, so the first try is refused (409) and retried on the newer
mission; read the event stream for a second; then read AUV1's formation error as numpy arrays
and check that it jumped to about -5 m and closed again. Exits 1 at the first failure.

    PYTHONPATH=python examples/python/live_edit.py [--url http://127.0.0.1:8080] [--token T]
    PYTHONPATH=python examples/python/live_edit.py --shoal build/shoal   # a private server
"""
import argparse
import os
import time

import numpy as np

import shoal_client

parser = argparse.ArgumentParser()
parser.add_argument("--url", help="a running `shoal serve` (else a private one)")
parser.add_argument("--token", default=os.environ.get("SHOAL_TOKEN"))
parser.add_argument("--shoal", help="the shoal binary for a private server")
parser.add_argument("--mission", default="missions/paper.json")
args = parser.parse_args()


def fail(message):
    raise SystemExit(f"live_edit: {message}")


server = None
if args.url:
    client = shoal_client.Client(args.url, token=args.token)
    client.put_mission(shoal_client.Client(args.url, token=args.token).get_mission())
else:
    server = shoal_client.Server(args.mission, shoal=args.shoal, token=args.token)
    client = server.client
other = shoal_client.Client(client.url, token=args.token)   # a second operator

try:
    print("1. start at 100x and wait for t = 60 s (a long poll, not a polling loop)")
    client.speed(100)
    client.start()
    state = client.wait(until=60, timeout=30)
    t_before = state["t"]
    print(f"   t = {t_before} s, status {state['status']}")

    print("2. AUV1's offset from (0, 25) to (0, 30), read-modify-write; another edit comes "
          "in between")
    with client.edit() as mission:
        offset = mission["vehicles"]["followers"][0]["offset"]
        mission["vehicles"]["followers"][0]["offset"] = [offset[0], offset[1] + 5, *offset[2:]]
        # The other operator's edit lands after our read: our If-Match is now stale.
        other.patch_gains({"trigger": {"kappa4": 0.12}})
    print(f"   applied at revision {client.last_edit['revision']} after "
          f"{client.last_edit_attempts} tries (the first refused 409 stale_revision)")
    if client.last_edit_attempts < 2:
        fail("the edit was not retried after the other operator's")
    mission = client.get_mission()
    if mission["vehicles"]["followers"][0]["offset"][1] != offset[1] + 5:
        fail(f"the offset is {mission['vehicles']['followers'][0]['offset']}")
    if mission["trigger"]["kappa4"] != 0.12:
        fail("the other operator's edit was lost")
    t_edit = client.get_state(vehicles="none")["t"]

    print("3. a second of the event stream")
    counts = {"state": 0, "trigger": 0}
    began = time.monotonic()
    with client.events(rate=5, vehicles="AUV1", fields="formation_error") as stream:
        for event in stream:
            counts[event.event] += 1
            if time.monotonic() - began > 1.0:
                break
    print(f"   {counts['state']} state events, {counts['trigger']} trigger events")
    if counts["state"] < 3 or counts["trigger"] < 1:
        fail(f"too few events: {counts}")

    print("4. AUV1 moves into its new slot: history() as numpy")
    client.wait(until=t_edit + 40, timeout=30)
    h = client.history(series=["formation_error"], vehicles="AUV1", since=t_before)
    e_y = h["formation_error"][:, 0, 1]                # [sample, follower, component]
    print(f"   {type(e_y).__name__} {h['formation_error'].shape}: e_y {e_y[0]:.3f} m at "
          f"t = {h.t[0]} s, "
          f"worst {e_y.min():.3f} m at t = {h.t[np.argmin(e_y)]} s, {e_y[-1]:.3f} m at "
          f"t = {h.t[-1]} s")
    if not e_y.min() < -4:
        fail(f"the new offset never showed in the formation error (worst {e_y.min()} m)")
    if not abs(e_y[-1]) < 0.5:
        fail(f"AUV1 did not reach its new slot (e_y = {e_y[-1]} m)")
    print("live_edit: ok")
finally:
    if server is not None:
        code = server.close()
        if code != 0:
            fail(f"the private server exited {code}")
