#!/usr/bin/env python3
"""The shortest automated run: shoal_client.run() starts a private server on a free port,
runs the mission to t_end, and returns its metrics, last state and history (numpy); the
server and its temporary folder are gone when it returns.

    PYTHONPATH=python examples/python/private_run.py [missions/paper.json] [--shoal build/shoal]
"""
import argparse

import shoal_client

parser = argparse.ArgumentParser()
parser.add_argument("mission", nargs="?", default="missions/paper.json")
parser.add_argument("--shoal")
parser.add_argument("--t-end", type=float, default=60.0)
args = parser.parse_args()

r = shoal_client.run(args.mission, t_end=args.t_end, shoal=args.shoal)
print(f"status {r.state['status']} at t = {r.state['t']} s, server exit {r.exit_code}")
print("settling (s):", r.metrics["settling"])
print("settled:     ", r.metrics["settled"])
fe = r.history["formation_error"]
print(f"formation_error: {type(fe).__name__} {fe.shape} [sample, follower, x y z theta psi]; "
      f"largest |e_xyz| at the end {abs(fe[-1, :, :3]).max():.4f} m")
if r.state["status"] != "finished" or r.exit_code != 0:
    raise SystemExit("private_run: the run did not finish cleanly")
