#!/usr/bin/python3
"""`sectio plot` and python/tools/sectio_render.py on the built-in roll-up example.

Usage: test_plot_render.py SECTIO_BINARY SOURCE_DIR   (exit 0 = pass)

Checks:
- sectio plot writes load_displacement/convergence/energy PNGs: valid PNG signature, the
  expected size (6.4 x 4.8 in at 100 dpi = 640 x 480), not blank (pixel variance);
- the load-displacement table follows the closed-form roll-up: the free end of a cantilever
  under end moment lambda M0 (M0 = 2 pi EI / L) lies on a circle of radius L/(2 pi lambda),
  u = (sin(k L)/k - L, (1 - cos(k L))/k, 0), k = 2 pi lambda / L, within 2e-3 L;
- the VTU curve carries half widths equal to the section radius (0.1, within 1e-9);
- the render coloured by bending moment (through `sectio plot --render`) is a valid,
  non-blank 1200 x 900 PNG whose colour range equals min/max |(M2, M3)| of result.json's
  Gauss points (relative 1e-9), and which shows the colour the map gives that value (the
  roll-up moment is uniform: the tube pixels carry the colour of the middle of the map);
  its camera looks along z (the roll-up is planar) and its box holds every step, not only
  the drawn last one (the arc near load factor 0.37 reaches y = 7.25, the last circle 3.18;
  within 0.02 L of the closed form).
Rendering is reported as skipped only when there is no display and no xvfb-run.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def read_png(path, size):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    w, h = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    if (w, h) != size:
        fail(f"{path} is {w}x{h}, expected {size[0]}x{size[1]}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    img = plt.imread(path)[:, :, :3].astype(float)
    if img.std() < 0.02:
        fail(f"{path} looks blank (pixel standard deviation {img.std():.4f})")
    return img


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    sectio, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="sectio_plot_") as tmp:
        run = os.path.join(tmp, "run")
        r = subprocess.run([sectio, "run", os.path.join(src, "examples/rollup/rollup.yaml"),
                            "--out", run, "--quiet"], capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"sectio run failed ({r.returncode}): {r.stderr}")
        with open(os.path.join(run, "result.json")) as f:
            res = json.load(f)

        # plots, and the render through `sectio plot --render`
        plots = os.path.join(tmp, "plots")
        env = dict(os.environ, SECTIO_TOOLS_DIR=os.path.join(src, "python/tools"))
        can_render = bool(os.environ.get("DISPLAY")) or shutil.which("xvfb-run") is not None
        r = subprocess.run([sectio, "plot", run, "--out", plots, "--render", "bending_moment"],
                           capture_output=True, text=True, env=env)
        if r.returncode == 77 and not can_render:
            print("render skipped: no display and no xvfb-run")
            rendered = False
        elif r.returncode != 0:
            fail(f"sectio plot failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
        else:
            rendered = True
        for name in ("load_displacement", "convergence", "energy"):
            read_png(os.path.join(plots, name + ".png"), (640, 480))

        # load-displacement table vs the closed form (tip node, every written step)
        L = 10.0
        rows = np.loadtxt(os.path.join(plots, "load_displacement.csv"), delimiter=",",
                          comments="#", skiprows=2)
        if len(rows) != len(res["steps"]) + 1:
            fail(f"load_displacement.csv has {len(rows)} rows, expected {len(res['steps']) + 1}")
        worst = 0.0
        for lam, ux, uy, uz, _ in rows:
            k = 2 * math.pi * lam / L
            exact = (np.array([0.0, 0.0, 0.0]) if lam == 0 else
                     np.array([math.sin(k * L) / k - L, (1 - math.cos(k * L)) / k, 0.0]))
            worst = max(worst, float(np.linalg.norm(np.array([ux, uy, uz]) - exact)) / L)
        if worst > 2e-3:
            fail(f"tip displacement off the closed-form roll-up by {worst:.2e} L")

        # VTU: section half widths on the curve (circle of radius 0.1)
        # (VTK's own reader: ASCII, binary and compressed VTU alike)
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
        last = sorted(f for f in os.listdir(run) if f.startswith("sectio_curve_"))[-1]
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(run, last))
        reader.Update()
        pd = reader.GetOutput().GetPointData()
        arrays = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)).astype(float)
                  for i in range(pd.GetNumberOfArrays())}
        for name in ("half_width2", "half_width3"):
            if name not in arrays or np.abs(arrays[name] - 0.1).max() > 1e-9:
                fail(f"curve {name} should be the radius 0.1")
        if not os.path.isfile(os.path.join(run, last.replace("_curve_", "_surface_"))):
            fail("no section surface file next to " + last)

        if rendered:
            img = read_png(os.path.join(plots, "render_bending_moment.png"), (1200, 900))
            with open(os.path.join(plots, "render_bending_moment.json")) as f:
                info = json.load(f)
            M = np.array([gp["M"] for b in res["final_state"] for gp in b["gauss_points"]])
            m = np.hypot(M[:, 1], M[:, 2])
            for got, want in zip(info["range"], (m.min(), m.max())):
                if abs(got - want) > 1e-9 * abs(want):
                    fail(f"render colour range {info['range']} vs result.json [{m.min()}, {m.max()}]")
            # uniform moment: the tube has the colour of the middle of the (viridis) map;
            # shading scales brightness, so compare colour directions
            mid = np.array([0.128, 0.567, 0.551])
            plot_area = img[:, : int(0.8 * img.shape[1])]
            norm = np.linalg.norm(plot_area, axis=2) + 1e-12
            cosine = (plot_area @ mid) / norm / np.linalg.norm(mid)
            frac = float(np.mean((cosine > 0.995) & (norm > 0.2)))
            if frac < 0.002:
                fail(f"the render shows too little of the moment's colour ({frac:.4f} of pixels)")
            # the camera: the roll-up stays in the xy plane, so it looks along z (tilted by
            # 20 degrees), and its box holds every step, not only the drawn last one (the
            # circle of radius L / pi at load factor 1 reaches y = 2 L / (2 pi) = 3.18): the
            # arc of angle t = 2 pi lambda and radius R = L / t reaches y = R (1 - cos t)
            # (t < pi) or 2 R, highest near t = 2.33 (y = 7.25), plus the radius 0.1
            v = np.array(info["view_direction"])
            if abs(v[2]) < np.cos(np.radians(21)) or info["out_of_plane"]:
                fail(f"the roll-up is seen from {v}, not along z")
            t = [2 * math.pi * s["load_factor"] for s in res["steps"]]
            y_max = max(L / a * (1 - math.cos(a)) if a < math.pi else 2 * L / a for a in t)
            y_top = info["bounds"][3]
            if abs(y_top - (y_max + 0.1)) > 0.02 * L:
                fail(f"the camera box ends at y = {y_top}, the highest step reaches "
                     f"{y_max + 0.1:.4f}")
            print(f"render: range [{info['range'][0]:.9g}, {info['range'][1]:.9g}], "
                  f"{frac:.3%} of the picture in the moment's colour")
    dt = time.time() - t0
    print(f"OK: plots and render of the roll-up; tip vs closed form {worst:.2e} L; {dt:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
