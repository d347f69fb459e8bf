"""`pip install .` and `pip wheel .` of the Python package sectio (pyproject.toml).

The compiled part is built by CMake, from the project's one build description: the target
_sectio of python/CMakeLists.txt (with the library it links), configured in a private build
folder below the setuptools build folder with tests and benchmarks off; the pure-Python part
is python/sectio/. Offline with Debian 12's packages (docs/python.md):

    python3 -m venv --system-site-packages venv
    venv/bin/pip install --no-build-isolation --no-index .

Environment:
    SECTIO_CMAKE_BUILD_DIR  an existing, configured CMake build tree of this project (e.g.
                            build/): its _sectio target is brought up to date and copied,
                            nothing configured anew (the packaging ctest uses its own tree).
    SECTIO_PIP_BUILD_BASE   setuptools' build folder (default build-pip/ in the source tree,
                            not build/, which is the CMake tree of scripts/setup.sh).
    CMAKE_BUILD_PARALLEL_LEVEL  parallel compile jobs (default: all cores).
    SECTIO_CMAKE            the cmake program (default: cmake on PATH).
A compiler launcher: ccache if it is on PATH (unless CMAKE_CXX_COMPILER_LAUNCHER is set).
"""
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
BUILD_BASE = os.environ.get("SECTIO_PIP_BUILD_BASE") or str(ROOT / "build-pip")
os.makedirs(BUILD_BASE, exist_ok=True)  # egg_info's egg_base must exist


def project_version():
    """The version of CMakeLists.txt's project() (one place for C++ and Python)."""
    m = re.search(r"project\(sectio\s+VERSION\s+([0-9.]+)", (ROOT / "CMakeLists.txt").read_text())
    if not m:
        raise RuntimeError("no 'project(sectio VERSION x.y.z' in CMakeLists.txt")
    return m.group(1)


def run(cmd, **kw):
    print("sectio build:", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run([str(c) for c in cmd], check=True, **kw)


class CMakeBuild(build_ext):
    """Builds the extension sectio._sectio with CMake instead of setuptools' compiler."""

    def build_extension(self, ext):
        cmake = os.environ.get("SECTIO_CMAKE") or shutil.which("cmake")
        if not cmake:
            raise RuntimeError("cmake is not on PATH (Debian: apt install cmake; scripts/setup.sh)")
        reuse = os.environ.get("SECTIO_CMAKE_BUILD_DIR")
        if reuse:
            build = Path(reuse).resolve()
            if not (build / "CMakeCache.txt").is_file():
                raise RuntimeError(f"SECTIO_CMAKE_BUILD_DIR={reuse} is not a configured CMake "
                                   "build tree (no CMakeCache.txt)")
        else:
            build = Path(self.build_temp).resolve() / "cmake"
            args = [cmake, "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                    "-DSECTIO_BUILD_TESTS=OFF", "-DSECTIO_BUILD_BENCHMARKS=OFF",
                    "-DSECTIO_BUILD_PYTHON=ON", f"-DSECTIO_PYTHON_EXECUTABLE={sys.executable}"]
            if shutil.which("ninja") and not (build / "CMakeCache.txt").exists():
                args += ["-G", "Ninja"]
            if shutil.which("ccache") and "CMAKE_CXX_COMPILER_LAUNCHER" not in os.environ:
                args.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
            run(args)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        run([cmake, "--build", build, "--target", "_sectio", "--parallel", jobs])
        built = build / "python" / "sectio" / ("_sectio" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.is_file():
            found = sorted(p.name for p in (build / "python" / "sectio").glob("_sectio*"))
            raise RuntimeError(f"{built} was not built (found {found}): the build tree is for "
                               f"another Python than {sys.executable}")
        dest = Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, dest)


setup(
    version=project_version(),
    packages=["sectio"],
    package_dir={"sectio": "python/sectio"},
    ext_modules=[Extension("sectio._sectio", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": BUILD_BASE}, "egg_info": {"egg_base": BUILD_BASE}},
    zip_safe=False,
)
