"""Command-line conventions of `sectio` (issue 19, point 1): --version, every option in
--help, -q prints nothing but errors, --set KEY=VALUE overrides any model key, a fresh run into a folder of an earlier one leaves none
of the earlier run's series or plots, the summary names only files that exist, load factors
that are sums of steps land on the steps' fractions and on 1.

Called by ctest as: python3 test_cli_conventions.py <sectio binary> <source dir>
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sectio, source = sys.argv[1], sys.argv[2]
failures = []

MODEL = """beams:
  - name: b
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}
    elements: 2
    order: 1
    stiffness: {EA: 100, GA2: 100, GA3: 100, GIT: 1, EI2: 1, EI3: 1}
supports:
  - {beam: b, at: start, fix: all}
loads:
  - {type: nodal, beam: b, at: end, force: [0, 0.5, 0]}
solver: {load_steps: STEPS}
output: {vtu: true}
"""


def run(args, cwd=None):
    return subprocess.run([sectio] + args, capture_output=True, text=True, timeout=600, cwd=cwd)


def expect(cond, what):
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as tmp:
    # --version: exit 0, the version on standard output; the same in result.json.
    p = run(["--version"])
    expect(p.returncode == 0 and re.fullmatch(r"sectio \d+\.\d+\.\d+\n", p.stdout),
           f"--version: exit {p.returncode}, {p.stdout!r} {p.stderr!r}")
    version = p.stdout.split()[-1] if p.stdout else "?"

    # Every option of `run` is in its --help, --stop-after-steps included.
    p = run(["run", "--help"])
    for option in ("--out", "--quiet", "--restart", "--stop-after-steps"):
        expect(option in p.stdout, f"run --help does not show {option}")

    def model(steps):
        path = os.path.join(tmp, f"m{steps}.yaml")
        with open(path, "w") as f:
            f.write(MODEL.replace("STEPS", str(steps)))
        return path

    # -q: nothing on standard output.
    out = os.path.join(tmp, "out")
    p = run(["run", model(20), "--out", out, "-q"])
    expect(p.returncode == 0, f"20 steps: exit {p.returncode}: {p.stderr}")
    expect(p.stdout == "", f"-q printed {len(p.stdout)} characters: {p.stdout[:200]!r}")
    with open(os.path.join(out, "result.json")) as f:
        r = json.load(f)
    expect(r.get("sectio_version") == version,
           f"result.json sectio_version {r.get('sectio_version')!r}, --version {version!r}")
    lf = [s["load_factor"] for s in r["steps"]]
    expect(lf == [k / 20 for k in range(1, 21)],
           f"load factors are not k/20 exactly: {[x for x in lf if x not in [k / 20 for k in range(21)]]}")
    series20 = sorted(n for n in os.listdir(out) if n.endswith(".vtu"))
    expect(len(series20) >= 20, f"20 steps wrote {len(series20)} .vtu files")
    plots = os.path.join(out, "plots")
    os.makedirs(plots)
    for n in ("load_displacement.png", "render_displacement.json", "notes.txt"):
        with open(os.path.join(plots, n), "w") as f:
            f.write("x")
    with open(os.path.join(out, "mine.txt"), "w") as f:
        f.write("a user's file")

    # A fresh 10-step run into the same folder: none of the earlier run's series or plots.
    p = run(["run", model(10), "--out", out, "-q"])
    expect(p.returncode == 0 and p.stdout == "", f"10 steps: exit {p.returncode}: {p.stderr}")
    names = set(os.listdir(out))
    stale = [n for n in series20 if n in names and re.search(r"_000(1[1-9]|20)\.vt", n)]
    expect(not stale, f"stale series files of the 20-step run: {stale}")
    with open(os.path.join(out, "sectio.pvd")) as f:
        listed = re.findall(r'file="([^"]+)"', f.read())
    expect(sorted(listed) == sorted(n for n in names if n.endswith(".vtu")),
           "the folder's .vtu files are not those of sectio.pvd")
    expect("mine.txt" in names, "a file of another name was removed")
    left = sorted(os.listdir(plots)) if os.path.isdir(plots) else []
    expect(left == ["notes.txt"], f"plots/ holds {left}, expected only notes.txt")
    with open(os.path.join(out, "result.json")) as f:
        r = json.load(f)
    lf = [s["load_factor"] for s in r["steps"]]
    expect(lf[-1] == 1.0 and lf[2] == 0.3, f"10 steps: load factors {lf}")

    # A run that fails before its first converged step: the summary names no .pvd.
    bad = model(1).replace("m1", "bad")
    with open(bad, "w") as f:
        f.write(MODEL.replace("STEPS", "1").replace("force: [0, 0.5, 0]", "force: [0, 1.0e6, 0]")
                .replace("solver: {load_steps: 1}",
                         "solver: {load_steps: 1, max_cutbacks: 1, max_iterations: 3}"))
    fout = os.path.join(tmp, "failed")
    p = run(["run", bad, "--out", fout])
    expect(p.returncode == 3, f"failing run: exit {p.returncode}: {p.stderr}")
    for path in re.findall(r"(\S+\.(?:pvd|json))", p.stdout.split("summary")[-1]):
        expect(os.path.exists(path.rstrip(",")), f"the summary names {path}, which does not exist")

    # --set KEY=VALUE overrides any model key; bad ones are located at the override.
    sweep = os.path.join(tmp, "sweep")
    p = run(["run", model(10), "--out", sweep, "-q", "--set", "solver.load_steps=4",
             "--set", "beams[0].elements=3", "--set", "loads[0].force=[0, 0.25, 0]"])
    expect(p.returncode == 0, f"--set: exit {p.returncode}: {p.stderr}")
    with open(os.path.join(sweep, "result.json")) as f:
        r = json.load(f)
    expect([s["load_factor"] for s in r["steps"]] == [0.25, 0.5, 0.75, 1.0],
           f"--set solver.load_steps=4: load factors {[s['load_factor'] for s in r['steps']]}")
    expect(len(r["final_state"][0]["nodes"]) == 4,
           f"--set beams[0].elements=3: {len(r['final_state'][0]['nodes'])} nodes")
    p = run(["run", model(10), "--out", sweep, "-q", "--restart", "--set", "solver.load_steps=4",
             "--set", "beams[0].elements=3", "--set", "loads[0].force=[0, 0.25, 0]"])
    expect(p.returncode == 0, f"--restart with the same --set: exit {p.returncode}: {p.stderr}")
    p = run(["run", model(10), "--out", sweep, "-q", "--restart", "--set", "solver.load_steps=5"])
    expect(p.returncode == 2 and "--set" in p.stderr,
           f"--restart with other --set values: exit {p.returncode}: {p.stderr}")
    # A key under a map the file does not have: the map is created on the way.
    nomap = os.path.join(tmp, "nomap")
    p = run(["run", model(2), "--out", nomap, "-q", "--set", "output.vtu=false"])
    expect(p.returncode == 0 and os.path.exists(os.path.join(nomap, "result.json"))
           and not os.path.exists(os.path.join(nomap, "sectio.pvd")),
           f"--set output.vtu=false without an output block: exit {p.returncode}: {p.stderr}")
    # The restart fingerprint covers the data a model reads: a changed spline CSV is another
    # model, and --restart refuses it like an edited model file.
    spline_dir = os.path.join(tmp, "spline")
    os.makedirs(spline_dir)
    def write_samples(scale):
        with open(os.path.join(spline_dir, "phi.csv"), "w") as f:
            f.write("x, Phi\n" + "".join(f"{0.2 + 0.1 * i:.3f}, {scale * math.exp(-(0.2 + 0.1 * i)):.17g}\n"
                                        for i in range(60)))
    write_samples(1.0e-3)
    with open(os.path.join(spline_dir, "spline.yaml"), "w") as f:
        f.write(MODEL.replace("STEPS", "2").replace("  - {beam: b, at: start, fix: all}\n",
                "  - {beam: b, at: start, fix: all}\n  - {beam: c, at: start, fix: all}\n"
                "  - {beam: c, at: end, fix: all}\n")
                .replace("supports:", "  - name: c\n    geometry: {type: line, start: [0, 0.5, 0], "
                         "end: [1, 0.5, 0]}\n    elements: 2\n    order: 1\n    section: {shape: circle, "
                         "radius: 0.05}\n    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}\nsupports:", 1)
                + "interactions:\n  - between: [b, c]\n    potential: {type: spline, file: phi.csv, x_reg: 0.2}\n"
                  "    ssip: quadrature\n    resolution: 1\n    density: 1.0\n"
                  "    section: {shape: circle, radius: 0.05}\n")
    sp_out = os.path.join(spline_dir, "out")
    p = run(["run", "spline.yaml", "--out", sp_out, "-q", "--stop-after-steps", "1"], cwd=spline_dir)
    expect(p.returncode == 5, f"spline model, --stop-after-steps 1: exit {p.returncode}: {p.stderr}")
    write_samples(2.0e-3)
    p = run(["run", "spline.yaml", "--out", sp_out, "-q", "--restart"], cwd=spline_dir)
    expect(p.returncode == 2 and "spline file it reads) changed since the run" in p.stderr,
           f"--restart after the spline CSV changed: exit {p.returncode}: {p.stderr}")
    write_samples(1.0e-3)
    p = run(["run", "spline.yaml", "--out", sp_out, "-q", "--restart"], cwd=spline_dir)
    expect(p.returncode == 0, f"--restart with the same CSV: exit {p.returncode}: {p.stderr}")
    for spec, needle in [("solver.load_steps=abc", "--set solver.load_steps=abc: solver.load_steps: expected an integer"),
                         ("solver.load_step=3", "--set solver.load_step=3: solver.load_step: unknown key"),
                         ("beams[4].elements=3", "has no entry [4]"),
                         ("solver", "expected KEY=VALUE"),
                         ("solver.load_steps=[1", "VALUE is not YAML")]:
        p = run(["run", model(10), "--out", os.path.join(tmp, "bad_set"), "-q", "--set", spec])
        expect(p.returncode == 2 and needle in p.stderr and p.stderr.count("\n") == 1,
               f"--set {spec}: exit {p.returncode}, {p.stderr!r}, expected {needle!r}")
    expect(not os.path.exists(os.path.join(tmp, "bad_set")), "a bad --set created the output folder")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("command-line conventions: all checks passed")
