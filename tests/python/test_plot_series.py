#!/usr/bin/python3
"""`sectio plot`: the numbers behind every plot, read back and recomputed from result.json.

Usage: test_plot_series.py SECTIO_BINARY SOURCE_DIR   (exit 0 = pass)

A generated network (9 fibres, vdW, 12 penalty cross-links, a grip at x = Lx):
  force_displacement.csv = the sum of the grip nodes' reaction x components (the grip nodes
  read from the model file's `prescribed:` entries) against their x displacement (read from
  the VTU series with VTK's reader), per step, within 1e-12; stress_strain.csv = that force /
  A0 against displacement / L0, with A0, L0 computed by hand from result.json (default) and
  with --area Ly*Lz --length Lx of the generator's box; energy.csv: the parts equal
  result.json's per-step keys, and elastic + interactions + couplings = energy (within 1e-12
  relative: the elastic energy is summed by the C++ step recorder on its own); tracked.csv =
  the norms of the coupling gaps.
A fresh `sectio run` into the folder removes the PNGs, CSVs and plots.json of DIR/plots (other
files stay). The renders: test_plot_views.py; --force choices, dynamics, bad options:
test_plot_choices.py.
"""
import json
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import (BOX, arguments, close, fail, network, plot, read_csv,  # noqa: E402
                         run, vtu_nodes)


def main():
    sectio, src, env = arguments(__doc__)
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="sectio_plots_") as tmp:
        # ---------------------------------------------------------------- network
        model, net, res, mdl, grip, clamp, pvd = network(sectio, tmp)
        names = [b["name"] for b in res["final_state"]]
        box = BOX
        plots = os.path.join(tmp, "net_plots")
        plot(sectio, [net, "--out", plots], env, "network")
        force, disp = [], []
        for s in res["steps"]:
            force.append(sum(rc["force"][0] for rc in s["reactions"]
                             if (rc["beam"], rc["node"]) in grip))
            a = vtu_nodes(pvd[s["step"]]["nodes"])
            u = [a["displacement"][i] for i in range(len(a["node"]))
                 if (names[int(a["beam"][i])], int(a["node"][i])) in grip]
            disp.append(np.mean(u, axis=0)[0])
        fd = read_csv(os.path.join(plots, "force_displacement.csv"))
        close(fd["step"], [s["step"] for s in res["steps"]], 0, "force_displacement steps")
        close(fd["force"], force, 1e-12, "grip force")
        close(fd["displacement"], disp, 1e-12, "grip displacement")
        # the last step's displacement is the prescribed strain * Lx (and result.json's)
        close(disp[-1], 0.02 * box[0], 1e-12, "grip displacement at the end")
        # stress-strain, A0 and L0 by hand
        X = {(b["name"], n["index"]): np.array(n["reference_position"])
             for b in res["final_state"] for n in b["nodes"]}
        L0 = np.mean([X[k][0] for k in grip]) - np.mean([X[k][0] for k in clamp])
        allx = np.array(list(X.values()))
        A0 = np.ptp(allx[:, 1]) * np.ptp(allx[:, 2])
        ss = read_csv(os.path.join(plots, "stress_strain.csv"))
        close(ss["strain"], np.array(disp) / L0, 1e-12, "strain")
        close(ss["stress"], np.array(force) / A0, 1e-12, "stress")
        with open(os.path.join(plots, "plots.json")) as f:
            pj = json.load(f)
        close([pj["stress_strain"]["area"], pj["stress_strain"]["length"]], [A0, L0], 1e-14,
              "A0, L0")
        # (into the default DIR/plots, which the fresh run below must clean)
        plots2 = os.path.join(net, "plots")
        plot(sectio, [net, "--area", repr(box[1] * box[2]), "--length", repr(box[0])], env,
             "--area --length")
        ss2 = read_csv(os.path.join(plots2, "stress_strain.csv"))
        close(ss2["strain"], np.array(disp) / box[0], 1e-12, "strain with --length")
        close(ss2["stress"], np.array(force) / (box[1] * box[2]), 1e-12, "stress with --area")
        close(ss2["strain"][-1], 0.02, 1e-12, "final strain = the generator's --strain")
        # energy split: the parts are result.json's keys and add up to the total energy
        en = read_csv(os.path.join(plots, "energy.csv"))
        steps = res["steps"]
        close(en["elastic"], [s["elastic_energy"] for s in steps], 0, "elastic energy")
        parts = np.array(en["elastic"])
        for i in res["interactions"]:
            want = [next(x["energy"] for x in s["interactions"] if x["name"] == i["name"])
                    for s in steps]
            close(en[f"interaction:{i['name']}"], want, 0, f"interaction {i['name']}")
            parts = parts + want
        for c in res["couplings"]:
            want = [next(x["energy"] for x in s["couplings"] if x["name"] == c["name"])
                    for s in steps]
            close(en[f"coupling:{c['name']}"], want, 0, f"coupling {c['name']}")
            parts = parts + want
        total = np.array([s["energy"] for s in steps])
        close(en["total"], total, 0, "total energy")
        rel = float(np.abs(parts - total).max() / np.abs(total).max())
        if not rel < 1e-12:
            fail(f"elastic + interaction + coupling energies miss the total by {rel:.2e}")
        if not all(s["elastic_energy"] > 0 for s in steps):
            fail("elastic energy not positive")
        tr = read_csv(os.path.join(plots, "tracked.csv"))
        for c in res["couplings"][:3]:
            want = [np.linalg.norm(next(x["gap"] for x in s["couplings"]
                                        if x["name"] == c["name"])[:3]) for s in steps]
            close(tr[f"coupling:{c['name']} |gap_R|"], want, 1e-15, "coupling gap")
        # a fresh run into the folder removes the plots and their numbers in DIR/plots
        if not os.path.isfile(os.path.join(plots2, "energy.csv")):
            fail("sectio plot wrote no DIR/plots/energy.csv")
        open(os.path.join(net, "plots", "notes.csv"), "w").close()
        r = run([sectio, "run", model, "--out", net, "--quiet"])
        left = sorted(os.listdir(os.path.join(net, "plots")))
        if r.returncode != 0 or left != ["notes.csv"]:
            fail(f"a fresh run left {left} in DIR/plots (only notes.csv should stay)")

    print(f"OK: force-displacement, stress-strain, energy split and tracked numbers of a network "
          f"agree with result.json; {time.time() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
