#!/usr/bin/python3
"""PNG plots of a sectio run: sectio_plot.py RESULT_DIR [--out DIR] [options]

Reads RESULT_DIR/result.json (layout: docs/results.md) and, for displacements per step, the
nodes part of RESULT_DIR/sectio.pvd (one VTU per written step). Writes into --out (default
RESULT_DIR/plots), each plot with the plotted numbers beside it (NAME.csv, full precision):
  force_displacement.png  force of a support, grip or coupling (--force) against the
                          prescribed displacement, the load factor or the time (--against)
  stress_strain.png       only with a grip (moving support) and a clamp: nominal stress
                          F / A0 against strain u / L0 (docs/plots/stress_strain.md)
  energy.png              energy split per step: elastic, each interaction, each coupling,
                          kinetic (dynamic runs) and their total
  tracked.png             per-step tracked quantities: tracked node displacements (dynamic
                          runs), coupling gaps, the arc-length control value
  load_displacement.png   load factor vs displacement of one node (--node; components, norm)
  convergence.png         Newton residual norm vs iteration, one line per load step (log)
plots.json lists the files, and the choices behind them (selection, component, A0, L0).
--render FIELD additionally renders the deformed beams with sectio_render.py (same folder).
Docs: docs/plots/README.md (one page per plot).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET

import numpy as np

plt = None  # matplotlib.pyplot, imported by plot() (Agg backend, no display)

COMPONENTS = ("x", "y", "z", "norm", "along")
MAX_LINES = 8  # more couplings / interactions than this: plotted as their sum


def fail(msg):
    print(f"sectio plot: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_vtu_point_arrays(path):
    """Point coordinates and point data of one VTU file: through VTK's reader when VTK is
    installed, else vtu_arrays_without_vtk (ASCII, binary and compressed files alike)."""
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError:
        vtk = None
    if vtk is not None:
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(path)
        r.Update()
        g = r.GetOutput()
        if g is None or g.GetPoints() is None:
            raise ValueError(f"{path}: not a readable VTU file")
        pd = g.GetPointData()
        out = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)).astype(float)
               for i in range(pd.GetNumberOfArrays())}
        out["Points"] = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
        return out
    a = vtu_arrays_without_vtk(path)
    out = {k[len("point "):]: v.astype(float) for k, v in a.items() if k.startswith("point ")}
    out["Points"] = a["Points"].astype(float)
    return out


def vtu_arrays_without_vtk(path):
    """Every array of a VTU file as sectio writes it (docs/results.md, "Encoding"), with numpy
    and zlib only: {"Points", "connectivity", "offsets", "types", "point NAME", "cell NAME",
    "field NAME"}. ASCII arrays from the text; appended ones (format="appended") from the
    bytes after the '_' of <AppendedData>: a UInt64 byte count and the bytes, or with
    compressor="vtkZLibDataCompressor" the header [blocks, block size, partial last block
    size, compressed sizes] and the zlib blocks."""
    import zlib
    with open(path, "rb") as f:
        data = f.read()
    at = data.find(b"<AppendedData")
    xml = data if at < 0 else data[:at] + b"</VTKFile>"
    start = 0 if at < 0 else data.index(b"_", data.index(b">", at)) + 1
    root = ET.fromstring(xml)
    order = ">" if root.get("byte_order") == "BigEndian" else "<"
    if root.get("header_type", "UInt32") != "UInt64":
        raise ValueError(f"{path}: header_type {root.get('header_type')}, not UInt64")
    zipped = root.get("compressor") == "vtkZLibDataCompressor"
    u64 = np.dtype(order + "u8")
    types = {"Float64": order + "f8", "Float32": order + "f4", "Int64": order + "i8",
             "Int32": order + "i4", "UInt8": "u1"}

    def values(da):
        t = types[da.get("type")]
        if da.get("format") != "appended":
            v = np.array((da.text or "").split(), dtype=t)
        else:
            k = start + int(da.get("offset"))
            if zipped:
                blocks = int(np.frombuffer(data, u64, 1, k)[0])
                sizes = np.frombuffer(data, u64, blocks, k + 24).astype(int)
                k += 24 + 8 * blocks
                raw = b"".join(zlib.decompress(data[k + sum(sizes[:b]):k + sum(sizes[:b + 1])])
                               for b in range(blocks))
            else:
                raw = data[k + 8:k + 8 + int(np.frombuffer(data, u64, 1, k)[0])]
            v = np.frombuffer(raw, t)
        nc = int(da.get("NumberOfComponents", "1"))
        return v.reshape(-1, nc) if nc > 1 else v

    grid = root.find("./UnstructuredGrid")
    piece = grid.find("./Piece")
    out = {"Points": values(piece.find("./Points/DataArray"))}
    for da in piece.findall("./Cells/DataArray"):
        out[da.get("Name")] = values(da)
    for where, kind in ((grid, "field"), (piece, "point"), (piece, "cell")):
        tag = {"field": "./FieldData/DataArray", "point": "./PointData/DataArray",
               "cell": "./CellData/DataArray"}[kind]
        for da in where.findall(tag):
            out[f"{kind} {da.get('Name')}"] = values(da)
    return out


def pvd_files(result_dir, part_name):
    """{step number: file} of one part of sectio.pvd (the step from the file name
    sectio_PART_NNNNN.vtu, so that phases and arc length, whose load factors repeat or turn
    back, map to the right step)."""
    pvd = os.path.join(result_dir, "sectio.pvd")
    if not os.path.isfile(pvd):
        return {}
    out = {}
    for d in ET.parse(pvd).getroot().findall("./Collection/DataSet"):
        if d.get("name") != part_name:
            continue
        m = re.search(r"_(\d+)\.vtu$", d.get("file"))
        if m:
            out[int(m.group(1))] = os.path.join(result_dir, d.get("file"))
    return out


class NodeSeries:
    """Per written step the displacement of every node (beam number, beam-local node)."""

    def __init__(self, result_dir, res):
        self.steps = {}
        for step, f in sorted(pvd_files(result_dir, "nodes").items()):
            a = read_vtu_point_arrays(f)
            keys = zip(a["beam"].astype(int), a["node"].astype(int))
            self.steps[step] = {k: a["displacement"][i] for i, k in enumerate(keys)}
        self.final_step = res["steps"][-1]["step"] if res["steps"] else None
        self.final = {(b, n["index"]): np.array(n["displacement"], float)
                      for b, beam in enumerate(res["final_state"]) for n in beam["nodes"]}

    def displacement(self, step, keys):
        """Mean displacement of the nodes `keys` at `step`; None if not written."""
        if step in self.steps:
            rows = self.steps[step]
            return np.mean([rows[k] for k in keys], axis=0)
        if step == self.final_step:
            return np.mean([self.final[k] for k in keys], axis=0)
        return None


def parse_node(spec, beams):
    """'beam:index' (name or number, index may be negative) -> (beam number, node index)."""
    if spec is None:
        return 0, len(beams[0]["nodes"]) - 1
    name, _, idx = spec.rpartition(":")
    if not name:
        fail(f"--node '{spec}': expected beam:index")
    b = beam_number(name, beams, "--node", spec)
    n = len(beams[b]["nodes"])
    try:
        i = int(idx)
    except ValueError:
        fail(f"--node '{spec}': node index '{idx}' is not an integer")
    if i < 0:
        i += n
    if not 0 <= i < n:
        fail(f"--node '{spec}': beam '{beams[b]['name']}' has nodes 0..{n - 1}")
    return b, i


def beam_number(name, beams, option, spec):
    names = [b["name"] for b in beams]
    if name in names:
        return names.index(name)
    if name.isdigit() and int(name) < len(beams):
        return int(name)
    fail(f"{option} '{spec}': no beam '{name}' (beams: {', '.join(names)})")


def step_x(s):
    """Abscissa of a step in time-like plots: the time of a dynamic run, else the load
    factor."""
    return s["dynamics"]["time"] if "dynamics" in s else s["load_factor"]


def supports(res):
    """The supported nodes of result.json's reactions, split into moving ones (final
    displacement not zero: prescribed motion, 'grip') and fixed ones ('clamp')."""
    beams = res["final_state"]
    names = [b["name"] for b in beams]
    length = max(np.ptp([n["reference_position"] for b in beams for n in b["nodes"]], axis=0))
    moving, fixed = [], []
    for r in res["reactions"]:
        b = names.index(r["beam"])
        u = np.array(beams[b]["nodes"][r["node"]]["displacement"], float)
        (moving if np.linalg.norm(u) > 1e-12 * max(length, 1e-300) else fixed).append(
            (b, r["node"]))
    return moving, fixed


class Selection:
    """What --force names: a set of supported nodes (their reactions summed) or a coupling."""

    def __init__(self, label, nodes=None, coupling=None, moving=False):
        self.label, self.nodes, self.coupling, self.moving = label, nodes, coupling, moving

    def force(self, step):
        """Force ON the structure at one step: the sum of the selected reactions, or the
        coupling's force on its section b."""
        if self.coupling is not None:
            for c in step.get("couplings", []):
                if c["name"] == self.coupling:
                    return np.array(c["force"], float)
            fail(f"step {step['step']} has no coupling '{self.coupling}'")
        want = set(self.nodes)
        f = np.zeros(3)
        for r in step.get("reactions", []):
            if (r["_b"], r["node"]) in want:
                f += np.array(r["force"], float)
        return f


def parse_force(spec, res):
    """--force WHAT[:COMPONENT] -> (Selection, component)."""
    beams = res["final_state"]
    names = [b["name"] for b in beams]
    couplings = [c["name"] for c in res.get("couplings", [])]
    moving, fixed = supports(res)
    what, comp = spec or "", None
    m = re.fullmatch(r"(.*?)(?::(x|y|z|norm|along))?", what)
    what, comp = m.group(1), m.group(2)
    if not what:
        if moving:
            what = "grip"
        elif fixed:
            what = "clamp"
        else:
            what = couplings[0]
    if what == "grip":
        if not moving:
            fail(f"--force '{spec}': no support moves (no prescribed motion); choose 'clamp', "
                 f"a beam ({', '.join(names)}) or a coupling" +
                 (f" ({', '.join(couplings)})" if couplings else ""))
        sel = Selection("grip", moving, moving=True)
    elif what == "clamp":
        if not fixed:
            fail(f"--force '{spec}': no fixed support")
        sel = Selection("clamp", fixed)
    elif what in couplings:
        sel = Selection(f"coupling '{what}'", coupling=what)
    else:
        beam, _, node = what.partition("/")
        if beam not in names:
            fail(f"--force '{spec}': expected grip, clamp, a coupling name"
                 + (f" ({', '.join(couplings)})" if couplings else "")
                 + f" or BEAM[/NODE] (beams: {', '.join(names)}), with an optional "
                 f":COMPONENT ({', '.join(COMPONENTS)})")
        b = names.index(beam)
        nodes = [k for k in moving + fixed if k[0] == b]
        if node:
            nn = len(beams[b]["nodes"])
            idx = {"start": 0, "end": nn - 1}.get(node)
            if idx is None:
                try:
                    idx = int(node) % nn
                except ValueError:
                    fail(f"--force '{spec}': node '{node}' is not start, end or an index")
            nodes = [k for k in nodes if k[1] == idx]
            if not nodes:
                fail(f"--force '{spec}': beam '{beam}' node {idx} is not supported")
        if not nodes:
            fail(f"--force '{spec}': beam '{beam}' has no supported node")
        sel = Selection(f"beam '{beam}'" + (f" node {nodes[0][1]}" if node else ""), nodes,
                        moving=any(k in moving for k in nodes))
    if comp is None:
        comp = "along" if sel.moving else "norm"
    if comp == "along" and not sel.moving:
        fail(f"--force '{spec}': ':along' needs a moving support (a grip); use x, y, z or norm")
    return sel, comp


def project(v, comp, direction):
    if comp == "norm":
        return float(np.linalg.norm(v))
    if comp == "along":
        return float(v @ direction)
    return float(v["xyz".index(comp)])


def force_displacement(res, series, sel, comp, against, node):
    """Rows (step, abscissa, force component) and the axis labels."""
    steps = res["steps"]
    direction = None
    if sel.moving:
        # the unit direction of the grip's final mean displacement
        u_end = np.mean([series.final[k] for k in sel.moving_nodes], axis=0)
        direction = u_end / np.linalg.norm(u_end)
    rows = []
    for s in steps:
        f = project(sel.force(s), comp, direction)
        if against == "load_factor":
            x = s["load_factor"]
        elif against == "time":
            if "dynamics" not in s:
                fail("--against time: not a dynamic run")
            x = s["dynamics"]["time"]
        elif sel.coupling is not None:  # the coupling's own translational gap
            c = next(c for c in s["couplings"] if c["name"] == sel.coupling)
            g = np.array(c["gap"][:3], float)
            x = float(np.linalg.norm(g)) if comp in ("norm", "along") else g["xyz".index(comp)]
        else:
            keys = sel.moving_nodes if sel.moving else [node]
            u = series.displacement(s["step"], keys)
            if u is None:
                continue  # step not written to the VTU series
            x = project(u, comp, direction)
        rows.append((s["step"], x, f))
    return rows, direction


def reaction_index(res):
    names = [b["name"] for b in res["final_state"]]
    for s in res["steps"]:
        for r in s.get("reactions", []):
            r["_b"] = names.index(r["beam"])


def energy_split(res):
    """Columns of the energy split per step: name -> values; and the total."""
    steps = res["steps"]
    cols = {"elastic": []}
    inames = [i["name"] for i in res.get("interactions", [])]
    cnames = [c["name"] for c in res.get("couplings", [])]
    for n in inames:
        cols[f"interaction:{n}"] = []
    for n in cnames:
        cols[f"coupling:{n}"] = []
    dynamic = any("dynamics" in s for s in steps)
    if dynamic:
        cols["kinetic"] = []
    total, derived = [], False
    for s in steps:
        ie = {i["name"]: i["energy"] for i in s.get("interactions", [])}
        ce = {c["name"]: c["energy"] for c in s.get("couplings", [])}
        for n in inames:
            cols[f"interaction:{n}"].append(ie.get(n, 0.0))
        for n in cnames:
            cols[f"coupling:{n}"].append(ce.get(n, 0.0))
        if "elastic_energy" in s:
            cols["elastic"].append(s["elastic_energy"])
        else:  # result.json of an earlier version: the rest of the internal energy
            derived = True
            cols["elastic"].append(s["energy"] - sum(ie.values()) - sum(ce.values()))
        kin = s["dynamics"]["kinetic_energy"] if "dynamics" in s else 0.0
        if dynamic:
            cols["kinetic"].append(kin)
        total.append(s["energy"] + kin)
    return cols, total, derived


def tracked_series(res):
    """Columns of per-step tracked quantities: name -> values."""
    steps = res["steps"]
    cols = {}
    labels = res.get("tracked", [])
    for i, lab in enumerate(labels):
        for c, ax in enumerate("xyz"):
            cols[f"{lab} u{ax}"] = [s["dynamics"]["tracked"][i][c] if "dynamics" in s
                                    else float("nan") for s in steps]
    for c in res.get("couplings", []):
        gr, gp = [], []
        for s in steps:
            g = next((g for g in s.get("couplings", []) if g["name"] == c["name"]), None)
            gr.append(float(np.linalg.norm(g["gap"][:3])) if g else float("nan"))
            gp.append(float(np.linalg.norm(g["gap"][3:])) if g else float("nan"))
        cols[f"coupling:{c['name']} |gap_R|"] = gr
        cols[f"coupling:{c['name']} |gap_Psi|"] = gp
    if any("control" in s for s in steps):
        cols["control"] = [s.get("control", float("nan")) for s in steps]
    return cols


def write_csv(path, header, columns, comment=""):
    with open(path, "w") as f:
        if comment:
            f.write("".join(f"# {line}\n" for line in comment.split("\n")))
        f.write(",".join(h.replace(",", ";") for h in header) + "\n")
        for row in zip(*columns):
            f.write(",".join(f"{v:.17g}" for v in row) + "\n")


def load_displacement(res, series, beam, node):
    """Load factors and displacements of (beam, node) at the steps written (the reference
    state first)."""
    lam, disp = [0.0], [np.zeros(3)]
    for s in res["steps"]:
        u = series.displacement(s["step"], [(beam, node)])
        if u is not None:
            lam.append(s["load_factor"])
            disp.append(u)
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
    except (KeyError, IndexError, TypeError, ValueError, AttributeError, OSError,
            StopIteration, ArithmeticError) as e:
        where = getattr(e, "filename", None) or _CURRENT[0]
        fail(f"{where}: not a readable sectio result ({type(e).__name__}: {e})")


def positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got '{text}'")
    if not (v > 0 and np.isfinite(v)):
        raise argparse.ArgumentTypeError(f"expected a positive number, got '{text}'")
    return v


def arguments():
    ap = argparse.ArgumentParser(prog="sectio plot", description=__doc__.split("\n")[0])
    ap.add_argument("result_dir")
    ap.add_argument("--out", help="output folder (default RESULT_DIR/plots)")
    ap.add_argument("--node", help="beam:index for the load-displacement curve, and the "
                    "displacement of a force of a fixed support (default: last node of the "
                    "first beam)")
    ap.add_argument("--force", metavar="WHAT[:COMPONENT]",
                    help="force of the force-displacement plot: grip (the supports with "
                    "prescribed motion, summed; default when there are any), clamp (the "
                    "fixed supports), a coupling name, BEAM (its supports) or BEAM/NODE "
                    "(NODE: index, start or end); COMPONENT: x, y, z, norm or along (the "
                    "grip's motion; default for a grip, else norm)")
    ap.add_argument("--against", choices=("displacement", "load_factor", "time"),
                    help="abscissa of the force-displacement plot (default: displacement; "
                    "for a coupling its gap, for a fixed support the displacement of --node)")
    ap.add_argument("--area", type=positive, help="reference cross-section area A0 of the "
                    "stress-strain plot (default: from the reference bounding box)")
    ap.add_argument("--length", type=positive, help="reference length L0 of the "
                    "stress-strain plot (default: the distance of grip and clamp)")
    ap.add_argument("--render", metavar="FIELD",
                    help="also render the deformed beams coloured by FIELD (bending_moment, "
                    "displacement, energy_density, force, ...; see sectio_render.py) into "
                    "render_FIELD.png, with its colour range in render_FIELD.json")
    ap.add_argument("--dpi", type=positive, default=100,
                    help="resolution of the PNG plots (default 100: 640 x 480 pixels)")
    return ap


def heading(ax, text):
    ax.set_title("\n".join(textwrap.wrap(text, 75)), fontsize=9)


def save(fig, out, name, dpi, written):
    fig.tight_layout()
    written.append(os.path.join(out, name + ".png"))
    fig.savefig(written[-1], dpi=dpi)
    plt.close(fig)


def stress_strain_reference(res, moving, fixed, area, length):
    """A0, L0 and the axis e: e is the coordinate axis of the largest component of
    c = mean reference position of the grip nodes - that of the clamp nodes, L0 = |c . e|,
    A0 = product of the reference bounding-box extents of all nodes across e."""
    beams = res["final_state"]
    X = lambda keys: np.mean([beams[b]["nodes"][n]["reference_position"] for b, n in keys], 0)
    c = X(moving) - X(fixed)
    e = int(np.argmax(np.abs(c)))
    allx = np.array([n["reference_position"] for b in beams for n in b["nodes"]], float)
    ext = np.ptp(allx, axis=0)
    a0 = area if area else float(np.prod([ext[i] for i in range(3) if i != e]))
    l0 = length if length else float(abs(c[e]))
    return a0, l0, "xyz"[e]


def plot(argv=None):
    args = arguments().parse_args(argv)
    global plt
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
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
    written, info = [], {"title": title}
    b, n = parse_node(args.node, beams)
    reaction_index(res)
    selected = parse_force(args.force, res) if steps and (
        res["reactions"] or res.get("couplings")) else None  # (bad options before the VTUs)
    series = NodeSeries(args.result_dir, res)
    dynamic = any("dynamics" in s for s in steps)
    xlabel = "time $t$" if dynamic else "load factor $\\lambda$"

    # force-displacement
    if selected:
        sel, comp = selected
        sel.moving_nodes = sel.nodes if sel.moving else None
        if sel.moving:
            moving, _ = supports(res)
            sel.moving_nodes = [k for k in sel.nodes if k in moving]
        against = args.against or "displacement"
        rows, direction = force_displacement(res, series, sel, comp, against, (b, n))
        cname = {"along": "along the motion", "norm": "norm"}.get(comp, comp)
        if against == "displacement":
            if sel.coupling is not None:
                xl = f"translational gap of {sel.label} ({'norm' if comp in ('norm', 'along') else comp})"
            elif sel.moving:
                xl = f"displacement of the {sel.label} ({cname})"
            else:
                xl = f"displacement of beam '{beams[b]['name']}' node {n} ({cname})"
        else:
            xl = {"load_factor": "load factor $\\lambda$", "time": "time $t$"}[against]
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        ax.plot([r[1] for r in rows], [r[2] for r in rows], "o-", ms=3)
        ax.set_xlabel(xl)
        ax.set_ylabel(f"force of the {sel.label} on the structure ({cname})")
        heading(ax, f"Force-displacement: {title}")
        ax.grid(True, alpha=0.3)
        write_csv(os.path.join(out, "force_displacement.csv"), ["step", against, "force"],
                  list(zip(*rows)) if rows else [[], [], []],
                  f"{sel.label}, component {comp}")
        save(fig, out, "force_displacement", args.dpi, written)
        info["force_displacement"] = {
            "selection": sel.label, "component": comp, "against": against,
            "nodes": [[beams[k[0]]["name"], k[1]] for k in (sel.nodes or [])],
            "coupling": sel.coupling,
            "direction": None if direction is None else list(map(float, direction))}

        # stress-strain: a grip and a clamp
        missing = len(steps) - len(rows)
        if missing:
            print(f"force_displacement: {missing} of {len(steps)} steps left out: their "
                  "displacements are not in the VTU series (output.every, vtu: false); "
                  "--against load_factor has them all")
        moving, fixed = supports(res)
        a0 = l0 = 0.0
        if moving and fixed and not sel.coupling:
            a0, l0, axis = stress_strain_reference(res, moving, fixed, args.area, args.length)
            if not (a0 > 0 and l0 > 0):
                print(f"stress_strain: skipped: the reference has no extent (A0 = {a0:g}, "
                      f"L0 = {l0:g}; a planar model?); give --area and --length")
        if a0 > 0 and l0 > 0:
            gsel = Selection("grip", moving, moving=True)
            gsel.moving_nodes = moving
            grows, gdir = force_displacement(res, series, gsel, "along", "displacement", None)
            strain = [r[1] / l0 for r in grows]
            stress = [r[2] / a0 for r in grows]
            fig, ax = plt.subplots(figsize=(6.4, 4.8))
            ax.plot(strain, stress, "o-", ms=3)
            ax.set_xlabel(f"nominal strain $u/L_0$ ($L_0$ = {l0:.6g} along {axis})")
            ax.set_ylabel(f"nominal stress $F/A_0$ ($A_0$ = {a0:.6g})")
            heading(ax, f"Stress-strain: {title}")
            ax.grid(True, alpha=0.3)
            write_csv(os.path.join(out, "stress_strain.csv"), ["step", "strain", "stress"],
                      [[r[0] for r in grows], strain, stress],
                      f"stress = grip force along the motion / A0, A0 = {a0!r}\n"
                      f"strain = grip displacement along the motion / L0, L0 = {l0!r}")
            save(fig, out, "stress_strain", args.dpi, written)
            info["stress_strain"] = {"area": a0, "length": l0, "axis": axis,
                                     "direction": list(map(float, gdir)),
                                     "area_given": args.area is not None,
                                     "length_given": args.length is not None}

    # energy split
    cols, total, derived = energy_split(res)
    xs = [step_x(s) for s in steps]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    parts = list(cols.items())
    groups = []
    for kind in ("interaction:", "coupling:"):
        named = [(k, v) for k, v in parts if k.startswith(kind)]
        if len(named) > MAX_LINES:
            groups.append((f"{kind[:-1]}s ({len(named)}, sum)",
                           list(np.sum([v for _, v in named], axis=0))))
        else:
            groups.extend(named)
    shown = [("elastic", cols["elastic"])] + groups + ([("kinetic", cols["kinetic"])]
                                                      if "kinetic" in cols else [])
    for k, v in shown:
        ax.plot(xs, v, "o-", ms=3, label=k + (" (energy - parts)" if k == "elastic" and derived
                                             else ""))
    ax.plot(xs, total, "k--", lw=1.5, label="total" + (" (internal + kinetic)" if dynamic else ""))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("energy")
    heading(ax, f"Energy split: {title}")
    ax.grid(True, alpha=0.3)
    if steps:
        ax.legend(fontsize=8)
    write_csv(os.path.join(out, "energy.csv"),
              ["step", "time" if dynamic else "load_factor"] + list(cols) + ["total"],
              [[s["step"] for s in steps], xs] + list(cols.values()) + [total])
    save(fig, out, "energy", args.dpi, written)
    info["energy"] = {"parts": list(cols), "elastic_derived": derived}

    # tracked quantities
    tcols = tracked_series(res)
    if tcols and steps:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        items = list(tcols.items())
        for k, v in items[:2 * MAX_LINES]:
            ax.plot(xs, v, "o-", ms=3, label=k)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("tracked value")
        extra = f" (first {2 * MAX_LINES} of {len(items)}; all in tracked.csv)" \
            if len(items) > 2 * MAX_LINES else ""
        heading(ax, f"Tracked per step: {title}{extra}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        write_csv(os.path.join(out, "tracked.csv"),
                  ["step", "time" if dynamic else "load_factor"] + list(tcols),
                  [[s["step"] for s in steps], xs] + list(tcols.values()))
        save(fig, out, "tracked", args.dpi, written)
        info["tracked"] = list(tcols)

    # load factor vs displacement of a node
    lam, u = load_displacement(res, series, b, n)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for c, lab in enumerate(("$u_x$", "$u_y$", "$u_z$")):
        ax.plot(u[:, c], lam, "o-", ms=3, label=lab)
    ax.plot(np.linalg.norm(u, axis=1), lam, "k.-", lw=2, label="$|u|$")
    ax.set_xlabel(f"displacement of beam '{beams[b]['name']}' node {n}")
    ax.set_ylabel("load factor $\\lambda$")
    heading(ax, title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    write_csv(os.path.join(out, "load_displacement.csv"),
              ["load_factor", "ux", "uy", "uz", "norm"],
              [lam, u[:, 0], u[:, 1], u[:, 2], np.linalg.norm(u, axis=1)],
              f"beam '{beams[b]['name']}' node {n}")
    save(fig, out, "load_displacement", args.dpi, written)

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
    heading(ax, f"Newton convergence: {title}")
    ax.grid(True, which="both", alpha=0.3)
    if 0 < len(steps) <= 12:
        ax.legend(fontsize=7)
    elif steps:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(steps[0]["step"], steps[-1]["step"]))
        fig.colorbar(sm, ax=ax, label="load step")
    save(fig, out, "convergence", args.dpi, written)

    info["files"] = [os.path.basename(w) for w in written]
    with open(os.path.join(out, "plots.json"), "w") as f:
        json.dump(info, f, indent=1)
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
