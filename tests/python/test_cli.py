"""End-to-end checks of `sectio run`: bad input fails cleanly (exit 2, file:line: key in the
message, nothing written); a Newton failure exits 3 and keeps every converged step; the
built-in example converges and writes result.json.

Called by ctest as: python3 test_cli.py <sectio binary> <source dir>
"""
import json
import os
import subprocess
import sys
import tempfile

sectio, source = sys.argv[1], sys.argv[2]
failures = []

GOOD = """beams:
  - name: b
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}
    elements: 2
    order: 1
    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}
supports:
  - {beam: b, at: start, fix: all}
loads:
  - {type: nodal, beam: b, at: end, force: [0, 0.01, 0]}
"""

# (name, model text, expected line, expected key fragment)
BAD = [
    ("unknown key", GOOD.replace("order: 1", "ordre: 1"), 5, "ordre"),
    ("missing key", GOOD.replace("    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}\n", ""), 2, "geometry"),
    ("wrong type", GOOD.replace("elements: 2", "elements: two"), 4, "elements"),
    ("negative stiffness", GOOD.replace("EI2: 1", "EI2: -1"), 6, "EI2"),
    ("zero length", GOOD.replace("end: [1, 0, 0]", "end: [0, 0, 0]"), 3, "geometry"),
    ("missing node", GOOD.replace("at: start", "at: 7"), 8, "at"),
    ("missing beam", GOOD.replace("{beam: b, at: start", "{beam: c, at: start"), 8, "beam"),
    ("nan", GOOD.replace("0.01", ".nan"), 10, "force"),
]


def run(args, cwd):
    return subprocess.run([sectio] + args, cwd=cwd, capture_output=True, text=True, timeout=600)


with tempfile.TemporaryDirectory() as tmp:
    for name, text, line, key in BAD:
        path = os.path.join(tmp, "model.yaml")
        with open(path, "w") as f:
            f.write(text)
        out = os.path.join(tmp, "out_" + name.replace(" ", "_"))
        p = run(["run", path, "--out", out], tmp)
        msg = p.stderr
        if p.returncode != 2:
            failures.append(f"{name}: exit status {p.returncode}, expected 2 ({msg.strip()})")
        if f"model.yaml:{line}:" not in msg:
            failures.append(f"{name}: message lacks 'model.yaml:{line}:': {msg.strip()}")
        if key not in msg:
            failures.append(f"{name}: message lacks key '{key}': {msg.strip()}")
        if os.path.exists(out):
            failures.append(f"{name}: output directory was created despite bad input")

    # Garbage and empty files.
    for name, data in (("binary", bytes(range(256)) * 4), ("empty", b"")):
        path = os.path.join(tmp, name + ".yaml")
        with open(path, "wb") as f:
            f.write(data)
        p = run(["run", path, "--out", os.path.join(tmp, "o")], tmp)
        if p.returncode != 2 or name + ".yaml" not in p.stderr:
            failures.append(f"{name}: exit {p.returncode}, stderr {p.stderr.strip()!r}")
    p = run(["run", os.path.join(tmp, "missing.yaml")], tmp)
    if p.returncode != 2 or "missing.yaml" not in p.stderr:
        failures.append(f"missing file: exit {p.returncode}, {p.stderr.strip()!r}")

    # Newton failure past a limit point: exit 3, converged steps kept.
    out = os.path.join(tmp, "arch")
    p = run(["run", os.path.join(source, "examples/failure/shallow_arch_limit.yaml"),
             "--out", out, "--quiet"], tmp)
    if p.returncode != 3:
        failures.append(f"arch: exit {p.returncode}, expected 3")
    else:
        with open(os.path.join(out, "result.json")) as f:
            res = json.load(f)
        if res["status"] != "failed" or len(res["steps"]) < 3:
            failures.append(f"arch: status {res['status']}, {len(res['steps'])} steps")
        if "Largest residuals" not in res["message"] or "Largest residuals" not in p.stderr:
            failures.append("arch: failure message does not name the largest residuals")
        last = res["steps"][-1]["step"]
        with open(os.path.join(out, "sectio.pvd")) as f:
            pvd = f.read()
        if f"_{last:05d}.vtu" not in pvd:
            failures.append(f"arch: last converged step {last} not in the .pvd")
        if any(n.endswith(".tmp") for n in os.listdir(out)):
            failures.append("arch: temporary files left behind")

    # The built-in example.
    out = os.path.join(tmp, "rollup")
    p = run(["run", os.path.join(source, "examples/rollup/rollup.yaml"), "--out", out], tmp)
    if p.returncode != 0 or "converged" not in p.stdout:
        failures.append(f"rollup: exit {p.returncode}: {p.stderr.strip()}")
    else:
        with open(os.path.join(out, "result.json")) as f:
            res = json.load(f)
        tip = res["final_state"][0]["nodes"][-1]["position"] if "nodes" in res["final_state"][0] \
            else None
        if res["status"] != "converged" or len(res["steps"]) != 10:
            failures.append("rollup: result.json status/steps wrong")
        if tip is not None and max(abs(c) for c in tip) > 1e-3:
            failures.append(f"rollup: tip {tip} not back at the origin")
        # Quadratic convergence is visible in the log: the first step's final residuals (it
        # has no predictor history; with it the later steps of the roll-up, whose exact
        # solution the extrapolation predicts, may need no iteration at all: issue 16.4).
        norms = res["steps"][0]["residual_norms"]
        if not (len(norms) >= 3 and norms[-2] < 1e-4 and norms[-1] < 1e-9):
            failures.append(f"rollup: first step's last residual norms {norms[-3:]}")
        if not res["steps"][-1]["residual_norms"][-1] < 1e-9:
            failures.append(f"rollup: last step ends at {res['steps'][-1]['residual_norms']}")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("ok: bad input, Newton failure and the built-in example behave as documented")
