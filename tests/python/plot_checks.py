"""Helpers of the `sectio plot` tests (test_plot_series.py, test_plot_views.py): the tiny
models they run and the comparisons they make."""
import csv
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

BOX = (0.8, 0.4, 0.05)  # the generated network's box


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    return r


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    head = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {h: data[:, i] for i, h in enumerate(head)}


def close(got, want, tol, what):
    got, want = np.asarray(got, float), np.asarray(want, float)
    if got.shape != want.shape:
        fail(f"{what}: shape {got.shape} vs {want.shape}")
    scale = max(1.0, float(np.abs(want).max())) if want.size else 1.0
    err = float(np.abs(got - want).max()) if want.size else 0.0
    if not err <= tol * scale:
        fail(f"{what}: off by {err:.3e} (tolerance {tol:.1e} x {scale:.3g})\n got {got}\n want {want}")
    return err


def vtu_nodes(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    pd = g.GetPointData()
    a = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    a["points"] = vtk_to_numpy(g.GetPoints().GetData())
    return a


def arguments(doc):
    """(sectio binary, source dir, environment with SECTIO_TOOLS_DIR) from the command line
    SECTIO_BINARY SOURCE_DIR; the usage and exit 2 otherwise."""
    if len(sys.argv) != 3:
        print(doc)
        sys.exit(2)
    sectio, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    return sectio, src, dict(os.environ, SECTIO_TOOLS_DIR=os.path.join(src, "python/tools"))


def plot(sectio, args, env, what):
    """`sectio plot ARGS`; fails the test unless it exits 0."""
    r = run([sectio, "plot"] + args, env=env)
    if r.returncode != 0:
        fail(f"sectio plot ({what}) failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r


def network(sectio, tmp):
    """A generated 9-fibre network (vdW, 12 penalty cross-links, 3 load steps), run into
    tmp/net. Returns (model file, result dir, result.json, model dict, grip and clamp
    nodes as (beam name, node), {step: {part: vtu}})."""
    model = os.path.join(tmp, "net.yaml")
    box = BOX
    r = run([sectio, "generate", "network", "--fibres", "12", "--box", *map(str, box),
             "--length", "0.6", "--elements", "4", "--seed", "3", "--strain", "0.02",
             "--load-steps", "3", "--out", model, "--quiet"])
    if r.returncode != 0:
        fail(f"generate failed: {r.stderr}")
    net = os.path.join(tmp, "net")
    r = run([sectio, "run", model, "--out", net, "--quiet"])
    if r.returncode != 0:
        fail(f"network run failed: {r.stderr}")
    with open(os.path.join(net, "result.json")) as f:
        res = json.load(f)
    import yaml
    with open(model) as f:
        mdl = yaml.safe_load(f)
    names = [b["name"] for b in res["final_state"]]
    grip = set()
    for p in mdl["prescribed"]:
        nn = len(res["final_state"][names.index(p["beam"])]["nodes"])
        grip.add((p["beam"], {"start": 0, "end": nn - 1}[p["at"]]))
    clamp = {(s["beam"], 0) for s in mdl["supports"] if s.get("fix") == "all"}
    if not grip or not clamp:
        fail(f"the network has grip {grip} and clamp {clamp}")
    pvd = {}
    for d in ET.parse(os.path.join(net, "sectio.pvd")).getroot().iter("DataSet"):
        step = int(d.get("file").rsplit("_", 1)[1].split(".")[0])
        pvd.setdefault(step, {})[d.get("name")] = os.path.join(net, d.get("file"))
    return model, net, res, mdl, grip, clamp, pvd


def elbow(sectio, src, tmp):
    """examples/elbow/elbow_penalty.yaml with 4 elements per arm, run into tmp/elbow."""
    out = os.path.join(tmp, "elbow")
    r = run([sectio, "run", os.path.join(src, "examples/elbow/elbow_penalty.yaml"), "--out",
             out, "--quiet", "--set", "beams[0].elements=4", "--set", "beams[1].elements=4"])
    if r.returncode != 0:
        fail(f"elbow run failed: {r.stderr}")
    with open(os.path.join(out, "result.json")) as f:
        return out, json.load(f)
