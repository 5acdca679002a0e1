#!/usr/bin/python3
"""`shoal run --out DIR --format h5` read back with h5py (python3-h5py) against the CSV of the
same run: every dataset with a timeseries.csv block equals its columns (float32: 7 digits),
with the shapes [sample, follower, component], units, the mission attribute and the followers'
names; `--series`/`--vehicles` choose what is written (in the API's selection syntax), and
`--tidy` writes the same values in long form. Usage: h5-results.py path/to/shoal mission.json"""
import csv
import json
import subprocess
import sys
import tempfile

import h5py
import numpy as np

shoal, mission = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="shoal-h5-")
failures = []


def run(out, *extra):
    r = subprocess.run([shoal, "run", mission, "--t-end", "20", "--out", f"{work}/{out}", *extra],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"h5-results: shoal run {' '.join(extra)} exited {r.returncode}: {r.stderr}")
    return f"{work}/{out}"


def expect(condition, message):
    if not condition:
        failures.append(message)


wide = run("csv")
with open(f"{wide}/timeseries.csv") as f:
    rows = list(csv.reader(f))
header, table = rows[0], np.array([[float(x) for x in row] for row in rows[1:]])
column = {name: k for k, name in enumerate(header)}

h5dir = run("h5", "--format", "h5")
with h5py.File(f"{h5dir}/timeseries.h5", "r") as f:
    names = [n.decode() if isinstance(n, bytes) else n for n in f["vehicles"][()]]
    m = json.loads(f.attrs["mission"])
    expect(m["name"] == json.load(open(mission))["name"], "the mission attribute")
    expect(m["time"]["end"] == 20, f"the mission as run (--t-end 20): {m['time']}")
    np.testing.assert_allclose(f["t"][()], table[:, 0], rtol=0, atol=1e-9)
    compared = 0
    for key, data in f.items():
        if key in ("t", "vehicles"):
            continue
        block = data.attrs.get("csv")
        expect(block is not None, f"{key}: every default series has its csv block")
        values = data[()]
        expect(data.dtype == np.float32, f"{key}: float32, not {data.dtype}")
        expect(data.compression == "gzip" and data.shuffle, f"{key}: compressed and shuffled")
        expect(data.chunks is not None, f"{key}: chunked")
        expect(len(data.attrs["units"].split()) == values.shape[-1], f"{key}: a unit per component")
        if data.attrs["axes"] == "sample component":
            expect(values.shape == (len(table), 5), f"{key}: shape {values.shape}")
            cols = [column[f"{block}_{c}"] for c in data.attrs["components"].split()]
            got, want = values, table[:, cols]
        else:
            comps = data.attrs["components"].split()
            expect(values.shape == (len(table), len(names), len(comps)), f"{key}: {values.shape}")
            cols = [[column[f"{n}_{block}" if comps == ["value"] else f"{n}_{block}_{c}"]
                     for c in comps] for n in names]
            got, want = values, table[:, np.array(cols)]
        ok = np.allclose(got, want, rtol=2e-7, atol=1e-30, equal_nan=True)
        expect(ok, f"{key}: differs from the CSV by up to {np.nanmax(np.abs(got - want))}")
        compared += 1
    expect(compared == 15, f"{compared} series compared, 15 wanted")
    print(f"h5-results: {compared} series equal to timeseries.csv's columns "
          f"({len(table)} samples x {len(names)} followers)")

chosen = run("chosen", "--format", "h5", "--series", "formation_error,leader",
             "--vehicles", "2-3,AUV5")
with h5py.File(f"{chosen}/timeseries.h5", "r") as f:
    expect(sorted(f.keys()) == ["formation_error", "leader", "t", "vehicles"], f"keys {list(f)}")
    names = [n.decode() if isinstance(n, bytes) else n for n in f["vehicles"][()]]
    expect(names == ["AUV2", "AUV3", "AUV5"], f"vehicles {names}")
    fe = f["formation_error"][()]
    expect(fe.shape == (len(table), 3, 5), f"formation_error {fe.shape}")
    # formation_error = eta - p0 - offset: AUV5's, from the CSV's columns and the mission.
    o = m["vehicles"]["followers"][4]["offset"]
    eta = table[:, [column[f"AUV5_eta_{c}"] for c in ("x", "y", "z", "theta", "psi")]]
    p0 = table[:, [column[f"p0_{c}"] for c in ("x", "y", "z", "theta", "psi")]]
    expect(np.allclose(fe[:, 2, :], eta - p0 - np.array(o), atol=2e-4), "AUV5's formation error")

tidy = run("tidy", "--tidy", "--series", "eta,events", "--vehicles", "AUV1")
with open(f"{tidy}/timeseries.csv") as f:
    long_rows = list(csv.DictReader(f))
expect(list(long_rows[0].keys()) == ["t", "vehicle", "quantity", "component", "value"],
       f"tidy header {list(long_rows[0].keys())}")
expect(len(long_rows) == len(table) * 6, f"{len(long_rows)} rows, {len(table) * 6} wanted")
xs = [float(r["value"]) for r in long_rows if r["quantity"] == "eta" and r["component"] == "x"]
expect(np.array_equal(xs, table[:, column["AUV1_eta_x"]]), "tidy AUV1 eta x equals the wide CSV")
ev = [float(r["value"]) for r in long_rows if r["quantity"] == "events"]
expect(np.array_equal(ev, table[:, column["AUV1_event"]]), "tidy events equal the wide CSV")

# shoal export: a recording of the same run gives the same series, as CSV and as HDF5.
recorded = subprocess.run([shoal, "run", mission, "--t-end", "20", "--record", f"{work}/run.mcap"],
                          capture_output=True, text=True)
expect(recorded.returncode == 0, f"run --record: {recorded.stderr}")
for to in ("csv", "h5"):
    r = subprocess.run([shoal, "export", f"{work}/run.mcap", "--to", to, "--out", f"{work}/ex-{to}"],
                       capture_output=True, text=True)
    expect(r.returncode == 0, f"export --to {to}: {r.stdout}{r.stderr}")
with open(f"{work}/ex-csv/timeseries.csv") as f:
    exported = list(csv.reader(f))
expect(exported[0] == header, "export --to csv: the run's header")
ex = np.array([[float(x) for x in row] for row in exported[1:]])
expect(ex.shape == table.shape and np.array_equal(ex, table, equal_nan=True),
       "export --to csv: the run's values")
with h5py.File(f"{work}/ex-h5/timeseries.h5", "r") as f, \
        h5py.File(f"{h5dir}/timeseries.h5", "r") as g:
    for key in g:
        if key != "vehicles":
            expect(np.array_equal(f[key][()], g[key][()], equal_nan=True), f"export --to h5: {key}")
print("h5-results: shoal export of the run's recording equals the run's files")

bad = subprocess.run([shoal, "run", mission, "--t-end", "1", "--out", f"{work}/bad",
                      "--series", "eta,nothing"], capture_output=True, text=True)
expect(bad.returncode == 1 and "unknown series 'nothing'" in bad.stderr, f"--series: {bad.stderr}")
bad = subprocess.run([shoal, "run", mission, "--t-end", "1", "--out", f"{work}/bad",
                      "--vehicles", "7"], capture_output=True, text=True)
expect(bad.returncode == 1 and "--vehicles" in bad.stderr, f"--vehicles: {bad.stderr}")

subprocess.run(["rm", "-rf", work])
for message in failures:
    print("FAIL", message)
print("h5-results:", "ok" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
