#!/usr/bin/env python3
"""Whole-run wall time of example models with each linear solver (best of N runs).

Usage: /usr/bin/python3 scripts/compare_linear_solvers.py [--solvers a,b] [--runs N] MODEL...
Each model is copied with solver.linear_solver set, run by build/sectio with
OMP_NUM_THREADS=1, and the status and Newton iterations of its result.json are printed
beside the time (BENCHMARKS.md, "Default linear solver").
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import yaml

ap = argparse.ArgumentParser()
ap.add_argument("models", nargs="+")
ap.add_argument("--solvers", default="sparse_lu,umfpack")
ap.add_argument("--runs", type=int, default=3)
ap.add_argument("--sectio", default=os.path.join(os.path.dirname(__file__), "..", "build", "sectio"))
a = ap.parse_args()
env = dict(os.environ, OMP_NUM_THREADS="1")
with tempfile.TemporaryDirectory() as tmp:
    for model in a.models:
        d = yaml.safe_load(open(model))
        row = [os.path.basename(model)]
        for s in a.solvers.split(","):
            d.setdefault("solver", {})["linear_solver"] = s
            f, out = os.path.join(tmp, f"{s}.yaml"), os.path.join(tmp, s)
            with open(f, "w") as fh:
                yaml.safe_dump(d, fh)
            best = float("inf")
            for _ in range(a.runs):
                t = time.monotonic()
                subprocess.run([a.sectio, "run", f, "--out", out, "-q"], capture_output=True, env=env)
                best = min(best, time.monotonic() - t)
            with open(os.path.join(out, "result.json")) as fh:
                r = json.load(fh)
            row += [s, f"{best:.2f} s", r["status"], sum(x["iterations"] for x in r["steps"])]
        print(*row)
