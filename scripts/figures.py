#!/usr/bin/python3
"""The article's figures from a `shoal compare` report folder, drawn with matplotlib.

    /usr/bin/python3 scripts/figures.py OUT MISSIONS_DIR

Reads OUT/summary.json and OUT/runs/<id>/timeseries.csv (written by `shoal compare`), the
missions' offsets from MISSIONS_DIR, and writes OUT/figures/figNN_*.png (the list is
`figure_files()` in study/compare.cpp). Figure numbers follow the article's Section 4.
"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = ["x", "y", "z", "theta", "psi"]
COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink"]


class Run:
    """One run's time series: columns by name, and the mission it came from."""

    def __init__(self, out, missions, run_id, summary):
        path = out / "runs" / run_id / "timeseries.csv"
        self.data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
        self.t = self.data["t"]
        self.mission = json.loads((missions / summary[run_id]["file"]).read_text())
        self.followers = [f["name"] for f in self.mission["vehicles"]["followers"]]
        self.offsets = [np.array(f["offset"]) for f in self.mission["vehicles"]["followers"]]
        self.label = run_id

    def col(self, name):
        return self.data[name]

    def block(self, follower, block, axis):
        return self.col(f"{follower}_{block}_{axis}")

    def leader(self, kind, axis):
        return self.col(f"{kind}_{axis}")


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(out / "figures" / name, dpi=110)
    plt.close(fig)


def error_figure(runs, titles, out, name, quantity, axes, ylabel, window=None):
    """Rows: components; columns: runs (proposed | baseline), one line per follower."""
    fig, grid = plt.subplots(len(axes), len(runs), figsize=(6 * len(runs), 2.3 * len(axes)), squeeze=False)
    for c, (run, title) in enumerate(zip(runs, titles)):
        for r, axis in enumerate(axes):
            ax = grid[r][c]
            k = AXES.index(axis)
            for i, f in enumerate(run.followers):
                if quantity == "position":
                    e = run.block(f, "eta", axis) - run.offsets[i][k] - run.leader("p0", axis)
                else:
                    e = run.block(f, "v", axis) - run.leader("v0", axis)
                ax.plot(run.t, e, color=COLOURS[i % len(COLOURS)], lw=0.8, label=f)
            if window:
                ax.set_xlim(*window)
            ax.set_ylabel(f"{ylabel} {axis}")
            ax.grid(alpha=0.3)
            if r == 0:
                ax.set_title(title)
            if r == len(axes) - 1:
                ax.set_xlabel("t (s)")
    grid[0][0].legend(fontsize=7, ncol=len(runs[0].followers))
    save(fig, out, name)


def observers_figures(out, observers):
    comps = ["x", "theta", "psi"]
    fig, grid = plt.subplots(len(comps), 1, figsize=(9, 7), squeeze=False)
    first = observers[0][1]
    for r, axis in enumerate(comps):
        ax = grid[r][0]
        ax.plot(first.t, first.block("AUV1", "d", axis), color="black", lw=1.2, label="true d (p'' - U)")
        for (label, run), colour in zip(observers, COLOURS):
            ax.plot(run.t, run.block("AUV1", "d_hat", axis), color=colour, lw=0.8, label=label)
        ax.set_ylabel(f"AUV1 d_{axis}")
        ax.grid(alpha=0.3)
    grid[0][0].legend(fontsize=7)
    grid[-1][0].set_xlabel("t (s)")
    grid[0][0].set_title("Lumped disturbance and its estimates (earth frame)")
    save(fig, out, "fig03_disturbance_estimates.png")

    fig, grid = plt.subplots(len(comps), 1, figsize=(9, 7), squeeze=False)
    for r, axis in enumerate(comps):
        ax = grid[r][0]
        for (label, run), colour in zip(observers, COLOURS):
            err = np.abs(run.block("AUV1", "d_hat", axis) - run.block("AUV1", "d", axis))
            ax.semilogy(run.t, np.maximum(err, 1e-6), color=colour, lw=0.8, label=label)
        ax.axhline(0.02, color="grey", ls="--", lw=0.8, label="tolerance 0.02")
        ax.set_ylabel(f"|d^ - d| {axis}")
        ax.grid(alpha=0.3)
    grid[0][0].legend(fontsize=7)
    grid[-1][0].set_xlabel("t (s)")
    grid[0][0].set_title("Disturbance estimation errors, AUV1")
    save(fig, out, "fig04_estimation_errors.png")


def leader_estimate_figures(out, run):
    for kind, est, name, unit in (("p0", "p_hat", "fig05_leader_position_estimate.png", "m"),
                                  ("v0", "v_hat", "fig06_leader_velocity_estimate.png", "m/s")):
        fig, grid = plt.subplots(3, 1, figsize=(9, 6.5), squeeze=False)
        for r, axis in enumerate(["x", "y", "z"]):
            ax = grid[r][0]
            ax.plot(run.t, run.leader(kind, axis), color="black", lw=1.2, label=f"leader {kind}")
            for i, f in enumerate(run.followers):
                ax.plot(run.t, run.block(f, est, axis), color=COLOURS[i % len(COLOURS)], lw=0.7, label=f"{f} {est}")
            ax.set_ylabel(f"{axis} ({unit})")
            ax.grid(alpha=0.3)
        grid[0][0].legend(fontsize=7, ncol=3)
        grid[0][0].set_title(f"FxTSO: leader {kind} and the followers' estimates ({run.label})")
        grid[-1][0].set_xlabel("t (s)")
        save(fig, out, name)


def trajectories(out, runs, titles):
    fig = plt.figure(figsize=(12, 5.5))
    for c, (run, title) in enumerate(zip(runs, titles)):
        ax = fig.add_subplot(1, len(runs), c + 1, projection="3d")
        ax.plot(run.leader("p0", "x"), run.leader("p0", "y"), run.leader("p0", "z"), color="black", lw=1.5,
                label="leader")
        ax.scatter([run.leader("p0", "x")[-1]], [run.leader("p0", "y")[-1]], [run.leader("p0", "z")[-1]],
                   marker="*", s=120, color="black")
        for i, f in enumerate(run.followers):
            x, y, z = (run.block(f, "eta", a) for a in ("x", "y", "z"))
            ax.plot(x, y, z, color=COLOURS[i % len(COLOURS)], lw=0.9, label=f)
            ax.scatter([x[-1]], [y[-1]], [z[-1]], marker="s", s=25, color=COLOURS[i % len(COLOURS)])
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m, down)")
        ax.invert_zaxis()
        ax.set_title(title)
        if c == 0:
            ax.legend(fontsize=7)
    save(fig, out, "fig07_trajectories.png")


def control_inputs(out, run):
    fig, grid = plt.subplots(2, 1, figsize=(10, 6), squeeze=False)
    window = run.t <= 120.0
    for r, axes in enumerate((["x", "y", "z"], ["theta", "psi"])):
        ax = grid[r][0]
        for k, axis in enumerate(axes):
            colour = COLOURS[k]
            ax.plot(run.t[window], run.block("AUV1", "U", axis)[window], color=colour, lw=0.5, alpha=0.5)
            ax.step(run.t[window], run.block("AUV1", "U_event", axis)[window], where="post", color=colour, lw=1.0,
                    label=f"U_{axis} at events")
        ax.set_ylabel("m/s^2" if r == 0 else "rad/s^2")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    grid[0][0].set_title("AUV1 acceleration command: applied (thin) and at its events (staircase), first 120 s")
    grid[-1][0].set_xlabel("t (s)")
    save(fig, out, "fig12_control_inputs.png")


def inter_event_intervals(out, run):
    fig, ax = plt.subplots(figsize=(10, 4.5))
    for i, f in enumerate(run.followers):
        times = run.t[run.col(f"{f}_event") > 0]
        if len(times) > 1:
            ax.plot(times[1:], np.diff(times), ".", ms=3, color=COLOURS[i % len(COLOURS)], label=f)
    ax.set_xlabel("event time (s)")
    ax.set_ylabel("interval since previous event (s)")
    ax.set_title(f"Inter-event intervals ({run.label})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=5)
    save(fig, out, "fig13_inter_event_intervals.png")


def tradeoff(out, summary):
    fig, ax = plt.subplots(figsize=(8, 5))
    ids = [("sweep/paper-kappa5-0.05", "kappa5 0.05"), ("sweep/paper-kappa5-0.1", "kappa5 0.1"),
           ("paper", "kappa5 0.2 (paper)"), ("sweep/paper-kappa5-0.4", "kappa5 0.4"),
           ("sweep/paper-kappa5-0.8", "kappa5 0.8"), ("variants/paper-time-triggered", "time-triggered")]
    for (run_id, label), colour in zip(ids, COLOURS):
        if run_id not in summary or summary[run_id]["status"] != "finished":
            continue
        fs = summary[run_id]["followers"]
        ax.scatter([f["events"] for f in fs], [f["rmse_e1_z"] for f in fs], color=colour, label=label)
    ax.set_xlabel("events per follower (800 s)")
    ax.set_ylabel("RMSE of e1_z (m)")
    ax.set_title("Trade-off between RMSE and event count (cf. article Fig. 14)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, "fig14_tradeoff.png")


def topology(out, run, name, title):
    """The communication graph: an arrow j -> i where follower i hears j (a_ij > 0), 0 = leader."""
    adjacency = run.mission["topology"]["adjacency"]
    leader = run.mission["topology"]["leader"]
    n = len(run.followers)
    angles = np.pi / 2 - 2 * np.pi * (np.arange(n) + 0.5) / n
    pos = {i + 1: (np.cos(a), np.sin(a) - 0.3) for i, a in enumerate(angles)}
    pos[0] = (0.0, 1.45)
    fig, ax = plt.subplots(figsize=(5, 5))

    def arrow(j, i, colour):
        (x0, y0), (x1, y1) = pos[j], pos[i]
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                    arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.2, shrinkA=14, shrinkB=14,
                                    connectionstyle="arc3,rad=0.12"))

    for i in range(n):
        if leader[i] > 0:
            arrow(0, i + 1, "black")
        for j in range(n):
            if adjacency[i][j] > 0:
                arrow(j + 1, i + 1, "tab:blue")
    for k, (x, y) in pos.items():
        label = "L" if k == 0 else str(k)
        ax.scatter([x], [y], s=600, color="black" if k == 0 else COLOURS[(k - 1) % len(COLOURS)], zorder=3)
        ax.text(x, y, label, color="white", ha="center", va="center", fontsize=11, zorder=4)
    ax.set_title(title)
    ax.set_aspect("equal")
    ax.axis("off")
    save(fig, out, name)


def main():
    out = pathlib.Path(sys.argv[1])
    missions = pathlib.Path(sys.argv[2])
    (out / "figures").mkdir(parents=True, exist_ok=True)
    summary = json.loads((out / "summary.json").read_text())

    def run(run_id):
        return Run(out, missions, run_id, summary)

    paper, fsmc = run("paper"), run("variants/paper-fsmc")
    observers_figures(out, [("FxTDO", paper), ("DO", run("variants/paper-do")), ("ESO", run("variants/paper-eso"))])
    leader_estimate_figures(out, paper)
    trajectories(out, [paper, fsmc], ["proposed (paper)", "FSMC"])
    pair, titles = [paper, fsmc], ["proposed (paper)", "FSMC"]
    error_figure(pair, titles, out, "fig08_position_errors.png", "position", ["x", "y", "z"], "p - o - p0", (0, 150))
    error_figure(pair, titles, out, "fig09_angle_errors.png", "position", ["theta", "psi"], "p - p0", (0, 150))
    error_figure(pair, titles, out, "fig10_velocity_errors.png", "velocity", ["x", "y", "z"], "v - v0", (0, 150))
    error_figure(pair, titles, out, "fig11_angular_velocity_errors.png", "velocity", ["theta", "psi"], "v - v0",
                 (0, 150))
    topology(out, paper, "fig02_topology_a.png", "Topology A (arrow j -> i: i hears j)")
    control_inputs(out, paper)
    inter_event_intervals(out, paper)
    tradeoff(out, summary)
    b = [run("paper-topology-b-noise"), run("variants/paper-fxetc-topology-b-noise")]
    topology(out, b[0], "fig15_topology_b.png", "Topology B (arrow j -> i: i hears j)")
    titles = ["proposed, topology B + noise", "FxETC, topology B + noise"]
    error_figure(b, titles, out, "fig16_position_errors_b_noise.png", "position", ["x", "y", "z"], "p - o - p0")
    error_figure(b, titles, out, "fig17_angle_errors_b_noise.png", "position", ["theta", "psi"], "p - p0")
    error_figure(b, titles, out, "fig18_velocity_errors_b_noise.png", "velocity", ["x", "y", "z"], "v - v0")
    error_figure(b, titles, out, "fig19_angular_velocity_errors_b_noise.png", "velocity", ["theta", "psi"], "v - v0")


if __name__ == "__main__":
    main()
