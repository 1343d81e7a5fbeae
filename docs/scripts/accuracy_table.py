#!/usr/bin/env python3
"""Markdown table of `aquatint validate --json` for docs/accuracy.md.

    python3 docs/scripts/accuracy_table.py docs/data/validate.json
"""
import json
import sys

data = json.load(open(sys.argv[1]))
models = [m["model"] for m in data["cases"][0]["models"]]
print("| group | case | X | R_b | MC r_rs(0⁻) sr⁻¹ | MC σ | " + " | ".join(f"{m} error" for m in models) + " |")
print("|---|---|---|---|---|---|" + "---|" * len(models))
for c in data["cases"]:
    ref = c["reference"]
    cells = []
    for m in c["models"]:
        flag = "" if m["passed"] else " **fail**"
        cells.append(f"{100 * m['relative_error']:+.1f} %{flag}")
    print(f"| {c['group']} | {c['name']} | {c['backscatter_albedo_x']:.4f} | {c['bottom_albedo']:g} | {ref['r_rs']:.4e} | {100 * ref['standard_error'] / ref['r_rs']:.2f} % | " + " | ".join(cells) + " |")
