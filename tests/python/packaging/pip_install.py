"""The packaging test (ctest packaging.pip_install, label "packaging"; issue 19.3).

    pip_install.py SOURCE_DIR [CMAKE_BUILD_DIR | --fresh]

Offline, with Debian 12's python3-venv, python3-pip, python3-setuptools, python3-wheel and
pybind11-dev: into fresh `python3 -m venv --system-site-packages` venvs (numpy from the
system), `pip wheel --no-build-isolation --no-index .` builds a wheel and
`pip install --no-build-isolation --no-index .` installs the package; from each venv,
outside the source tree and without PYTHONPATH, `import sectio` loads the installed copy and
runs a model whose answer is known in closed form. The source tree is left as it was.

CMAKE_BUILD_DIR (what ctest passes): setup.py reuses that configured tree's _sectio target
(SECTIO_CMAKE_BUILD_DIR), so the test costs pip and venv time only. --fresh: setup.py
configures and builds a private CMake tree as a plain `pip install .` does (ccache if on
PATH), to time that path (docs/python.md has the numbers).
"""
import os
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

PYTHON = "/usr/bin/python3"  # Debian's interpreter (numpy, vtk); the venvs are made from it

SCRIPT = r"""
import os, sys
import sectio
here = os.path.realpath(sectio.__file__)
assert here.startswith(os.path.realpath(sys.prefix)), (here, sys.prefix)
assert "site-packages" in here, here
assert sectio.__version__ == sys.argv[1], (sectio.__version__, sys.argv[1])
d = {
    "beams": [{"name": "b", "geometry": {"type": "line", "start": [0, 0, 0], "end": [1, 0, 0]},
               "elements": 2, "order": 3, "stiffness": {"EA": 1, "GA2": 1, "GA3": 1, "GIT": 1,
                                                        "EI2": 1, "EI3": 1}}],
    "supports": [{"beam": "b", "at": "start", "fix": "all"}],
    "loads": [{"type": "nodal", "beam": "b", "at": "end", "force": [0, 0, 1e-6]}],
    "solver": {"load_steps": 2},
    "output": {"vtu": False}}
r = sectio.Model.from_dict(d).run(keep_states=True)
assert r.converged
# small load; cubic elements hold the Timoshenko solution P L^3 / (3 EI) + P L / GA
w = r.beams["b"].displacements[-1, 2]
assert abs(w - 1e-6 * (1 / 3 + 1)) < 1e-9, w
assert [s.step for s in r.states] == [1, 2]
assert abs(r.step(1).beams.b.displacements[-1, 2] - w / 2) < 1e-9
print("ok", here)
"""


def run(cmd, env, cwd, what):
    t = time.monotonic()
    p = subprocess.run([str(c) for c in cmd], env=env, cwd=str(cwd), capture_output=True,
                       text=True, timeout=1500)
    seconds = time.monotonic() - t
    if p.returncode != 0:
        sys.exit(f"FAILED: {what} (exit {p.returncode}):\n{' '.join(map(str, cmd))}\n"
                 f"{p.stdout[-6000:]}\n{p.stderr[-6000:]}")
    print(f"{what}: {seconds:.1f} s")
    return p.stdout


def venv(path, env, cwd):
    run([PYTHON, "-m", "venv", "--system-site-packages", path], env, cwd, f"venv {path.name}")
    return path / "bin" / "python"


def tree(source):
    """Top-level entries and python/sectio/ entries of the source tree (what pip may litter)."""
    return ({p.name for p in source.iterdir()} |
            {"python/sectio/" + p.name for p in (source / "python" / "sectio").iterdir()} |
            {"python/" + p.name for p in (source / "python").iterdir()})


def main():
    source = Path(sys.argv[1]).resolve()
    fresh = len(sys.argv) > 2 and sys.argv[2] == "--fresh"
    version = (source / "CMakeLists.txt").read_text().split("project(sectio VERSION ")[1]
    version = version.split()[0].rstrip(")")
    before = tree(source)
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="sectio-pip-") as tmp:
        tmp = Path(tmp)
        env = {k: v for k, v in os.environ.items()
               if k not in ("PYTHONPATH", "PYTHONHOME", "SECTIO_CMAKE_BUILD_DIR")}
        env.update(PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INPUT="1", PIP_NO_INDEX="1",
                   PIP_NO_CACHE_DIR="1", SECTIO_PIP_BUILD_BASE=str(tmp / "setuptools"),
                   PYTHONDONTWRITEBYTECODE="1")
        if not fresh:
            env["SECTIO_CMAKE_BUILD_DIR"] = str(Path(sys.argv[2]).resolve())
        # An unreachable proxy: any download attempt fails instead of going online.
        env.update(http_proxy="http://127.0.0.1:9", https_proxy="http://127.0.0.1:9")

        py = venv(tmp / "venv_wheel", env, tmp)
        run([py, "-m", "pip", "wheel", "--no-build-isolation", "--no-index", "--no-deps",
             "-w", tmp / "wheels", source], env, source, "pip wheel")
        wheels = list((tmp / "wheels").glob("*.whl"))
        assert len(wheels) == 1, wheels
        assert wheels[0].name.startswith(f"sectio-{version}-cp3"), wheels[0].name
        assert "none-any" not in wheels[0].name, wheels[0].name  # a platform wheel
        with zipfile.ZipFile(wheels[0]) as z:
            names = z.namelist()
            meta = z.read(f"sectio-{version}.dist-info/METADATA").decode()
        for f in ("sectio/__init__.py", "sectio/_yaml.py", "sectio/_errors.py"):
            assert f in names, (f, names)
        assert any(n.startswith("sectio/_sectio.cpython-") and n.endswith(".so")
                   for n in names), names
        assert f"Version: {version}" in meta and "Requires-Dist: numpy" in meta, meta
        run([py, "-m", "pip", "install", "--no-index", wheels[0]], env, tmp, "pip install wheel")
        print(run([py, "-c", SCRIPT, version], env, tmp, "import and run (wheel)").strip())

        py = venv(tmp / "venv_source", env, tmp)
        run([py, "-m", "pip", "install", "--no-build-isolation", "--no-index", source], env,
            source, "pip install .")
        print(run([py, "-c", SCRIPT, version], env, tmp, "import and run (pip install .)").strip())
        out = run([py, "-m", "pip", "show", "sectio"], env, tmp, "pip show")
        assert f"Version: {version}" in out, out
    left = tree(source) - before
    assert not left, f"pip left {sorted(left)} in the source tree"
    print(f"packaging test: {time.monotonic() - start:.1f} s "
          f"({'fresh CMake build' if fresh else 'reusing ' + sys.argv[2]})")


if __name__ == "__main__":
    main()
