#!/usr/bin/env python3
"""Writes the shipped mission variants from missions/paper.json and
missions/paper-topology-b-noise.json, each differing from its base only in the fields named
here, so that every comparison of the article's Section 4 is a file anyone can rerun.

    python3 scripts/make-variants.py      # rewrites missions/variants/*.json, ablation/, sweep/
"""
import copy
import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
MISSIONS = ROOT / "missions"


def load(name):
    return json.loads((MISSIONS / name).read_text())


def setpath(mission, dotted, value):
    node = mission
    *parents, leaf = dotted.split(".")
    for key in parents:
        node = node[key]
    assert leaf in node, dotted
    node[leaf] = value


def write(folder, name, base, changes, description):
    m = copy.deepcopy(base)
    for dotted, value in changes.items():
        setpath(m, dotted, value)
    m["name"] = name
    m["description"] = description
    out = MISSIONS / folder / f"{name}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(m, indent=2) + "\n")


paper = load("paper.json")
b_noise = load("paper-topology-b-noise.json")

# The article's comparisons (Section 4), on the practical configuration.
variants = {
    "paper-do": ({"observers.disturbance": "do"}, "The practical mission with the linear disturbance observer (DO) instead of the FxTDO (Figs. 3-4)."),
    "paper-eso": ({"observers.disturbance": "eso"}, "The practical mission with the linear extended state observer (ESO) instead of the FxTDO (Figs. 3-4)."),
    "paper-fsmc": ({"controller.law": "fsmc"}, "The practical mission under the finite-time SMC (FSMC) baseline (Figs. 7-11 b)."),
    "paper-time-triggered": ({"trigger.mode": "time"}, "The practical mission with the trigger off: every sample is an event (Table 3, 'without')."),
    "paper-no-predict": ({"channel.compensation": "none"}, "The practical mission without delay compensation (none instead of predict)."),
}
for name, (changes, text) in variants.items():
    write("variants", name, paper, changes, text)
write("variants", "paper-fxetc-topology-b-noise", b_noise, {"controller.law": "fxetc"},
      "Topology B with measurement noise under the FxETC baseline (static trigger threshold), beside the proposed controller (Table 4, Figs. 16-19 b).")

# Ablation: each section 9 switch turned back to the article's value, one at a time.
literal = load("paper-literal.json")
switches = {
    "holds-control": "trigger.holds",
    "coupling-paper": "controller.coupling",
    "compensation-none": "channel.compensation",
    "no-power-cap": "controller.power_cap",
    "initial-zero": "observers.initial_estimate",
    "k3-13": "fxtdo.k3",
    "gamma-1": "consensus.neighbour_weight",
    "no-input-filter": "fxtdo.input_filter_tau",
    "no-average": "sampling.average",
}


def literal_value(dotted):
    node = literal
    for key in dotted.split("."):
        node = node[key]
    return node


for suffix, dotted in switches.items():
    write("ablation", f"paper-{suffix}", paper, {dotted: literal_value(dotted)},
          f"Ablation: the practical mission with {dotted} turned back to the article's value.")
# The last three switches exist for the robustness test: show topology B with noise without each.
for suffix in ("gamma-1", "no-input-filter", "no-average"):
    dotted = switches[suffix]
    write("ablation", f"b-noise-{suffix}", b_noise, {dotted: literal_value(dotted)},
          f"Ablation: topology B with noise, with {dotted} turned back to the article's value.")

# The observer comparison's dependence on the linear observers' bandwidth.
for obs, bandwidths in (("do", (5, 10, 20)), ("eso", (10, 20))):
    for bw in bandwidths:
        write("sweep", f"paper-{obs}-bandwidth-{bw}", paper, {"observers.disturbance": obs, f"{obs}.bandwidth": float(bw)},
              f"The practical mission with the {obs.upper()} at {bw} rad/s instead of the FxTDO.")

# Figure 14's trade-off, widened: the trigger's constant threshold kappa5 swept.
for kappa5 in (0.05, 0.1, 0.4, 0.8):
    write("sweep", f"paper-kappa5-{kappa5:g}", paper, {"trigger.kappa5": kappa5},
          f"The practical mission with trigger.kappa5 = {kappa5:g} (event count against accuracy, Fig. 14).")
