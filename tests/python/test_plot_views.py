#!/usr/bin/python3
"""Renders of `sectio plot --render`: what is drawn, read back from render_FIELD.json and
checked against result.json and VTK's reader of the series.

Usage: test_plot_views.py SECTIO_BINARY SOURCE_DIR   (exit 0 = pass; also when skipped:
no display and no xvfb-run)

- the generated 9-fibre network (plot_checks.network) coloured by the interaction's
  energy_density: the colour range is min/max of result.json's interaction points (1e-12),
  the camera bounds are the bounding box of every step's curve and of the reference, padded
  by the fibre radius (1e-12), the orange grip and dark clamp glyphs sit at the supported
  nodes of the last step's VTU, one magenta line per cross-link from position_a to
  position_b (1e-12), the labels are the beam names;
- the elbow (plot_checks.elbow) under its out-of-plane tip load: the principal motion is
  along z and the camera sees more than half of it (sqrt(1 - (v . m)^2) > 0.5), the labels
  are arm1, arm2, the joint is drawn at its position_a/position_b; the picture is a
  1200 x 900 PNG that is not blank.
"""
import json
import os
import shutil
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import arguments, close, elbow, fail, network, plot, vtu_nodes  # noqa: E402


def main():
    sectio, src, env = arguments(__doc__)
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run") is None:
        print("skipped: no display and no xvfb-run")
        return 0
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="sectio_views_") as tmp:
        model, net, res, mdl, grip, clamp, pvd = network(sectio, tmp)
        names = [b["name"] for b in res["final_state"]]
        steps = res["steps"]
        plots = os.path.join(tmp, "net_plots")
        plot(sectio, [net, "--out", plots, "--render", "energy_density"], env, "network render")
        with open(os.path.join(plots, "render_energy_density.json")) as f:
            info = json.load(f)
        e = [p["energy_density"] for i in res["interactions"] for p in i["points"]]
        close(info["range"], [min(e), max(e)], 1e-12, "energy_density colour range")
        # camera bounds: every step's curve and the reference, padded by the radius
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
        pts = []
        for step in sorted(pvd):
            rd = vtk.vtkXMLUnstructuredGridReader()
            rd.SetFileName(pvd[step]["curve"])
            rd.Update()
            g = rd.GetOutput()
            p = vtk_to_numpy(g.GetPoints().GetData())
            pts += [p, p - vtk_to_numpy(g.GetPointData().GetArray("displacement"))]
        pts = np.concatenate(pts)
        rad = 0.005
        want = [v for lo, hi in zip(pts.min(0) - rad, pts.max(0) + rad) for v in (lo, hi)]
        close(info["bounds"], want, 1e-12, "render bounds")
        last = vtu_nodes(pvd[steps[-1]["step"]]["nodes"])
        where = {(names[int(b)], int(n)): last["points"][i]
                 for i, (b, n) in enumerate(zip(last["beam"], last["node"]))}
        close(sorted(map(tuple, info["supports"]["moving"])),
              sorted(tuple(where[k]) for k in grip), 1e-15, "grip glyphs")
        close(sorted(map(tuple, info["supports"]["fixed"])),
              sorted(tuple(where[k]) for k in clamp), 1e-15, "clamp glyphs")
        want = sorted((tuple(c["position_a"]), tuple(c["position_b"]))
                      for c in res["couplings"])
        got = sorted((tuple(a), tuple(b)) for a, b in info["couplings"])
        close(got, want, 1e-12, "coupling lines")
        if [lab["name"] for lab in info["labels"]] != names:
            fail(f"labels {info['labels']} vs beams {names}")

        elbow_dir, eres = elbow(sectio, src, tmp)
        ep = os.path.join(tmp, "elbow_plots")
        plot(sectio, [elbow_dir, "--out", ep, "--render", "bending_moment"], env, "elbow render")
        with open(os.path.join(ep, "render_bending_moment.json")) as f:
            info = json.load(f)
        v, m = np.array(info["view_direction"]), np.array(info["motion_direction"])
        if abs(m[2]) < 0.9:
            fail(f"the elbow's principal motion {m} should be out of plane (z)")
        seen = float(np.sqrt(1 - (v @ m) ** 2))
        if seen < 0.5:
            fail(f"the camera {v} sees only {seen:.2f} of the out-of-plane motion")
        if [lab["name"] for lab in info["labels"]] != ["arm1", "arm2"]:
            fail(f"elbow labels {info['labels']}")
        c = eres["couplings"][0]
        close(info["couplings"], [[c["position_a"], c["position_b"]]], 1e-12, "joint")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        img = plt.imread(os.path.join(ep, "render_bending_moment.png"))
        if img.shape[:2] != (900, 1200) or img[:, :, :3].std() < 0.02:
            fail(f"the elbow render is {img.shape} with pixel deviation {img[:, :, :3].std():.3f}")
    print(f"OK: renders draw the bounds, supports, couplings and labels of the results; "
          f"{time.time() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
