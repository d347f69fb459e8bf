#!/usr/bin/python3
"""`sectio plot`: the --force choices, the energy split of a dynamic run, bad options.

Usage: test_plot_choices.py SECTIO_BINARY SOURCE_DIR   (exit 0 = pass)

- the elbow (plot_checks.elbow: penalty coupling, clamp, out-of-plane tip load):
  --force joint:z --against load_factor is the coupling's force z per step (exact); the
  default force is the clamp's norm against the norm of the tip displacement (--node
  default); the elastic energy at the end equals sum over Gauss points of
  w (F . Gamma + M . Omega) / 2 (linear material, straight reference; 1e-12);
- a dynamic run (two fibres with adhesion, 4 time steps of examples/dynamic_adhesion):
  energy.csv has the kinetic energy of steps[k].dynamics, total = internal + kinetic,
  elastic + interaction = internal (1e-12 relative), tracked.csv the tracked displacements;
- bad options (--force unknown, :along without a grip, grip without one, --area -1,
  --dpi 0, --against foo) exit 2 with one message naming the option; `sectio plot --help`
  lists every option.
"""
import json
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import arguments, close, elbow, fail, plot, read_csv, run  # noqa: E402


def main():
    sectio, src, env = arguments(__doc__)
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="sectio_plot_choices_") as tmp:
        # ---------------------------------------------------------------- elbow
        elbow_dir, eres = elbow(sectio, src, tmp)
        ep = os.path.join(tmp, "elbow_plots")
        plot(sectio, [elbow_dir, "--out", ep, "--force", "joint:z", "--against",
                      "load_factor"], env, "elbow")
        fd = read_csv(os.path.join(ep, "force_displacement.csv"))
        close(fd["load_factor"], [s["load_factor"] for s in eres["steps"]], 0, "load factors")
        close(fd["force"], [s["couplings"][0]["force"][2] for s in eres["steps"]], 0,
              "coupling force z")
        ep2 = os.path.join(tmp, "elbow_default")
        plot(sectio, [elbow_dir, "--out", ep2], env, "elbow, defaults")
        fd = read_csv(os.path.join(ep2, "force_displacement.csv"))
        close(fd["force"], [np.linalg.norm(s["reactions"][0]["force"]) for s in eres["steps"]],
              1e-15, "clamp force norm")
        tip = eres["final_state"][0]["nodes"][-1]["displacement"]
        close(fd["displacement"][-1], np.linalg.norm(tip), 1e-15, "tip displacement norm")
        # elastic energy from the Gauss points (linear material, straight reference)
        w = 0.0
        for b in eres["final_state"]:
            for gp in b["gauss_points"]:
                # (Gamma, Omega: the strains, zero in the straight reference)
                w += 0.5 * gp["weight"] * (np.dot(gp["F"], gp["Gamma"]) +
                                           np.dot(gp["M"], gp["Omega"]))
        close(eres["steps"][-1]["elastic_energy"], w, 1e-12, "elastic energy from Gauss points")
        # ---------------------------------------------------------------- dynamics
        dyn = os.path.join(tmp, "dyn")
        r = run([sectio, "run", os.path.join(src, "examples/dynamic_adhesion/adhesion_dynamic.yaml"),
                 "--out", dyn, "--quiet", "--set", "dynamics.end_time=0.004", "--set",
                 "dynamics.time_step=0.001", "--set", "beams[0].elements=6", "--set",
                 "beams[1].elements=6", "--set", "output.every=1", "--set",
                 "output.track=[{beam: lower, at: end}, {beam: upper, node: 3}]"])
        if r.returncode != 0:
            fail(f"dynamic run failed: {r.stderr}")
        with open(os.path.join(dyn, "result.json")) as f:
            dres = json.load(f)
        dp = os.path.join(tmp, "dyn_plots")
        plot(sectio, [dyn, "--out", dp], env, "dynamic")
        en = read_csv(os.path.join(dp, "energy.csv"))
        ds = dres["steps"]
        close(en["time"], [s["dynamics"]["time"] for s in ds], 0, "times")
        close(en["kinetic"], [s["dynamics"]["kinetic_energy"] for s in ds], 0, "kinetic")
        close(en["total"], [s["energy"] + s["dynamics"]["kinetic_energy"] for s in ds], 0,
              "internal + kinetic")
        parts = en["elastic"] + en["interaction:adhesion"]
        close(parts, [s["energy"] for s in ds], 1e-12, "elastic + interaction = internal")
        if not max(s["dynamics"]["kinetic_energy"] for s in ds) > 0:
            fail("no kinetic energy in the dynamic run")
        tr = read_csv(os.path.join(dp, "tracked.csv"))
        for i, lab in enumerate(dres["tracked"]):
            for c, ax in enumerate("xyz"):
                close(tr[f"{lab} u{ax}"], [s["dynamics"]["tracked"][i][c] for s in ds], 0,
                      f"tracked {lab} u{ax}")

        # ---------------------------------------------------------------- bad options
        for args, needle in ((["--force", "nosuch"], "--force 'nosuch'"),
                             (["--force", "clamp:along"], "':along' needs a moving support"),
                             (["--force", "grip"], "no support moves"),
                             (["--area", "-1"], "--area"),
                             (["--dpi", "0"], "--dpi"),
                             (["--against", "foo"], "--against")):
            r = run([sectio, "plot", elbow_dir, "--out", os.path.join(tmp, "bad")] + args, env=env)
            if r.returncode != 2 or needle not in r.stderr or "Traceback" in r.stderr:
                fail(f"sectio plot {' '.join(args)}: exit {r.returncode}, stderr {r.stderr!r}")
        r = run([sectio, "plot", "--help"])
        for opt in ("--out", "--node", "--force", "--against", "--area", "--length", "--dpi",
                    "--render"):
            if opt not in r.stdout:
                fail(f"sectio plot --help does not list {opt}")
    print(f"OK: --force choices, dynamic energy split and tracked values, bad options; "
          f"{time.time() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
