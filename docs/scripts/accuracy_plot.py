#!/usr/bin/env python3
"""Speed against error of the water models (docs/accuracy.md).

Reads the JSON of `aquatint validate --json` and plots, for each fast model, the time per
evaluation against its error relative to the Monte Carlo reference (median and worst over the
table), and for the reference itself its time per case against its own standard error.

    cargo run --release -- validate --json > docs/data/validate.json
    for n in 10000 100000 1000000; do
        cargo run --release -- validate --quick --photons $n --json > docs/data/validate-quick-$n.json
    done
    python3 docs/scripts/accuracy_plot.py docs/data/validate.json docs/images/accuracy.png docs/data/validate-quick-*.json

The extra files add the Monte Carlo reference at other photon counts (its time per case
against its median standard error).

Needs matplotlib (pip install matplotlib).
"""
import json
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(source, target, extra):
    data = json.load(open(source))
    cases = data["cases"]
    models = [m["model"] for m in cases[0]["models"]]
    fig, ax = plt.subplots(figsize=(7.5, 4.8), dpi=120)
    colours = {"qss-ms": "tab:blue", "qss": "tab:orange", "qss-effective-sun": "tab:green", "paper": "tab:red"}
    for name in models:
        rows = [next(m for m in c["models"] if m["model"] == name) for c in cases]
        errors = [abs(r["relative_error"]) * 100 for r in rows]
        time = statistics.median(r["nanoseconds"] for r in rows)
        median, worst = statistics.median(errors), max(errors)
        colour = colours.get(name, "black")
        ax.errorbar([time], [median], yerr=[[0], [worst - median]], fmt="o", color=colour, capsize=4, label=f"{name}: median {median:.1f} %, worst {worst:.0f} %")
    points = []
    # One curve over one set of cases: the extra (quick-table) runs if given, else the main one.
    runs = [json.load(open(path))["cases"] for path in extra] or [cases]
    for run in runs:
        mc_time = statistics.median(c["reference"]["seconds"] * 1e9 for c in run)
        mc_error = statistics.median(100 * c["reference"]["standard_error"] / c["reference"]["r_rs"] for c in run)
        points.append((run[0]["reference"]["photons"], mc_time, mc_error))
    points.sort()
    ax.plot([p[1] for p in points], [p[2] for p in points], "s-", color="black",
            label="Monte Carlo, quick table (σ at " + ", ".join(f"{p[0]:.0e}" for p in points) + " photons)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per evaluation, one channel [ns]  (Monte Carlo: per case)")
    ax.set_ylabel("|error| against Monte Carlo [%]  (bar: up to the worst case)")
    ax.set_title(f"Water models over the validation table ({len(cases)} cases)")
    ax.axhline(3, color="grey", linestyle="--", linewidth=0.8)
    ax.text(ax.get_xlim()[0] * 1.1 if ax.get_xlim()[0] > 0 else 100, 3.2, "3 %", color="grey")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper right")
    fig.tight_layout()
    fig.savefig(target)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
