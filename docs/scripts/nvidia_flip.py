#!/usr/bin/env python3
"""Mean FLIP of the documented pair in tests/fixtures/flip-pair/, by NVIDIA's own
implementation (the `flip-evaluator` package, FLIP v1.7, C++ core), for tests/diff.rs.

    python3 -m venv /tmp/flip && /tmp/flip/bin/pip install flip-evaluator==1.7 numpy   # it needs numpy, undeclared
    /tmp/flip/bin/python docs/scripts/nvidia_flip.py tests/fixtures/flip-pair > tests/fixtures/flip-pair/nvidia-flip.json
    /tmp/flip/bin/python docs/scripts/nvidia_flip.py tests/fixtures/flip-pair --check

With --check it recomputes and exits 1 if the committed numbers differ (CI runs this).
"""
import json
import sys
from importlib.metadata import version

import flip_evaluator as flip

folder = sys.argv[1]
results = {"implementation": f"flip-evaluator {version('flip-evaluator')} (NVIDIA)"}
for kind, ext in (("LDR", "png"), ("HDR", "exr")):
    _, mean, parameters = flip.evaluate(f"{folder}/reference.{ext}", f"{folder}/test.{ext}", kind)
    results[f"{kind.lower()}_mean"] = float(mean)
    if kind == "HDR":
        results["hdr_parameters"] = {k: (float(v) if isinstance(v, float) else v) for k, v in parameters.items()}

if "--check" in sys.argv:
    committed = json.load(open(f"{folder}/nvidia-flip.json"))
    bad = [k for k in ("ldr_mean", "hdr_mean") if abs(committed[k] - results[k]) > 1e-7 * max(1.0, abs(results[k]))]
    if bad:
        print(f"nvidia-flip.json is stale for {bad}: now {results}", file=sys.stderr)
        sys.exit(1)
    print(f"NVIDIA FLIP matches the committed numbers: LDR {results['ldr_mean']:.7f}, HDR {results['hdr_mean']:.7f}")
else:
    print(json.dumps(results, indent=2))
