#!/usr/bin/python3
"""PNG plots of a sectio run: sectio_plot.py RESULT_DIR [--out DIR] [--node beam:index]

Reads RESULT_DIR/result.json (layout: docs/model-file.md, "Results") and, for the
load-displacement curve, the nodes parts of RESULT_DIR/sectio.pvd (one per written step).
Writes into --out (default RESULT_DIR/plots):
  load_displacement.png  load factor vs displacement of one node (components and norm)
  load_displacement.csv  the same numbers: load_factor, ux, uy, uz, norm
  convergence.png        Newton residual norm vs iteration, one line per load step (log)
  energy.png             energy per step (every numeric step key with "energy" in its name)
and prints the observed convergence order of each step's last iterations.
--render FIELD additionally renders the deformed beams with sectio_render.py (same folder).
Needs only numpy and matplotlib (Agg backend, no display); VTK only for --render.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fail(msg):
    print(f"sectio plot: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_vtu_point_arrays(path):
    """Point coordinates and point data of an ASCII XML UnstructuredGrid (as sectio writes)."""
    root = ET.parse(path).getroot()
    piece = root.find("./UnstructuredGrid/Piece")
    out = {}

    def values(da):
        v = np.array((da.text or "").split(), dtype=float)
        nc = int(da.get("NumberOfComponents", "1"))
        return v.reshape(-1, nc) if nc > 1 else v

    for da in piece.findall("./PointData/DataArray"):
        out[da.get("Name")] = values(da)
    out["Points"] = values(piece.find("./Points/DataArray"))
    return out


def pvd_steps(result_dir, part_name):
    """[(timestep, file)] of one part of sectio.pvd, sorted by load factor."""
    pvd = os.path.join(result_dir, "sectio.pvd")
    if not os.path.isfile(pvd):
        return []
    sets = ET.parse(pvd).getroot().findall("./Collection/DataSet")
    rows = [(float(d.get("timestep")), os.path.join(result_dir, d.get("file")))
            for d in sets if d.get("name") == part_name]
    return sorted(rows)


def parse_node(spec, beams):
    """'beam:index' (name or number, index may be negative) -> (beam number, node index)."""
    if spec is None:
        return 0, len(beams[0]["nodes"]) - 1
    name, _, idx = spec.rpartition(":")
    if not name:
        fail(f"--node '{spec}': expected beam:index")
    names = [b["name"] for b in beams]
    if name in names:
        b = names.index(name)
    elif name.isdigit() and int(name) < len(beams):
        b = int(name)
    else:
        fail(f"--node '{spec}': no beam '{name}' (beams: {', '.join(names)})")
    n = len(beams[b]["nodes"])
    i = int(idx)
    if i < 0:
        i += n
    if not 0 <= i < n:
        fail(f"--node '{spec}': beam '{names[b]}' has nodes 0..{n - 1}")
    return b, i


def load_displacement(result_dir, res, beam, node):
    """Load factors and displacements of (beam, node), from the VTU series if present."""
    lam, disp = [0.0], [np.zeros(3)]
    for t, f in pvd_steps(result_dir, "nodes"):
        a = read_vtu_point_arrays(f)
        sel = np.nonzero((a["beam"] == beam) & (a["node"] == node))[0]
        if len(sel) == 1:
            lam.append(t)
            disp.append(a["displacement"][sel[0]])
    if len(lam) == 1 and res["steps"]:  # no VTU: only the final state is known
        lam.append(res["steps"][-1]["load_factor"])
        disp.append(np.array(res["final_state"][beam]["nodes"][node]["displacement"]))
    return np.array(lam), np.array(disp)


def convergence_order(r):
    """Observed order in the asymptotic phase: p = log(rho_{k+1}) / log(rho_k) with
    rho = r / r_0 (p = 2 for r_{k+1} ~ r_k^2 / r_0), for the last pair with rho_k < 0.1
    whose successor is still above the round-off floor (100 x the smallest residual)."""
    if len(r) < 3 or r[0] <= 0:
        return None
    rho = [v / r[0] for v in r]
    floor = 100 * min(rho)
    best = None
    for k in range(len(rho) - 1):
        if 0 < rho[k] < 0.1 and rho[k + 1] > floor:
            best = np.log(rho[k + 1]) / np.log(rho[k])
    return best


_CURRENT = ["result.json"]  # the result file being read, for the error line


def main(argv=None):
    """Plots, or one line 'sectio plot: error: ...' naming the file and exit 2 when the
    result folder holds something that is not a readable sectio result."""
    try:
        return plot(argv)
    except json.JSONDecodeError as e:
        fail(f"{_CURRENT[0]}: not valid JSON "
             f"({e.msg} at line {e.lineno} column {e.colno})")
    except UnicodeDecodeError as e:
        fail(f"{_CURRENT[0]}: not UTF-8 text ({e.reason} at byte {e.start})")
    except ET.ParseError as e:
        fail(f"a VTU file of the result is not valid XML ({e})")
    except (KeyError, IndexError, TypeError, ValueError, AttributeError, OSError) as e:
        where = getattr(e, "filename", None) or _CURRENT[0]
        fail(f"{where}: not a readable sectio result ({type(e).__name__}: {e})")


def plot(argv=None):
    ap = argparse.ArgumentParser(prog="sectio plot", description=__doc__.split("\n")[0])
    ap.add_argument("result_dir")
    ap.add_argument("--out", help="output folder (default RESULT_DIR/plots)")
    ap.add_argument("--node", help="beam:index for the load-displacement curve "
                    "(default: last node of the first beam)")
    ap.add_argument("--render", metavar="FIELD",
                    help="also render the deformed beams coloured by FIELD "
                    "(bending_moment, displacement, ...; see sectio_render.py) into "
                    "render_FIELD.png, with its colour range in render_FIELD.json")
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args(argv)

    path = os.path.join(args.result_dir, "result.json")
    _CURRENT[0] = path
    if not os.path.isfile(path):
        fail(f"no result.json in '{args.result_dir}' (run 'sectio run MODEL --out DIR' first)")
    with open(path) as f:
        res = json.load(f)
    if res.get("format") != "sectio-result":
        fail(f"{path} is not a sectio result (format '{res.get('format')}')")
    steps, beams = res["steps"], res["final_state"]
    if not beams:
        fail(f"{path} has no beams in final_state")
    out = args.out or os.path.join(args.result_dir, "plots")
    os.makedirs(out, exist_ok=True)
    title = res.get("title") or os.path.basename(os.path.abspath(args.result_dir))
    written = []

    # load factor vs displacement
    b, n = parse_node(args.node, beams)
    lam, u = load_displacement(args.result_dir, res, b, n)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for c, lab in enumerate(("$u_x$", "$u_y$", "$u_z$")):
        ax.plot(u[:, c], lam, "o-", ms=3, label=lab)
    ax.plot(np.linalg.norm(u, axis=1), lam, "k.-", lw=2, label="$|u|$")
    ax.set_xlabel(f"displacement of beam '{beams[b]['name']}' node {n}")
    ax.set_ylabel("load factor $\\lambda$")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    with open(os.path.join(out, "load_displacement.csv"), "w") as f:
        f.write(f"# beam '{beams[b]['name']}' node {n}\nload_factor,ux,uy,uz,norm\n")
        for l, d in zip(lam, u):
            f.write(f"{l:.17g},{d[0]:.17g},{d[1]:.17g},{d[2]:.17g},{np.linalg.norm(d):.17g}\n")
    written.append(os.path.join(out, "load_displacement.png"))
    fig.savefig(written[-1], dpi=args.dpi)
    plt.close(fig)

    # Newton convergence
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    cmap = plt.get_cmap("viridis")
    for k, s in enumerate(steps):
        r = [v for v in s["residual_norms"] if v > 0]
        if r:
            ax.semilogy(range(len(r)), r, "o-", ms=3, color=cmap(k / max(1, len(steps) - 1)),
                        label=f"step {s['step']} ($\\lambda$={s['load_factor']:.3g})")
        p = convergence_order(r)
        if p is not None:
            print(f"step {s['step']}: {len(r)} residuals, asymptotic order {p:.2f}")
    ax.set_xlabel("Newton iteration")
    ax.set_ylabel("residual norm")
    ax.set_title(f"Newton convergence: {title}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    if 0 < len(steps) <= 12:
        ax.legend(fontsize=7)
    elif steps:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(steps[0]["step"], steps[-1]["step"]))
        fig.colorbar(sm, ax=ax, label="load step")
    fig.tight_layout()
    written.append(os.path.join(out, "convergence.png"))
    fig.savefig(written[-1], dpi=args.dpi)
    plt.close(fig)

    # energies: every numeric per-step key with "energy" in its name
    keys = sorted({k for s in steps for k, v in s.items()
                   if "energy" in k and isinstance(v, (int, float))})
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    lf = [s["load_factor"] for s in steps]
    for k in keys:
        ax.plot(lf, [s.get(k, float("nan")) for s in steps], "o-", ms=3, label=k)
    ax.set_xlabel("load factor $\\lambda$")
    ax.set_ylabel("energy")
    ax.set_title(f"Energy per step: {title}", fontsize=10)
    ax.grid(True, alpha=0.3)
    if keys:
        ax.legend()
    fig.tight_layout()
    written.append(os.path.join(out, "energy.png"))
    fig.savefig(written[-1], dpi=args.dpi)
    plt.close(fig)

    for w in written:
        print(f"wrote {w}")

    if args.render:
        render = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sectio_render.py")
        stem = os.path.join(out, "render_" + args.render.replace(":", "_"))
        cmd = [sys.executable, render, args.result_dir, "--field", args.render,
               "--out", stem + ".png", "--info", stem + ".json"]
        rc = subprocess.call(cmd)
        if rc != 0:
            print(f"sectio plot: rendering failed (exit {rc})", file=sys.stderr)
            return rc
    return 0


if __name__ == "__main__":
    sys.exit(main())
