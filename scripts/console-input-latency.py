#!/usr/bin/env python3
"""The web console's input-to-frame latency at the server, without a browser: against a running
`shoal serve --headless`, send a mouse move (POST /api/v1/console/input), then long-poll frames
until one reflects it (X-Input-Seq), 40 times 100 ms apart. The browser's share (decoding and
drawing) is what scripts/bench-web-console.sh adds to this.
Usage: console-input-latency.py URL   (the URL `shoal serve` prints)"""
import http.client
import json
import statistics
import sys
import time
import urllib.parse

url = urllib.parse.urlparse(sys.argv[1])
frames = http.client.HTTPConnection(url.hostname, url.port)
inputs = http.client.HTTPConnection(url.hostname, url.port)


def frame(after):
    frames.request("GET", f"/api/v1/console/frame?after={after}&viewer=latency")
    r = frames.getresponse()
    r.read()
    return r.status, int(r.getheader("X-Frame-Seq") or after), int(r.getheader("X-Input-Seq") or 0)


_, seq, _ = frame(0)
latencies = []
for k in range(40):
    start = time.perf_counter()
    move = {"events": [{"type": "mouse_move", "x": 700 + 5 * (k % 10), "y": 450}]}
    inputs.request("POST", "/api/v1/console/input", json.dumps(move), {"Content-Type": "application/json"})
    wanted = json.loads(inputs.getresponse().read())["input_seq"]
    while True:
        status, seq, shown = frame(seq)
        if shown >= wanted:
            break
    latencies.append(1e3 * (time.perf_counter() - start))
    time.sleep(0.1)
latencies.sort()
print(f"server input-to-frame latency over {len(latencies)} mouse moves: median {statistics.median(latencies):.1f} ms, "
      f"p95 {latencies[int(0.95 * (len(latencies) - 1))]:.1f} ms, max {latencies[-1]:.1f} ms")
