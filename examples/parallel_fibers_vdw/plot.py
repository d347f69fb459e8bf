#!/usr/bin/python3
"""Plot of examples/parallel_fibers_vdw: interaction energy per unit length of two parallel
fibres (vdW, R1 = R2 = R) against the surface gap, and its local slope.

Reads gap_sweep.csv and curves.csv from this folder (written by
  SECTIO_PARALLEL_FIBERS_TABLE=examples/parallel_fibers_vdw \\
      build/tests/sectio_tests_examples --gtest_filter=ParallelFibersVdw.Table)
and writes parallel_fibers_vdw.png next to them.

    /usr/bin/python3 examples/parallel_fibers_vdw/plot.py
"""
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
A = math.pi**2  # Hamaker constant for C6 = rho1 = rho2 = 1: V/L is shown in units of A/R


def read(name):
    with open(os.path.join(HERE, name), newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [r[k] for r in rows] for k in rows[0]}


def floats(col):
    return [float(v) for v in col]


curves = read("curves.csv")
sweep = read("gap_sweep.csv")
g = floats(curves["g_over_R"])
gs = floats(sweep["g_over_R"])

fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
ax.loglog(g, [-v / A for v in floats(curves["exact"])], "k-", lw=2,
          label="exact cylinder-cylinder (series)")
ax.loglog(g, [-v / A for v in floats(curves["derjaguin"])], "b--",
          label=r"Derjaguin $\frac{A}{12\sqrt{2}}\sqrt{R_{eff}}\,g^{-3/2}$")
ax.loglog(g, [-v / A for v in floats(curves["far_field"])], "g:", lw=2,
          label=r"far field $\frac{3\pi}{8}A R_1^2R_2^2 d^{-5}$")
ax.loglog(g, [-v / A for v in floats(curves["small_gap"])], "r-",
          label="small_gap closed form, integrated")
ax.loglog(gs, [-v / A for v in floats(sweep["molecular"])], "ko", mfc="none", ms=7,
          label="molecular SSIP (quadrature), integrated")
ax.loglog(gs, [-v / A for v in floats(sweep["small_gap"])], "rs", mfc="none", ms=5)
ax.set_xlabel("gap g / R")
ax.set_ylabel(r"$-V/L$  [A / R]")
ax.set_ylim(1e-8, 1e4)
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8, loc="lower left")
ax.set_title("Two parallel fibres, van der Waals, $R_1 = R_2 = R$")

bx.semilogx(g, floats(curves["exact_slope"]), "k-", lw=2, label="exact")
bx.semilogx(g, floats(curves["small_gap_slope"]), "r-", label="small_gap closed form, integrated")
for y, text in ((-1.5, "-3/2"), (-2.0, "-2"), (-5.0, "-5")):
    bx.axhline(y, color="grey", lw=0.8, ls="--")
    bx.text(g[0], y + 0.08, text, color="grey", fontsize=9)
# molecular slopes between neighbouring sweep points (geometric midpoints)
mv = floats(sweep["molecular"])
mid = [math.sqrt(gs[i] * gs[i + 1]) for i in range(len(gs) - 1)]
ms = [math.log(mv[i + 1] / mv[i]) / math.log(gs[i + 1] / gs[i]) for i in range(len(gs) - 1)]
bx.semilogx(mid, ms, "ko", mfc="none", ms=7, label="molecular SSIP (between sweep points)")
bx.set_xlabel("gap g / R")
bx.set_ylabel(r"local slope $d\,\ln V / d\,\ln g$")
bx.set_ylim(-5.5, -1.0)
bx.grid(True, which="both", alpha=0.3)
bx.legend(fontsize=8, loc="lower left")
bx.set_title("Local power of the gap")

fig.tight_layout()
out = os.path.join(HERE, "parallel_fibers_vdw.png")
fig.savefig(out, dpi=110)
print(out)
