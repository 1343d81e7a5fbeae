#!/usr/bin/env python3
"""Per-group summary of `aquatint validate --json` for docs/accuracy.md.

    python3 docs/scripts/accuracy_summary.py docs/data/validate.json
"""
import json
import statistics
import sys

data = json.load(open(sys.argv[1]))
cases = data["cases"]
models = [m["model"] for m in cases[0]["models"]]
groups = list(dict.fromkeys(c["group"] for c in cases))
print("| model | " + " | ".join(f"{g} ({sum(c['group'] == g for c in cases)})" for g in groups) + " | all: median | within 3 % | ns |")
print("|---|" + "---|" * (len(groups) + 3))
for name in models:
    cells = []
    everything = []
    for g in groups:
        errors = [abs(m["relative_error"]) * 100 for c in cases if c["group"] == g for m in c["models"] if m["model"] == name]
        everything += errors
        cells.append(f"worst {max(errors):.1f} %")
    ns = statistics.median(m["nanoseconds"] for c in cases for m in c["models"] if m["model"] == name)
    within = sum(e <= 3.0 for e in everything)
    print(f"| `{name}` | " + " | ".join(cells) + f" | {statistics.median(everything):.2f} % | {within} / {len(everything)} | {ns:.0f} |")
mc = [c["reference"] for c in cases]
print()
print(f"Monte Carlo: {mc[0]['photons']:.0e} photons per case, median σ "
      f"{statistics.median(100 * r['standard_error'] / r['r_rs'] for r in mc):.2f} %, median "
      f"{statistics.median(r['seconds'] for r in mc):.2f} s per case, {sum(r['seconds'] for r in mc):.0f} s in all")
