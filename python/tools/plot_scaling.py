#!/usr/bin/python3
"""Log-log plot of the cost per Newton iteration against network size (issue 5).

plot_scaling.py RESULTS.json OUT.png [--x dofs|elements|fibres] [--threads 1]

RESULTS.json is the array written by scripts/bench-network-scale.sh (one object per run of
bench/network_scale: dofs, elements, element_pairs, t_pair_search, t_residual, t_tangent,
t_to_sparse, solvers.<name>.t_factorize / t_solve, t_newton_iteration, rss_peak_mib, threads).
Plots each time against the size for one thread count (solid) and, dashed, for the others,
fits the log-log slope (least squares over all sizes) of every series, draws peak RSS on a
second panel, and prints a Markdown table of the slopes and the speed-ups from 1 to 2
threads. Needs only numpy and matplotlib (Agg backend, no display).
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# (label, function of a run -> seconds or None)
# Key prefix: "t_" wall time, "cpu_" CPU time of the process (--metric).
P = {"k": "t_"}
SERIES = [
    ("pair search (boxes + grid)",
     lambda r: _sum(r.get(P["k"] + "boxes"), r.get(P["k"] + "pair_search"))),
    ("assembly, residual", lambda r: r.get(P["k"] + "residual")),
    ("assembly, residual + tangent + sparse matrix",
     lambda r: _sum(r.get(P["k"] + "tangent"), r.get(P["k"] + "to_sparse"))),
    ("linear solve (factorize + solve)", lambda r: _solver(r, P["solver"])),
    ("one Newton iteration", lambda r: r.get(P["k"] + "newton_iteration")),
]


def _sum(*v):
    return None if any(x is None for x in v) else sum(v)


def _solver(r, name=None):
    s = r.get("solvers") or {}
    for n, v in s.items():
        if name and n != name:
            continue
        f, q = P["k"] + "factorize", P["k"] + "solve"
        if f in v and q in v:
            return v[f] + v[q]
    return None


def slope(x, y):
    pts = [(math.log(a), math.log(b)) for a, b in zip(x, y) if a and b and b > 0]
    if len(pts) < 2:
        return None
    lx, ly = np.array(pts).T
    return float(np.polyfit(lx, ly, 1)[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("results")
    ap.add_argument("out")
    ap.add_argument("--x", default="dofs", choices=["dofs", "elements", "fibres"])
    ap.add_argument("--threads", type=int, default=1, help="thread count drawn solid")
    ap.add_argument("--solver", default="sparse_lu", help="linear solver of the solve series")
    ap.add_argument("--metric", default="cpu", choices=["cpu", "wall"],
                    help="plot and fit CPU time (default: the machine is shared) or wall time")
    a = ap.parse_args()
    P["k"] = "cpu_" if a.metric == "cpu" else "t_"
    P["solver"] = a.solver
    try:
        with open(a.results) as f:
            runs = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_scaling: error: {a.results}: {e}", file=sys.stderr)
        sys.exit(2)
    if not runs:
        print(f"plot_scaling: error: {a.results}: no runs", file=sys.stderr)
        sys.exit(2)
    threads = sorted({int(r["threads"]) for r in runs})
    fig, (ax, am) = plt.subplots(1, 2, figsize=(12, 5.2), gridspec_kw={"width_ratios": [2, 1]})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    table = []
    for i, (label, get) in enumerate(SERIES):
        for t in threads:
            rs = sorted((r for r in runs if int(r["threads"]) == t), key=lambda r: r[a.x])
            pts = [(r[a.x], get(r)) for r in rs if get(r) is not None]
            if not pts:
                continue
            x, y = zip(*pts)
            s = slope(x, y)
            solid = t == a.threads
            name = f"{label}, {t} thr" + (f" (slope {s:.2f})" if s is not None else "")
            ax.loglog(x, y, "o-" if solid else "s--", color=colors[i % len(colors)],
                      alpha=1.0 if solid else 0.55, label=name, ms=5)
            table.append((label, t, s, pts))
    # Reference slope 1 through the first residual point.
    r1 = sorted((r for r in runs if int(r["threads"]) == a.threads), key=lambda r: r[a.x])
    if r1 and r1[0].get(P["k"] + "residual"):
        x0, y0 = r1[0][a.x], r1[0][P["k"] + "residual"]
        xs = np.array([x0, r1[-1][a.x]])
        ax.loglog(xs, y0 * xs / x0, ":", color="gray", label="slope 1")
    ax.set_xlabel(a.x)
    ax.set_ylabel(("CPU" if a.metric == "cpu" else "wall") + " time per call [s]")
    ax.set_title("Cost per Newton iteration (medians)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    for j, t in enumerate(threads):
        rs = sorted((r for r in runs if int(r["threads"]) == t), key=lambda r: r[a.x])
        x = [r[a.x] for r in rs]
        y = [r["rss_peak_mib"] for r in rs]
        s = slope(x, y)
        am.loglog(x, y, "o-", color=colors[j], label=f"{t} thr (slope {s:.2f})" if s else f"{t} thr")
    am.set_xlabel(a.x)
    am.set_ylabel("peak RSS [MiB]")
    am.set_title("Peak memory per process")
    am.grid(True, which="both", alpha=0.3)
    am.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")
    xs = sorted({x for _, _, _, pts in table for x, _ in pts})
    print("\n| series | threads | slope | " + " | ".join(f"{a.x} = {int(x)}" for x in xs) + " |")
    print("|---|---:|---:|" + "---:|" * len(xs))
    for label, t, s, pts in table:
        sl = f"{s:.2f}" if s is not None else "-"
        d = dict(pts)
        print(f"| {label} | {t} | {sl} | " +
              " | ".join(f"{d[x]:.3g} s" if x in d else "-" for x in xs) + " |")
    if 1 in threads and 2 in threads:
        P["k"] = "t_"  # speed-up: wall time
        print("\nspeed-up 1 -> 2 threads (wall t1 / t2):")
        one = {r[a.x]: r for r in runs if int(r["threads"]) == 1}
        two = {r[a.x]: r for r in runs if int(r["threads"]) == 2}
        for label, get in SERIES:
            cells = []
            for x in sorted(one):
                if x in two and get(one[x]) and get(two[x]):
                    cells.append(f"{a.x}={int(x)}: {get(one[x]) / get(two[x]):.2f}")
            if cells:
                print(f"  {label}: " + ", ".join(cells))


if __name__ == "__main__":
    main()
