#!/usr/bin/env python3
"""`shoal serve --autosave FILE` keeps the live mission on disk at every
accepted revision, and `--resume` restores it. Each round starts a server, fires a burst of
live edits (each sets controller.kappa1 to a value of its own), kills the server with SIGKILL
in the middle of the burst, then checks the file: it must be a whole mission that `shoal
validate` accepts, its kappa1 one of the values sent, and no older than the last edit the
server acknowledged (an acknowledged edit is on disk before the answer). The last round resumes
from the file and reads the mission back. Usage: autosave-kill.py path/to/shoal mission.json"""
import json, os, signal, subprocess, sys, tempfile, threading, time, urllib.request

shoal, mission = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="shoal-autosave-")
autosave = os.path.join(work, "state", "autosave.json")
ROUNDS, BURST = 4, 400


def start(*extra):
    p = subprocess.Popen([shoal, "serve", mission, "--port", "0", "--paused", "--console", "none",
                          "--autosave", autosave, *extra],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    if not line.startswith("listening on "):
        sys.exit(f"autosave-kill: no URL from shoal serve: {line!r} {p.stderr.read()}")
    return p, line.split()[-1] + "/api/v1"


def patch(api, value):
    body = json.dumps({"controller": {"kappa1": value}}).encode()
    req = urllib.request.Request(api + "/mission", data=body, method="PATCH",
                                 headers={"Content-Type": "application/merge-patch+json"})
    with urllib.request.urlopen(req, timeout=10) as r:
        return json.load(r)["revision"]


def kappa1_on_disk():
    with open(autosave) as f:
        doc = json.load(f)   # a torn file would not parse
    check = subprocess.run([shoal, "validate", autosave], capture_output=True, text=True)
    if check.returncode != 0:
        sys.exit(f"autosave-kill: shoal validate refused the autosave: {check.stdout}{check.stderr}")
    return doc["controller"]["kappa1"]


sent = set()
for round_ in range(ROUNDS):
    server, api = start()
    acked = []           # values whose edit was answered, in order
    stop = threading.Event()

    def burst(base):
        for k in range(BURST):
            if stop.is_set():
                return
            value = round(base + k * 1e-4, 6)
            sent.add(value)
            try:
                patch(api, value)
                acked.append(value)
            except Exception:
                return   # the server died mid-request

    t = threading.Thread(target=burst, args=(0.1 + round_ * 0.05,))
    t.start()
    # Kill it somewhere in the burst, later each round.
    while len(acked) < 20 + round_ * 60 and t.is_alive():
        time.sleep(0.001)
    server.send_signal(signal.SIGKILL)
    server.wait()
    stop.set()
    t.join()
    on_disk = kappa1_on_disk()
    if on_disk not in sent:
        sys.exit(f"autosave-kill: round {round_}: kappa1 {on_disk} on disk was never sent")
    if acked and on_disk < acked[-1]:
        sys.exit(f"autosave-kill: round {round_}: the edit to {acked[-1]} was acknowledged, "
                 f"but the file holds {on_disk}")
    print(f"round {round_}: killed after {len(acked)} acknowledged edits; "
          f"the file holds kappa1 = {on_disk} (last acknowledged {acked[-1] if acked else None})")

# --resume restores the last revision.
server, api = start("--resume")
with urllib.request.urlopen(api + "/mission", timeout=10) as r:
    resumed = json.load(r)["controller"]["kappa1"]
server.send_signal(signal.SIGTERM)
server.wait()
if resumed != on_disk:
    sys.exit(f"autosave-kill: --resume gave kappa1 {resumed}, the file holds {on_disk}")
print(f"--resume: kappa1 = {resumed}, as saved")
