#!/usr/bin/env python3
"""Plot and table of speed against error for whole images (docs/image-accuracy.md).

    python3 docs/scripts/image_error_plot.py docs/data/image-speed-error.json docs/images/image-speed-error.png

Needs matplotlib. Prints the Markdown table on stdout.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

data = json.load(open(sys.argv[1]))
variants = list(dict.fromkeys(r["variant"] for r in data["rows"]))
fig, ax = plt.subplots(figsize=(7, 4.2), dpi=110)
for v in variants:
    rows = [r for r in data["rows"] if r["variant"] == v]
    ax.plot([r["seconds"] for r in rows], [r["flip_mean"] for r in rows], "o-", label=v)
    for r in rows:
        ax.annotate(str(r["samples_per_pixel"]), (r["seconds"], r["flip_mean"]),
                    textcoords="offset points", xytext=(4, 3), fontsize=7)
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("wall time per frame, prepare + render [s]")
ax.set_ylabel("mean FLIP against the reference")
ref = data["reference"]
ax.set_title(f"{data['scene']}, {data['width']}×{data['height']}; reference {ref['variant']}, "
             f"{ref['samples_per_pixel']} spp\n(labels: samples per pixel)", fontsize=9)
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2])

print("| model | samples/pixel | time [s] | FLIP mean | ΔE2000 mean | ΔE2000 p95 |")
print("|---|---|---|---|---|---|")
for r in data["rows"]:
    print(f"| {r['variant']} | {r['samples_per_pixel']} | {r['seconds']:.2f} | {r['flip_mean']:.4f} | "
          f"{r['de2000_mean']:.3f} | {r['de2000_p95']:.2f} |")
