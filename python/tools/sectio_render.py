#!/usr/bin/python3
"""Off-screen picture of a sectio run: sectio_render.py RESULT_DIR [--field F] [--out PNG]

Reads RESULT_DIR/sectio.pvd (curve and Gauss-point parts, last step by default) and draws
every beam as a 3-D tube: the section outline (the inertia-equivalent ellipse with the
semi-axes half_width2/3 the writer puts on the curve, oriented by the triad vectors g2, g3)
swept along the smooth centerline, with a dark stripe along the g2 side so that twist is
visible even for circular sections. The tube is coloured by --field:
  bending_moment  |(M2, M3)| of the Gauss points, interpolated along each beam (default)
  NAME            any curve point array (e.g. displacement) or Gauss array (F, M, Gamma,
                  Omega, f, m, or energies a later writer adds); vectors by magnitude,
                  NAME:c for component c
The reference configuration is drawn in light grey. Rendering is off-screen; without a
display the script re-runs itself under `xvfb-run -a` (exit 77 if neither is available).
--info FILE writes the field, its range and the image size as JSON (used by the tests).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET

import numpy as np

CHILD_ENV = "SECTIO_RENDER_UNDER_XVFB"
PROBE = ("import vtk\nw=vtk.vtkRenderWindow()\nw.SetOffScreenRendering(1)\nw.SetSize(8,8)\n"
         "r=vtk.vtkRenderer()\nw.AddRenderer(r)\nw.Render()\n")


def fail(msg, code=2):
    print(f"sectio render: error: {msg}", file=sys.stderr)
    sys.exit(code)


def ensure_display():
    """Off-screen rendering first (works with a display, EGL or OSMesa VTK builds); if it
    aborts, re-execute this script under xvfb-run. Returns only if rendering can work."""
    if os.environ.get(CHILD_ENV):
        return
    try:
        ok = subprocess.run([sys.executable, "-c", PROBE], capture_output=True,
                            timeout=60).returncode == 0
    except subprocess.TimeoutExpired:
        ok = False
    if ok:
        return
    xvfb = shutil.which("xvfb-run")
    if not xvfb:
        print("sectio render: skipped: no display and no xvfb-run", file=sys.stderr)
        sys.exit(77)
    env = dict(os.environ, **{CHILD_ENV: "1"})
    sys.stdout.flush()
    rc = subprocess.call([xvfb, "-a", "-s", "-screen 0 1920x1080x24", sys.executable,
                          os.path.abspath(__file__)] + sys.argv[1:], env=env)
    sys.exit(rc)


def pvd_datasets(result_dir):
    """[(load factor, {part name: file})] per written step, in step order (the step number
    from the file name sectio_PART_NNNNN.vtu: load factors repeat in phases and may turn back
    under arc length)."""
    pvd = result_dir if result_dir.endswith(".pvd") else os.path.join(result_dir, "sectio.pvd")
    if not os.path.isfile(pvd):
        fail(f"no {pvd} (run with output: {{vtu: true}})")
    base = os.path.dirname(pvd)
    rows = {}
    for d in ET.parse(pvd).getroot().findall("./Collection/DataSet"):
        m = re.search(r"_(\d+)\.vtu$", d.get("file"))
        key = int(m.group(1)) if m else float(d.get("timestep"))
        lf, files = rows.setdefault(key, (float(d.get("timestep")), {}))
        files[d.get("name")] = os.path.join(base, d.get("file"))
    return [rows[k] for k in sorted(rows)]


def read_grid(path):
    """The vtkUnstructuredGrid of one VTU file (ASCII, binary or compressed)."""
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def read_ugrid(path):
    from vtk.util.numpy_support import vtk_to_numpy
    g = read_grid(path)
    pts = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    pd = g.GetPointData()
    arrays = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)).astype(float)
              for i in range(pd.GetNumberOfArrays())}
    cd = g.GetCellData()
    cell_arrays = {cd.GetArrayName(i): vtk_to_numpy(cd.GetArray(i))
                   for i in range(cd.GetNumberOfArrays())}
    cells = []
    for c in range(g.GetNumberOfCells()):
        ids = g.GetCell(c).GetPointIds()
        cells.append([ids.GetId(k) for k in range(ids.GetNumberOfIds())])
    return pts, arrays, cells, cell_arrays


def select(values, spec):
    """Scalar per row: magnitude of a vector array, or component 'c'."""
    if values.ndim == 1:
        return values
    if spec is None:
        return np.linalg.norm(values, axis=1)
    return values[:, int(spec)]


class Beam:
    """One beam of one step: ordered curve points with triads, section axes and the
    parameter t = element + (xi + 1) / 2 along it (for interpolation of Gauss data)."""

    def __init__(self, idx, pts, arr, cell_ids, elements):
        order, t = [], []
        for ids, e in zip(cell_ids, elements):
            sub = len(ids) - 1
            for k, p in enumerate(ids):
                if order and order[-1] == p:
                    continue
                order.append(p)
                t.append(e + k / max(1, sub))
        o = np.array(order)
        self.index = idx
        self.t = np.array(t)
        self.x = pts[o]
        self.u = arr["displacement"][o]
        self.g2, self.g3 = arr["g2"][o], arr["g3"][o]
        self.a2 = arr["half_width2"][o] if "half_width2" in arr else np.zeros(len(o))
        self.a3 = arr["half_width3"][o] if "half_width3" in arr else np.zeros(len(o))
        self.arrays = {k: v[o] for k, v in arr.items()}


def load_step(files):
    pts, arr, cells, carr = read_ugrid(files["curve"])
    beams = []
    cb = carr.get("beam", np.zeros(len(cells), dtype=int))
    ce = carr.get("element", np.arange(len(cells)))
    for b in sorted(set(int(v) for v in cb)):
        sel = [i for i in range(len(cells)) if int(cb[i]) == b]
        sel.sort(key=lambda i: int(ce[i]))
        beams.append(Beam(b, pts, arr, [cells[i] for i in sel], [max(0, int(ce[i])) for i in sel]))
    extra = {}
    for part in ("gauss", "interaction", "couplings", "nodes"):
        if part in files:
            p, a, c, ca = read_ugrid(files[part])
            extra[part] = {"points": p, "arrays": a, "cells": c, "cell_arrays": ca}
    return beams, extra


def gauss_parameter(garr):
    """t = element + (xi + 1)/2 of each Gauss point; Gauss-Legendre points in ascending xi,
    element by element, as the element writes them."""
    beam, elem = garr["beam"].astype(int), garr["element"].astype(int)
    t = np.zeros(len(beam))
    i = 0
    while i < len(beam):
        j = i
        while j < len(beam) and beam[j] == beam[i] and elem[j] == elem[i]:
            j += 1
        xi, _ = np.polynomial.legendre.leggauss(j - i)
        t[i:j] = elem[i] + (xi + 1) / 2
        i = j
    return beam, t


def field_on_beams(beams, extra, field):
    """Per beam the field's value at each curve point, and all raw values (colour range).
    Fields: curve point arrays; Gauss point arrays (interpolated along the beam in the
    parameter t); interaction point arrays (energy_density, force, moment: each point's
    value placed at its nearest curve point, interpolated along the beam, 0 on beams or
    stretches without interaction points). 'gauss.NAME', 'interaction.NAME', 'curve.NAME'
    pick the part explicitly."""
    part, dot, rest = field.partition(".")
    if dot and part in ("curve", "gauss", "interaction"):
        field = rest
    else:
        part = None
    name, _, comp = field.partition(":")
    comp = comp or None
    curve_has = bool(beams) and name in beams[0].arrays
    gauss = extra.get("gauss")
    inter = extra.get("interaction")
    if part in (None, "gauss") and gauss is not None and not (part is None and curve_has):
        garr = gauss["arrays"]
        gvals = None
        if name == "bending_moment" and "M" in garr:
            gvals = np.hypot(garr["M"][:, 1], garr["M"][:, 2])
        elif name in garr:
            gvals = select(garr[name], comp)
        if gvals is not None:
            gb, gt = gauss_parameter(garr)
            out = []
            for b in beams:
                m = gb == b.index
                if not m.any():
                    fail(f"no Gauss points for beam {b.index}")
                o = np.argsort(gt[m])
                out.append(np.interp(b.t, gt[m][o], gvals[m][o]))  # ends: nearest Gauss value
            return out, gvals
    if part in (None, "curve") and curve_has:
        vals = [select(b.arrays[name], comp) for b in beams]
        return vals, np.concatenate(vals)
    if part in (None, "interaction") and inter is not None and name in inter["arrays"]:
        ivals = select(inter["arrays"][name], comp)
        ib = inter["arrays"]["beam"].astype(int)
        ip = inter["points"]
        out = []
        for b in beams:
            m = np.nonzero(ib == b.index)[0]
            v = np.zeros(len(b.x))
            if len(m):
                # nearest curve point of each interaction point, then along the beam
                d = np.linalg.norm(ip[m][:, None, :] - b.x[None, :, :], axis=2)
                j = np.argmin(d, axis=1)
                t = b.t[j]
                o = np.argsort(t, kind="stable")
                inside = (b.t >= t[o][0]) & (b.t <= t[o][-1])
                v[inside] = np.interp(b.t[inside], t[o], ivals[m][o])
            out.append(v)
        return out, (ivals if len(ivals) else np.zeros(1))
    have = sorted(set(beams[0].arrays) | set(gauss["arrays"] if gauss else [])
                  | set(inter["arrays"] if inter else []))
    fail(f"unknown field '{field}'; available: bending_moment, {', '.join(have)}")


def tube_polydata(x, g2, g3, a2, a3, scalars, sides=32):
    """Quads (and end caps) of the section ellipse swept along x, scalars per ring."""
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk
    n = len(x)
    th = 2 * np.pi * np.arange(sides) / sides
    ring = (x[:, None, :] + (a2[:, None] * np.cos(th))[:, :, None] * g2[:, None, :]
            + (a3[:, None] * np.sin(th))[:, :, None] * g3[:, None, :])
    pts = vtk.vtkPoints()
    pts.SetData(numpy_to_vtk(ring.reshape(-1, 3).copy(), deep=1))
    polys = vtk.vtkCellArray()
    for i in range(n - 1):
        for k in range(sides):
            k1 = (k + 1) % sides
            polys.InsertNextCell(4, [i * sides + k, i * sides + k1, (i + 1) * sides + k1,
                                     (i + 1) * sides + k])
    for i, rev in ((0, True), (n - 1, False)):
        ids = [i * sides + k for k in range(sides)]
        polys.InsertNextCell(sides, ids[::-1] if rev else ids)
    pd = vtk.vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(polys)
    s = numpy_to_vtk(np.repeat(scalars, sides).astype(float), deep=1)
    s.SetName("field")
    pd.GetPointData().SetScalars(s)
    nf = vtk.vtkPolyDataNormals()
    nf.SetInputData(pd)
    nf.SetFeatureAngle(60)
    nf.ConsistencyOn()
    nf.AutoOrientNormalsOn()
    nf.Update()
    return nf.GetOutput()


def line_tube(x, radius, sides=12):
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk
    pts = vtk.vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(x, dtype=float), deep=1))
    line = vtk.vtkCellArray()
    line.InsertNextCell(len(x), list(range(len(x))))
    pd = vtk.vtkPolyData()
    pd.SetPoints(pts)
    pd.SetLines(line)
    t = vtk.vtkTubeFilter()
    t.SetInputData(pd)
    t.SetRadius(radius)
    t.SetNumberOfSides(sides)
    t.CappingOn()
    t.Update()
    return t.GetOutput()


def viridis_lut(lo, hi):
    import vtk
    ctf = vtk.vtkColorTransferFunction()
    for p, c in ((0.0, (0.267, 0.005, 0.329)), (0.25, (0.229, 0.322, 0.546)),
                 (0.5, (0.128, 0.567, 0.551)), (0.75, (0.369, 0.789, 0.383)),
                 (1.0, (0.993, 0.906, 0.144))):
        ctf.AddRGBPoint(lo + p * (hi - lo), *c)
    lut = vtk.vtkLookupTable()
    lut.SetNumberOfTableValues(256)
    lut.SetRange(lo, hi)
    for i in range(256):
        lut.SetTableValue(i, *ctf.GetColor(lo + (hi - lo) * i / 255), 1.0)
    lut.Build()
    return lut


def read_points(path):
    """Points and point displacements of one VTU (no cells: cheap for the camera fit)."""
    from vtk.util.numpy_support import vtk_to_numpy
    g = read_grid(path)
    pts = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    d = g.GetPointData().GetArray("displacement")
    return pts, (vtk_to_numpy(d).astype(float) if d is not None else np.zeros_like(pts))


def unit(v):
    return v / np.linalg.norm(v)


def principal_axes(p):
    """Rows: principal directions of the point cloud p (largest extent first), and the
    singular values."""
    _, sv, vt = np.linalg.svd(p - p.mean(0), full_matrices=False)
    if len(sv) < 3:
        vt = np.vstack([vt, np.eye(3)])[:3]
        sv = np.concatenate([sv, np.zeros(3 - len(sv))])
    return vt, sv


def view_from_motion(reference, displacements):
    """Camera direction (from the focal point to the eye) and view-up, from the principal
    extents of the structure and of its motion over all steps:
    - n: the normal of the reference configuration's plane (a straight reference: the normal
      of the plane spanned by it and its principal motion), a1, a2 its in-plane axes;
    - m: the principal direction of the displacements of all steps (SVD about the origin);
    - motion mostly in the plane (|m . n| < 0.5): look along n, tilted by 20 degrees towards
      a2 so that the tubes read as 3-D; out-of-plane motion: look at 45 degrees between n and
      a2, so that both the planar shape (a1 in full, a2 at 0.71) and the motion along n
      (at 0.71 of its length) are seen."""
    vt, sv = principal_axes(reference)
    a1 = vt[0]
    m = None
    if len(displacements) and np.abs(displacements).max() > 0:
        _, usv, uvt = np.linalg.svd(displacements, full_matrices=False)
        m = uvt[0]
    if sv[1] > 1e-6 * max(sv[0], 1e-300):
        n = vt[2]
    elif m is not None and np.linalg.norm(np.cross(a1, m)) > 0.1:
        n = unit(np.cross(a1, m))
    else:
        n = vt[2]
    if n @ np.array([0.3, 0.2, 1.0]) < 0:
        n = -n
    a2 = unit(np.cross(n, a1))
    out_of_plane = m is not None and abs(m @ n) >= 0.5
    angle = np.radians(45.0 if out_of_plane else 20.0)
    v = unit(np.cos(angle) * n + np.sin(angle) * a2)
    # up: the out-of-plane direction when the motion leaves the plane, else a2
    w = n if out_of_plane else a2
    up = w - (w @ v) * v
    if np.linalg.norm(up) < 1e-9:
        up = a1
    return v, unit(up), {"plane_normal": n.tolist(), "motion_direction":
                         None if m is None else m.tolist(), "out_of_plane": bool(out_of_plane)}


def fixed_view(spec):
    axes = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1]}
    sign = -1.0 if spec.startswith("-") else 1.0
    key = spec.lstrip("+-")
    if key in axes:
        v = sign * np.array(axes[key], float)
    else:
        try:
            v = np.array([float(t) for t in spec.split(",")])
        except ValueError:
            v = np.zeros(0)
        if v.shape != (3,) or not np.isfinite(v).all() or np.linalg.norm(v) == 0:
            fail(f"--view '{spec}': expected auto, x, y, z, -x, -y, -z or VX,VY,VZ (non-zero)")
        v = unit(v)
    up = np.array([0.0, 0.0, 1.0]) if abs(v[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    return v, unit(up - (up @ v) * v)


def result_json(result_dir):
    base = result_dir if os.path.isdir(result_dir) else os.path.dirname(result_dir)
    try:
        with open(os.path.join(base, "result.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def supports_of(res):
    """(moving, fixed) supported nodes (beam number, node) as sectio_plot.py defines them."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from sectio_plot import supports
    return supports(res)


def glyphs(points, source, colour):
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk
    pts = vtk.vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=float), deep=1))
    pd = vtk.vtkPolyData()
    pd.SetPoints(pts)
    g = vtk.vtkGlyph3D()
    g.SetInputData(pd)
    g.SetSourceConnection(source.GetOutputPort())
    g.ScalingOff()
    g.Update()
    m = vtk.vtkPolyDataMapper()
    m.SetInputData(g.GetOutput())
    m.ScalarVisibilityOff()
    act = vtk.vtkActor()
    act.SetMapper(m)
    act.GetProperty().SetColor(*colour)
    return act


def main(argv=None):
    ap = argparse.ArgumentParser(prog="sectio_render.py", description=__doc__.split("\n")[0])
    ap.add_argument("result_dir", help="folder with sectio.pvd (or the .pvd itself)")
    ap.add_argument("--field", default="bending_moment",
                    help="colour: bending_moment, a curve, Gauss or interaction point array "
                    "(NAME, NAME:c for a component; PART.NAME to choose the part)")
    ap.add_argument("--out", help="PNG file (default RESULT_DIR/render_FIELD.png)")
    ap.add_argument("--step", action="append", default=None,
                    help="load step index into the series (0-based, negative from the end; "
                    "repeatable; 'all' for every step); default: the last")
    ap.add_argument("--size", default="1200x900", help="WIDTHxHEIGHT in pixels")
    ap.add_argument("--radius-scale", type=float, default=1.0,
                    help="draw the section this many times larger (thin beams)")
    ap.add_argument("--radius", type=float, default=0.0,
                    help="section radius if the VTU carries no half widths")
    ap.add_argument("--view", default="auto",
                    help="camera direction: auto (from the principal extents of the "
                    "structure and its motion), x, y, z, -x, -y, -z or VX,VY,VZ")
    ap.add_argument("--labels", choices=("auto", "all", "none"), default="auto",
                    help="beam names at the beams (auto: up to 40 beams)")
    ap.add_argument("--no-axes", action="store_true", help="no axes with tick values")
    ap.add_argument("--no-reference", action="store_true")
    ap.add_argument("--title", default=None)
    ap.add_argument("--info", help="write field, range, camera, labels, couplings and "
                    "supports drawn as JSON here")
    args = ap.parse_args(argv)

    series = pvd_datasets(args.result_dir)
    if not series:
        fail("the .pvd lists no data sets")
    if args.step and "all" in args.step:
        chosen = list(range(len(series)))
    else:
        try:
            chosen = sorted({int(s) % len(series) for s in (args.step or ["-1"])})
        except ValueError:
            fail(f"--step {args.step}: expected integers or 'all'")
    try:
        width, height = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        fail(f"--size '{args.size}': expected WIDTHxHEIGHT")
    view = None if args.view == "auto" else fixed_view(args.view)
    out = args.out or os.path.join(
        args.result_dir if os.path.isdir(args.result_dir) else os.path.dirname(args.result_dir),
        f"render_{args.field.replace(':', '_')}.png")

    ensure_display()
    import vtk

    res = result_json(args.result_dir)
    names = [b["name"] for b in res["final_state"]] if res else []
    steps = []
    for i in chosen:
        lf, files = series[i]
        beams, extra = load_step(files)
        vals, raw = field_on_beams(beams, extra, args.field)
        steps.append((lf, beams, vals, raw, extra))
    lo = float(min(r.min() for _, _, _, r, _ in steps))
    hi = float(max(r.max() for _, _, _, r, _ in steps))
    # a constant field (e.g. the roll-up's uniform moment) still gets a readable bar
    pad = 0.0 if hi - lo > 1e-9 * max(1.0, abs(hi)) else max(1e-12, 1e-3 * abs(hi))
    lut = viridis_lut(lo - pad, hi + pad)

    # the camera fits every step of the series (not only the drawn ones) and the reference
    reference = np.concatenate([b.x - b.u for b in steps[0][1]])
    every = [read_points(files["curve"]) for _, files in series]
    all_pts = np.concatenate([reference] + [p for p, _ in every])
    motion = np.concatenate([u for _, u in every])
    radius = max([float(max(b.a2.max(), b.a3.max())) for b in steps[0][1]] + [args.radius])
    lo_b = all_pts.min(0) - radius * args.radius_scale
    hi_b = all_pts.max(0) + radius * args.radius_scale
    bounds = [float(v) for pair in zip(lo_b, hi_b) for v in pair]
    diag = float(np.linalg.norm(hi_b - lo_b)) or 1.0
    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    beam_radius = []
    for lf, beams, vals, _, _ in steps:
        for b, v in zip(beams, vals):
            a2, a3 = b.a2.copy(), b.a3.copy()
            if not (a2 > 0).all() or not (a3 > 0).all():
                a2[:] = a3[:] = args.radius or 0.005 * diag
            a2 *= args.radius_scale
            a3 *= args.radius_scale
            beam_radius.append(float(np.mean(np.maximum(a2, a3))))
            m = vtk.vtkPolyDataMapper()
            m.SetInputData(tube_polydata(b.x, b.g2, b.g3, a2, a3, v))
            m.SetLookupTable(lut)
            m.SetScalarRange(lo - pad, hi + pad)
            m.SetScalarModeToUsePointData()
            m.ScalarVisibilityOn()
            act = vtk.vtkActor()
            act.SetMapper(m)
            act.GetProperty().SetSpecular(0.3)
            act.GetProperty().SetSpecularPower(20)
            ren.AddActor(act)
            # stripe along the g2 side: the section orientation, so that twist shows
            sm = vtk.vtkPolyDataMapper()
            sm.SetInputData(line_tube(b.x + 1.0 * a2[:, None] * b.g2, 0.22 * min(a2.min(), a3.min())))
            sm.ScalarVisibilityOff()
            sa = vtk.vtkActor()
            sa.SetMapper(sm)
            sa.GetProperty().SetColor(0.85, 0.1, 0.1)
            ren.AddActor(sa)
    r_beam = float(np.median(beam_radius)) if beam_radius else 0.005 * diag
    if not args.no_reference:
        for b in steps[0][1]:
            r = float(np.mean(b.a2)) if (b.a2 > 0).all() else (args.radius or 0.005 * diag)
            rm = vtk.vtkPolyDataMapper()
            rm.SetInputData(line_tube(b.x - b.u, r * args.radius_scale, 24))
            rm.ScalarVisibilityOff()
            ra = vtk.vtkActor()
            ra.SetMapper(rm)
            ra.GetProperty().SetColor(0.78, 0.78, 0.78)
            ra.GetProperty().SetOpacity(0.6)
            ren.AddActor(ra)

    # couplings (the lines of the couplings part: position_a to position_b) and supports
    drawn_couplings, drawn_supports = [], {"moving": [], "fixed": []}
    for lf, beams, _, _, extra in steps:
        cp = extra.get("couplings")
        if cp is not None:
            ends = []
            for cell in cp["cells"]:
                xa, xb = cp["points"][cell[0]], cp["points"][cell[-1]]
                drawn_couplings.append([xa.tolist(), xb.tolist()])
                ends.extend([xa, xb])
                if np.linalg.norm(xb - xa) > 1e-12 * diag:
                    lm = vtk.vtkPolyDataMapper()
                    lm.SetInputData(line_tube(np.array([xa, xb]), 0.35 * r_beam, 8))
                    lm.ScalarVisibilityOff()
                    la = vtk.vtkActor()
                    la.SetMapper(lm)
                    la.GetProperty().SetColor(0.8, 0.1, 0.7)
                    ren.AddActor(la)
            if ends:
                sph = vtk.vtkSphereSource()
                sph.SetRadius(1.3 * r_beam)
                sph.SetThetaResolution(16)
                sph.SetPhiResolution(12)
                ren.AddActor(glyphs(np.array(ends), sph, (0.8, 0.1, 0.7)))
        nodes = extra.get("nodes")
        if res and nodes is not None and res.get("reactions"):
            where = {(int(bb), int(nn)): i for i, (bb, nn) in enumerate(
                zip(nodes["arrays"]["beam"], nodes["arrays"]["node"]))}
            for kind, keys, colour in zip(("moving", "fixed"), supports_of(res),
                                          ((1.0, 0.55, 0.0), (0.25, 0.25, 0.25))):
                p = [nodes["points"][where[k]] for k in keys if k in where]
                if p:
                    cube = vtk.vtkCubeSource()
                    for setter in (cube.SetXLength, cube.SetYLength, cube.SetZLength):
                        setter(2.5 * r_beam)
                    ren.AddActor(glyphs(np.array(p), cube, colour))
                    drawn_supports[kind].extend(np.array(p).tolist())

    # beam names
    labels = []
    last_beams = steps[-1][1]
    if args.labels == "all" or (args.labels == "auto" and len(last_beams) <= 40):
        for b in last_beams:
            name = names[b.index] if b.index < len(names) else f"beam {b.index}"
            pos = b.x[len(b.x) // 2] + 2.5 * r_beam * b.g2[len(b.x) // 2]
            t = vtk.vtkBillboardTextActor3D()
            t.SetInput(name)
            t.SetPosition(*pos)
            t.GetTextProperty().SetColor(0.05, 0.05, 0.3)
            t.GetTextProperty().SetFontSize(max(12, height // 50))
            t.GetTextProperty().BoldOn()
            t.GetTextProperty().SetBackgroundColor(1, 1, 1)
            t.GetTextProperty().SetBackgroundOpacity(0.7)
            ren.AddActor(t)
            labels.append({"name": name, "position": pos.tolist()})

    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    label = "bending moment\n|(M2, M3)|" if args.field == "bending_moment" else args.field
    bar.SetTitle(label)
    bar.SetNumberOfLabels(5)
    # enough digits that the labels of a narrow range differ
    span = (hi + pad) - (lo - pad)
    digits = 4 + max(0, int(np.ceil(np.log10(max(abs(lo), abs(hi), 1e-300) / span))))
    bar.SetLabelFormat(f"%.{min(digits, 12)}g")
    bar.UnconstrainedFontSizeOn()
    for tp in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        tp.SetColor(0.1, 0.1, 0.1)
        tp.SetFontSize(max(12, height // 45))
        tp.ShadowOff()
        tp.ItalicOff()
    bar.GetTitleTextProperty().BoldOn()
    bar.SetPosition(0.05, 0.08)
    bar.SetWidth(0.9)
    bar.SetHeight(0.8)
    bar.SetTextPositionToPrecedeScalarBar()
    bar_ren = vtk.vtkRenderer()  # the bar in its own strip, so it never covers the beams
    bar_ren.SetBackground(1, 1, 1)
    bar_ren.SetViewport(0.82, 0, 1, 1)
    bar_ren.AddViewProp(bar)
    ren.SetViewport(0, 0, 0.82, 1)
    title = args.title
    if title is None:
        lfs = ", ".join(f"{s[0]:.3g}" for s in steps)
        legend = ("grey: reference; red stripe: g2 side of the section"
                  + ("; magenta: couplings" if drawn_couplings else "")
                  + ("; orange: grips (prescribed motion)" if drawn_supports["moving"] else "")
                  + ("; dark: fixed supports" if drawn_supports["fixed"] else ""))
        title = "\n".join([f"load factor {lfs}"] + textwrap.wrap(legend, width // 11))
    txt = vtk.vtkTextActor()
    txt.SetInput(title)
    txt.GetTextProperty().SetColor(0.1, 0.1, 0.1)
    txt.GetTextProperty().SetFontSize(max(12, height // 50))
    txt.SetDisplayPosition(10, 10)
    ren.AddViewProp(txt)

    if view is None:
        v, up, view_info = view_from_motion(reference, motion)
    else:
        (v, up), view_info = view, {}
    c = 0.5 * (lo_b + hi_b)
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(*c)
    cam.SetPosition(*(c + diag * v))
    cam.SetViewUp(*up)
    ren.ResetCamera(bounds)
    cam.Zoom(1.05)
    if not args.no_axes:
        axes = vtk.vtkCubeAxesActor()
        axes.SetBounds(bounds)
        axes.SetCamera(cam)
        axes.SetFlyModeToOuterEdges()
        for i, nm in enumerate("XYZ"):
            getattr(axes, f"Set{nm}Title")(nm.lower())
            getattr(axes, f"Set{nm}LabelFormat")("%.3g")
            axes.GetTitleTextProperty(i).SetColor(0.1, 0.1, 0.1)
            axes.GetLabelTextProperty(i).SetColor(0.1, 0.1, 0.1)
            getattr(axes, f"Get{nm}AxesLinesProperty")().SetColor(0.3, 0.3, 0.3)
        axes.SetScreenSize(max(10.0, height / 60))
        ren.AddActor(axes)
    if os.environ.get("SECTIO_RENDER_FXAA"):
        ren.UseFXAAOn()

    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(width, height)
    win.AddRenderer(ren)
    win.AddRenderer(bar_ren)
    win.Render()
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.ReadFrontBufferOff()
    w2i.Update()
    pw = vtk.vtkPNGWriter()
    pw.SetFileName(out)
    pw.SetInputConnection(w2i.GetOutputPort())
    pw.Write()
    info = {"field": args.field, "range": [lo, hi], "colour_range": [lo - pad, hi + pad],
            "load_factors": [s[0] for s in steps], "image": out, "size": [width, height],
            "bounds": bounds, "view_direction": v.tolist(), "view_up": up.tolist(),
            "camera_position": list(cam.GetPosition()), "focal_point": list(cam.GetFocalPoint()),
            "labels": labels, "couplings": drawn_couplings, "supports": drawn_supports,
            "axes": not args.no_axes, **view_info}
    if args.info:
        with open(args.info, "w") as f:
            json.dump(info, f, indent=1)
    print(f"wrote {out} ({args.field} in [{lo:.6g}, {hi:.6g}])")
    return 0


if __name__ == "__main__":
    sys.exit(main())
