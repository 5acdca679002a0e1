#!/usr/bin/env python3
"""The soak's load (scripts/soak.sh): mixed clients against one `shoal serve` for a fixed time,
while the server's memory, file descriptors and threads are sampled from /proc.

Clients, each a thread with its own connections:
  sse      GET /events?rate=5, read for 2-10 s, then drop the connection and come back
  state    GET /state in a loop (and /metrics, /history?since= now and then)
  edit     random valid live edits: an offset, a gain, the channel delay, a link's override
  frame    the web console's long poll GET /console/frame?after=N, and some mouse input
  control  every 15-30 s: reset, speed, start (the run also restarts when it finishes)

Writes samples.csv (t, rss_kb, fds, threads) and summary.json to OUT, and prints the summary.
Usage: soak_load.py URL PID SECONDS OUT [TOKEN]
"""
import http.client
import json
import os
import random
import sys
import threading
import time
import urllib.parse

url, pid, seconds, out = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
token = sys.argv[5] if len(sys.argv) > 5 else ""
host = urllib.parse.urlparse(url)
stop = threading.Event()
lock = threading.Lock()
statuses = {}          # (client, status) -> count
errors = []            # transport errors and 5xx, with what was asked


def count(client, status, what=""):
    with lock:
        statuses[(client, status)] = statuses.get((client, status), 0) + 1
        if (isinstance(status, str) or status >= 500) and len(errors) < 50:
            errors.append(f"{client}: {what} -> {status}")


def connect(timeout=15):
    return http.client.HTTPConnection(host.hostname, host.port, timeout=timeout)


def headers(body=False):
    h = {"Host": host.netloc}
    if token:
        h["Authorization"] = "Bearer " + token
    if body:
        h["Content-Type"] = "application/json"
    return h


def call(conn, client, method, path, body=None):
    """One request on a kept-alive connection; a new connection after a transport error."""
    try:
        data = None if body is None else json.dumps(body)
        conn[0].request(method, "/api/v1" + path, body=data, headers=headers(body is not None))
        r = conn[0].getresponse()
        payload = r.read()
        count(client, r.status, f"{method} {path}")
        return r.status, payload, r
    except (OSError, http.client.HTTPException) as e:
        count(client, type(e).__name__, f"{method} {path}")
        conn[0].close()
        conn[0] = connect()
        time.sleep(0.2)
        return None, b"", None


def sse_client(name):
    rng = random.Random(name)
    while not stop.is_set():
        c = connect()
        try:
            c.request("GET", "/api/v1/events?rate=5", headers=headers())
            r = c.getresponse()
            count(name, r.status, "GET /events")
            until = time.time() + rng.uniform(2, 10)
            while time.time() < until and not stop.is_set():
                if not r.fp.readline():
                    break
        except (OSError, http.client.HTTPException) as e:
            count(name, type(e).__name__, "GET /events")
            time.sleep(0.2)
        finally:
            c.close()


def state_client(name):
    rng = random.Random(name)
    conn = [connect()]
    t = 0.0
    while not stop.is_set():
        status, payload, _ = call(conn, name, "GET", "/state")
        if status == 200:
            t = json.loads(payload)["t"]
        k = rng.random()
        if k < 0.1:
            call(conn, name, "GET", "/metrics")
        elif k < 0.2:
            call(conn, name, "GET", f"/history?series=formation_error&since={max(0.0, t - 20):.3f}")
        time.sleep(0.02)


def random_edit(rng, names):
    k = rng.randrange(4)
    if k == 0:
        return "PUT", f"/followers/{rng.choice(names)}/offset", [rng.uniform(-30, 30), rng.uniform(-30, 30), 0, 0, 0]
    if k == 1:
        return "PATCH", "/gains", {"controller": {"kappa2": rng.uniform(0.5, 5)}, "trigger": {"kappa4": rng.uniform(0.01, 0.1)}}
    if k == 2:
        return "PUT", "/channel/delay", {"model": "constant", "value": rng.uniform(0.05, 1.0)}
    # AUV1 hears the leader in every paper topology (examples/curl/live-edit.sh edits the same link).
    return "PUT", "/channel/links/1/0", {"delay": {"model": "constant", "value": rng.uniform(0.05, 1.0)}}


def edit_client(name):
    rng = random.Random(name)
    conn = [connect()]
    status, payload, _ = call(conn, name, "GET", "/mission")
    names = [f["name"] for f in json.loads(payload)["vehicles"]["followers"]]
    while not stop.is_set():
        method, path, body = random_edit(rng, names)
        call(conn, name, method, path, body)
        time.sleep(rng.uniform(0.05, 0.3))


def frame_client(name):
    rng = random.Random(name)
    conn = [connect()]
    after = 0
    while not stop.is_set():
        status, _, r = call(conn, name, "GET", f"/console/frame?after={after}&wait_ms=1000&viewer={name}")
        if status == 200 and r is not None:
            after = int(r.getheader("X-Frame-Seq", after))
        if rng.random() < 0.3:
            x, y = rng.uniform(0, 800), rng.uniform(0, 450)
            call(conn, name, "POST", "/console/input", {"events": [{"type": "mouse_move", "x": x, "y": y}]})


def control_client(name):
    rng = random.Random(name)
    conn = [connect()]
    call(conn, name, "POST", "/control", {"action": "speed", "rtf": 50})
    call(conn, name, "POST", "/control", {"action": "start"})
    while not stop.wait(rng.uniform(15, 30)):
        # A fresh connection: the server closes one left idle this long (keep-alive timeout).
        conn[0].close()
        conn[0] = connect()
        call(conn, name, "POST", "/control", {"action": "reset"})
        call(conn, name, "POST", "/control", {"action": "speed", "rtf": rng.choice([10, 50, 100])})
        call(conn, name, "POST", "/control", {"action": "start"})


def sample():
    def status_field(key):
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
        return -1
    return status_field("VmRSS"), len(os.listdir(f"/proc/{pid}/fd")), status_field("Threads")


def main():
    clients = [("sse1", sse_client), ("sse2", sse_client), ("state1", state_client),
               ("state2", state_client), ("edit1", edit_client), ("edit2", edit_client),
               ("frame1", frame_client), ("control", control_client)]
    threads = [threading.Thread(target=f, args=(n,), daemon=True) for n, f in clients]
    for th in threads:
        th.start()
    start = time.time()
    samples = []
    with open(os.path.join(out, "samples.csv"), "w") as f:
        f.write("t,rss_kb,fds,threads\n")
        while time.time() - start < seconds:
            rss, fds, nthreads = sample()
            samples.append((time.time() - start, rss, fds, nthreads))
            f.write("%.1f,%d,%d,%d\n" % samples[-1])
            f.flush()
            time.sleep(min(5.0, max(0.5, seconds / 120)))
    stop.set()
    for th in threads:
        th.join(timeout=15)
    # Flat: after a warm-up of a tenth of the run, the last third's highest memory is within
    # 10 % (and 16 MiB) of the middle third's, and descriptors and threads no higher than the
    # highest seen in warm-up's end plus the soak's own connections churning.
    warm = [s for s in samples if s[0] >= seconds / 10]
    third = max(1, len(warm) // 3)
    middle, last = warm[third:2 * third] or warm, warm[-third:]
    rss_mid, rss_last = max(s[1] for s in middle), max(s[1] for s in last)
    fds_mid, fds_last = max(s[2] for s in middle), max(s[2] for s in last)
    thr_mid, thr_last = max(s[3] for s in middle), max(s[3] for s in last)
    by_status = {}
    for (client, status), n in statuses.items():
        by_status[str(status)] = by_status.get(str(status), 0) + n
    summary = {
        "seconds": round(time.time() - start, 1),
        "requests": sum(statuses.values()),
        "by_status": dict(sorted(by_status.items())),
        "errors": errors,
        "rss_kb": {"first": samples[0][1], "middle_max": rss_mid, "last_max": rss_last,
                   "max": max(s[1] for s in samples)},
        "fds": {"first": samples[0][2], "middle_max": fds_mid, "last_max": fds_last,
                "max": max(s[2] for s in samples)},
        "threads": {"first": samples[0][3], "middle_max": thr_mid, "last_max": thr_last,
                    "max": max(s[3] for s in samples)},
    }
    failures = []
    if errors:
        failures.append(f"{len(errors)} transport errors or 5xx")
    if rss_last > max(rss_mid * 1.10, rss_mid + 16384):
        failures.append(f"memory grew: {rss_mid} kB -> {rss_last} kB")
    if fds_last > fds_mid + 8:
        failures.append(f"file descriptors grew: {fds_mid} -> {fds_last}")
    if thr_last > thr_mid + 8:
        failures.append(f"threads grew: {thr_mid} -> {thr_last}")
    summary["failures"] = failures
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(summary, indent=1))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
