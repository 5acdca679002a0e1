#!/usr/bin/python3
"""A sweep's report: DIR/report.md and DIR/figures/*.png from DIR/runs.csv and DIR/sweep.json.

    /usr/bin/python3 scripts/sweep_report.py DIR        (run by `shoal sweep` and `shoal sweep merge`)
    /usr/bin/python3 scripts/sweep_report.py --self-test

Success (docs/sweeps.md): the run finished (did not diverge), the formation settled in position and
angle inside the metrics window, and its steady formation error is within the base mission's
formation tolerance. Rates carry 95 % Wilson score intervals.
"""
import csv
import json
import math
import pathlib
import sys

METRICS = ["saving_mean", "events_mean", "settling_formation_position", "steady_formation_position",
           "steady_leader_position", "steady_disturbance", "min_separation"]
Z95 = 1.959963984540054


def wilson(successes, n, z=Z95):
    """95 % Wilson score interval of a binomial proportion."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def ranks(values):
    """Ranks 1..n, ties sharing their mean rank."""
    order = sorted(range(len(values)), key=lambda k: values[k])
    r = [0.0] * len(values)
    k = 0
    while k < len(order):
        j = k
        while j + 1 < len(order) and values[order[j + 1]] == values[order[k]]:
            j += 1
        for m in range(k, j + 1):
            r[order[m]] = (k + j) / 2 + 1
        k = j + 1
    return r


def spearman(x, y):
    """Spearman's rank correlation (Pearson's over ranks); NaN when either side is constant."""
    pairs = [(a, b) for a, b in zip(x, y) if a is not None and b is not None and math.isfinite(a) and math.isfinite(b)]
    if len(pairs) < 3:
        return float("nan"), len(pairs)
    rx, ry = ranks([p[0] for p in pairs]), ranks([p[1] for p in pairs])
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    cov = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    vx, vy = sum((a - mx) ** 2 for a in rx), sum((b - my) ** 2 for b in ry)
    return (cov / math.sqrt(vx * vy) if vx > 0 and vy > 0 else float("nan")), len(pairs)


def pareto_front(points):
    """Indices of the points no other point beats: (maximise a, minimise b)."""
    front = []
    for k, (a, b) in enumerate(points):
        if not any((a2 >= a and b2 <= b) and (a2 > a or b2 < b) for a2, b2 in points):
            front.append(k)
    return sorted(front, key=lambda k: points[k][0])


def number(text):
    """A runs.csv cell as a float: "never" is infinity, empty is None, text stays text."""
    if text == "":
        return None
    if text == "never":
        return float("inf")
    try:
        return float(text)
    except ValueError:
        return text


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "never"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def pct(x):
    return "-" if math.isnan(x) else f"{100 * x:.1f} %"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def summary(values):
    """min / median / p95 / max of the finite values (numpy's linear interpolation)."""
    v = sorted(x for x in values if x is not None and math.isfinite(x))
    if not v:
        return "-"

    def q(p):
        pos = p * (len(v) - 1)
        lo = math.floor(pos)
        hi = min(lo + 1, len(v) - 1)
        return v[lo] + (v[hi] - v[lo]) * (pos - lo)

    return f"min {fmt(v[0])}, median {fmt(q(0.5))}, p95 {fmt(q(0.95))}, max {fmt(v[-1])} ({len(v)} runs)"


class Sweep:
    def __init__(self, out):
        self.out = out
        self.manifest = json.loads((out / "sweep.json").read_text())
        with open(out / "runs.csv", newline="") as f:
            self.rows = list(csv.DictReader(f))
        self.axes = [a["name"] for a in self.manifest["axes"]]
        self.seed_axes = {a["name"] for a in self.manifest["axes"] if a.get("seed")}
        self.report = self.manifest.get("report") or {}
        tolerance = self.manifest["base"]["metrics"]["formation_position_tolerance"]
        self.tolerance = self.report.get("steady_tolerance", tolerance)
        self.settled = self.report.get("success_settled", ["formation_position", "formation_angle"])
        for r in self.rows:
            r["success"] = self.success(r)
        self.metrics = [m for m in METRICS if self.rows and m in self.rows[0]]

    def success(self, r):
        if r["status"] != "finished":
            return False
        if any(r["settling_" + q] in ("never", "") for q in self.settled):
            return False
        steady = number(r["steady_formation_position"])
        return isinstance(steady, float) and steady <= self.tolerance

    def values(self, column):
        return [number(r[column]) for r in self.rows]

    def numeric(self, column):
        return all(isinstance(v, float) for v in self.values(column))

    def groups(self, axis):
        """(label, rows) per axis value; numeric axes with many values fall into 8 quantile bins."""
        distinct = sorted(set(r[axis] for r in self.rows), key=lambda s: (number(s) if self.numeric(axis) else s))
        if len(distinct) <= 12 or not self.numeric(axis):
            return [(d, [r for r in self.rows if r[axis] == d]) for d in distinct]
        v = sorted(number(r[axis]) for r in self.rows)
        edges = [v[min(len(v) - 1, (len(v) * k) // 8)] for k in range(8)] + [v[-1]]
        out = []
        for k in range(8):
            lo, hi = edges[k], edges[k + 1]
            rows = [r for r in self.rows if lo <= number(r[axis]) and (number(r[axis]) < hi or (k == 7 and number(r[axis]) <= hi))]
            if rows:
                out.append((f"[{fmt(lo)}, {fmt(hi)}{']' if k == 7 else ')'}", rows))
        return out


def rate(rows):
    """Successes, runs, rate and its Wilson interval over the rows that ran (invalid ones excluded)."""
    rows = [r for r in rows if r["status"] != "invalid"]
    s = sum(1 for r in rows if r["success"])
    lo, hi = wilson(s, len(rows))
    return s, len(rows), (s / len(rows) if rows else float("nan")), lo, hi


def draw_success(sw, plt, figures):
    fig, grid = plt.subplots(1, len(sw.axes), figsize=(4.2 * len(sw.axes), 3.6), squeeze=False)
    for ax, axis in zip(grid[0], sw.axes):
        groups = sw.groups(axis)
        labels = [g[0] for g in groups]
        stats = [rate(g[1]) for g in groups]
        x = list(range(len(groups)))
        ax.errorbar(x, [s[2] for s in stats], yerr=[[max(0.0, s[2] - s[3]) for s in stats], [max(0.0, s[4] - s[2]) for s in stats]],
                    fmt="o", capsize=3)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, rotation=45, ha="right", fontsize=7)
        ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel(axis)
        ax.set_ylabel("success rate (95 % Wilson)")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(figures / "success_by_axis.png", dpi=110)
    plt.close(fig)


def draw_map(sw, plt, np, figures, x_axis, y_axis, metric):
    xs = [g[0] for g in sw.groups(x_axis)]
    ys = [g[0] for g in sw.groups(y_axis)]
    grid = np.full((len(ys), len(xs)), np.nan)
    cells = {}
    for i, (ylab, yrows) in enumerate(sw.groups(y_axis)):
        yset = {id(r) for r in yrows}
        for j, (xlab, xrows) in enumerate(sw.groups(x_axis)):
            rows = [r for r in xrows if id(r) in yset]
            if not rows:
                continue
            if all(r["status"] == "invalid" for r in rows):
                cells[(ylab, xlab)] = (float("nan"), len(rows))
                continue
            if metric == "success":
                grid[i, j] = rate(rows)[2]
            else:
                v = [number(r[metric]) for r in rows]
                v = [x for x in v if isinstance(x, float) and math.isfinite(x)]
                grid[i, j] = sum(v) / len(v) if v else np.nan
            cells[(ylab, xlab)] = (grid[i, j], len(rows))
    fig, ax = plt.subplots(figsize=(1.0 + 0.9 * len(xs), 1.2 + 0.6 * len(ys)))
    image = ax.imshow(grid, origin="lower", cmap="RdYlGn" if metric == "success" else "viridis", aspect="auto",
                      vmin=0 if metric == "success" else None, vmax=1 if metric == "success" else None)
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels(xs, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(len(ys)))
    ax.set_yticklabels(ys, fontsize=8)
    ax.set_xlabel(x_axis)
    ax.set_ylabel(y_axis)
    for i in range(len(ys)):
        for j in range(len(xs)):
            if not np.isnan(grid[i, j]):
                ax.text(j, i, f"{grid[i, j]:.2f}", ha="center", va="center", fontsize=7)
            elif (ys[i], xs[j]) in cells:
                ax.text(j, i, "invalid", ha="center", va="center", fontsize=6, color="grey")
    fig.colorbar(image, ax=ax, label=metric)
    # On two lines and small: the map of a few cells is narrower than its one-line title.
    ax.set_title(f"{metric} over {x_axis} x {y_axis}\n(mean over the other axes)", fontsize=9)
    fig.tight_layout()
    fig.savefig(figures / "stability_map.png", dpi=110)
    plt.close(fig)
    return cells


def draw_distributions(sw, plt, figures):
    fig, grid = plt.subplots(1, 3, figsize=(13, 3.8), squeeze=False)
    settle = sorted(v for v in sw.values("settling_formation_position") if isinstance(v, float) and math.isfinite(v))
    ax = grid[0][0]
    if settle:
        ax.step(settle, [(k + 1) / len(sw.rows) for k in range(len(settle))], where="post")
    ax.set_xlabel("formation settling, worst follower (s)")
    ax.set_ylabel("fraction of all runs settled by then (ECDF)")
    ax.grid(alpha=0.3)
    for ax, column, label in ((grid[0][1], "saving_mean", "saving rate, mean over followers"),
                              (grid[0][2], "events_mean", "events per follower, mean")):
        v = [x for x in sw.values(column) if isinstance(x, float) and math.isfinite(x)]
        if v:
            ax.hist(v, bins=min(30, max(5, len(v) // 5)), color="tab:blue", alpha=0.8)
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(figures / "distributions.png", dpi=110)
    plt.close(fig)


# Fewer runs than this give a rank correlation that means nothing (four runs can show |rho| = 1
# by chance one time in twelve).
MIN_RUNS_FOR_CORRELATION = 10


def correlated_axes(sw):
    """The axes worth correlating with the metrics: numeric, not a random seed, with enough runs."""
    if len(sw.rows) < MIN_RUNS_FOR_CORRELATION:
        return []
    return [a for a in sw.axes if sw.numeric(a) and a not in sw.seed_axes]


def draw_axes_metrics(sw, plt, figures):
    axes = correlated_axes(sw)
    table_rows = []
    if not axes:
        return table_rows
    fig, grid = plt.subplots(len(sw.metrics), len(axes), figsize=(3.2 * len(axes), 2.4 * len(sw.metrics)), squeeze=False)
    for c, axis in enumerate(axes):
        x = sw.values(axis)
        for r, metric in enumerate(sw.metrics):
            y = [v if isinstance(v, float) else None for v in sw.values(metric)]
            rho, n = spearman(x, y)
            table_rows.append((axis, metric, rho, n))
            ax = grid[r][c]
            pts = [(a, b) for a, b in zip(x, y) if b is not None and math.isfinite(b)]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", ms=3, alpha=0.6)
            ax.set_title(f"rho = {fmt(rho, 2)}", fontsize=8)
            ax.tick_params(labelsize=7)
            if r == len(sw.metrics) - 1:
                ax.set_xlabel(axis, fontsize=8)
            if c == 0:
                ax.set_ylabel(metric, fontsize=7)
    fig.tight_layout()
    fig.savefig(figures / "axes_vs_metrics.png", dpi=100)
    plt.close(fig)
    return table_rows


def draw_pareto(sw, plt, figures, maximise, minimise, name):
    pts, rows = [], []
    for r in sw.rows:
        a, b = number(r[maximise]), number(r[minimise])
        if r["status"] == "finished" and isinstance(a, float) and isinstance(b, float) and math.isfinite(b):
            pts.append((a, b))
            rows.append(r)
    front = pareto_front(pts)
    fig, ax = plt.subplots(figsize=(7, 4.8))
    ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", color="grey", label="runs")
    ax.plot([pts[k][0] for k in front], [pts[k][1] for k in front], "o-", color="tab:red", label="Pareto front")
    ax.set_xlabel(maximise + " (more is better)")
    ax.set_ylabel(minimise + " (less is better)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(figures / name, dpi=110)
    plt.close(fig)
    return [rows[k] for k in front]


def worst_runs(sw, count=10):
    def badness(r):
        if r["status"] == "invalid":
            return (0, 0.0)
        if r["status"] == "diverged":
            return (1, number(r["diverged_t"]) or 0.0)
        steady = number(r["steady_formation_position"])
        return (2 if not r["success"] else 3, -(steady if isinstance(steady, float) else 0.0))
    return sorted(sw.rows, key=badness)[:count]


def write_report(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    sw = Sweep(out)
    figures = out / "figures"
    figures.mkdir(exist_ok=True)
    m = sw.manifest
    md = [f"# Sweep `{m['name']}`\n", (m.get("description") or "") + "\n",
          f"Spec `{m['spec_file']}` over base `{m['base_file']}`; {m['points']} points, sampler "
          f"{m['sampler']['kind']}" + (f", t_end {m['t_end']} s" if m.get("t_end") else "") +
          f"; shoal {m['shoal']['version']} ({m['shoal']['commit']}); fingerprint {m['fingerprint']}.\n",
          f"Success: the run finished, settled ({', '.join(sw.settled)}) inside the metrics window, and "
          f"its steady formation error is at most {fmt(sw.tolerance)} m.\n"]
    s, n, p, lo, hi = rate(sw.rows)
    status = {k: sum(1 for r in sw.rows if r["status"] == k) for k in ("finished", "diverged", "invalid")}
    md.append("## Success rate\n")
    md.append(f"**{s} of {n} runs succeed: {pct(p)} (95 % Wilson interval {pct(lo)} to {pct(hi)}).** "
              f"Status: {status['finished']} finished, {status['diverged']} diverged, {status['invalid']} invalid"
              + (" (invalid points are left out of every rate)" if status["invalid"] else "") + ".\n")
    rows = []
    for axis in sw.axes:
        for label, group in sw.groups(axis):
            gs, gn, gp, glo, ghi = rate(group)
            rows.append([axis, label, gn, gs, pct(gp), f"{pct(glo)} to {pct(ghi)}"])
    draw_success(sw, plt, figures)
    md.append(table(["axis", "value", "runs", "successes", "rate", "95 % Wilson"], rows))
    md.append("\n![success by axis](figures/success_by_axis.png)\n")

    if len(sw.axes) >= 2 and sw.report.get("map", True) is not False:
        x_axis, y_axis = (sw.report.get("map") or sw.axes[:2])[:2]
        metric = sw.report.get("map_metric", "success")
        cells = draw_map(sw, plt, np, figures, x_axis, y_axis, metric)
        md.append(f"## Stability map: {metric} over {x_axis} x {y_axis}\n")
        md.append("![stability map](figures/stability_map.png)\n")
        if metric == "success":
            def key(k):
                return tuple(number(x) if isinstance(number(x), float) else 0.0 for x in k) + k

            invalid = [k for k, v in cells.items() if math.isnan(v[0])]
            failing = [(k, v) for k, v in cells.items() if v[0] < 0.5]
            if invalid:
                md.append(f"{len(invalid)} cells hold only invalid points (grey, marked invalid).\n")
            if failing:
                md.append(f"Cells where fewer than half the runs succeed ({len(failing)} of {len(cells) - len(invalid)}):\n")
                md.append(table([y_axis, x_axis, "success", "runs"],
                                [[k[0], k[1], pct(v[0]), v[1]] for k, v in sorted(failing, key=lambda kv: key(kv[0]))]))
            else:
                md.append(f"Every one of the {len(cells)} cells succeeds in at least half its runs.\n")

    md.append("## Distributions\n")
    for column, label in (("settling_formation_position", "formation settling (s)"),
                          ("saving_mean", "saving rate (mean over followers)"), ("events_mean", "events per follower"),
                          ("steady_formation_position", "steady formation error (m)")):
        never = sum(1 for v in sw.values(column) if isinstance(v, float) and math.isinf(v))
        md.append(f"- {label}: {summary(sw.values(column))}" + (f"; never settled: {never}" if never else ""))
    draw_distributions(sw, plt, figures)
    md.append("\n![distributions](figures/distributions.png)\n")

    corr = draw_axes_metrics(sw, plt, figures)
    left_out = sorted(sw.seed_axes)
    if len(sw.rows) < MIN_RUNS_FOR_CORRELATION:
        md.append(f"No rank correlations: {len(sw.rows)} runs are too few (at least {MIN_RUNS_FOR_CORRELATION}).\n")
    elif left_out:
        md.append("Seeds are left out of the correlations (they order nothing): " + ", ".join(left_out) + ".\n")
    if corr:
        md.append("## Each axis against each metric (Spearman rank correlation)\n")
        md.append(table(["axis", "metric", "rho", "runs"], [[a, b, fmt(r, 2), k] for a, b, r, k in corr]))
        md.append("\n![axes against metrics](figures/axes_vs_metrics.png)\n")

    pareto = sw.report.get("pareto", [])
    for k, pair in enumerate(pareto if isinstance(pareto, list) else [pareto]):
        maximise, minimise = pair["maximize"], pair["minimize"]
        name = "pareto.png" if k == 0 else f"pareto-{k + 1}.png"
        front = draw_pareto(sw, plt, figures, maximise, minimise, name)
        md.append(f"## Trade-off: {maximise} against {minimise} (Pareto front)\n")
        md.append(table(["index"] + sw.axes + [maximise, minimise],
                        [[r["index"]] + [fmt(number(r[a]), 4) for a in sw.axes] +
                         [fmt(number(r[maximise]), 4), fmt(number(r[minimise]), 4)] for r in front]))
        md.append(f"\n![Pareto front](figures/{name})\n")

    md.append("## Worst runs\n")
    md.append("Each reruns alone, writing its mission and time series: the command beside it.\n\n")
    spec, out_dir = m["spec_file"], str(out)
    md.append(table(["index"] + sw.axes + ["status", "detail", "steady formation (m)", "reproduce"],
                    [[r["index"]] + [r[a] for a in sw.axes] + [r["status"], r["detail"] or "-",
                                                              fmt(number(r["steady_formation_position"]), 4),
                                                              f"`shoal sweep {spec} --out {out_dir} --only {r['index']}`"]
                     for r in worst_runs(sw)]))
    (out / "report.md").write_text("\n".join(md))


def self_test():
    lo, hi = wilson(8, 10)
    assert abs(lo - 0.4901625) < 1e-6 and abs(hi - 0.9433178) < 1e-6, (lo, hi)
    assert abs(wilson(0, 10)[0]) < 1e-12 and abs(wilson(10, 10)[1] - 1) < 1e-12
    assert abs(spearman([1, 2, 3, 4], [10, 20, 30, 40])[0] - 1) < 1e-12
    assert abs(spearman([1, 2, 3, 4], [4, 3, 2, 1])[0] + 1) < 1e-12
    assert ranks([3, 1, 3]) == [2.5, 1.0, 2.5]
    assert pareto_front([(1, 1), (2, 2), (2, 1), (0, 0.5)]) == [3, 2]

    class Fake:
        rows = [{}] * 12
        axes = ["gain", "seed", "label"]
        seed_axes = {"seed"}

        def numeric(self, axis):
            return axis != "label"
    assert correlated_axes(Fake()) == ["gain"], "a seed and a text axis are left out"
    Fake.rows = [{}] * 4
    assert correlated_axes(Fake()) == [], "four runs are too few for a correlation"
    print("sweep_report self-test: ok")


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        self_test()
    else:
        write_report(pathlib.Path(sys.argv[1]))
