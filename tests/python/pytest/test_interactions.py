"""Interaction and coupling results from Python: two parallel cantilevers attracting each
other by van der Waals (large-separation closed form), their free ends linked by a six-dof
penalty coupling, a dead load at the end of one. Result.interaction_energies,
Result.interactions and Result.couplings hold the numbers of result.json; the per-step
reactions balance the load; the interaction and coupling parts of the ParaView series, read
with VTK's own reader, hold the same numbers; a run interrupted and restarted by the command
line writes the same result.json."""
import copy
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import sectio

EPS_R, EPS_PSI = 10.0, 3.0
LOAD = np.array([0.0, 2e-3, 1e-3])


def beam(name, y):
    return {"name": name,
            "geometry": {"type": "line", "start": [0, y, 0], "end": [1, y, 0]},
            "elements": 3, "order": 2,
            "section": {"shape": "circle", "radius": 0.05},
            "material": {"youngs_modulus": 1e4, "poisson_ratio": 0.3}}


def two_fibres():
    return {
        "title": "two fibres",
        "beams": [beam("a", 0.0), beam("b", 0.3)],
        "supports": [{"beam": "a", "at": "start", "fix": "all"},
                     {"beam": "b", "at": "start", "fix": "all"}],
        "loads": [{"type": "nodal", "beam": "b", "at": "end", "force": LOAD}],
        "interactions": [{"name": "vdw", "between": ["a", "b"],
                          "potential": {"type": "power", "k": -1e-3, "m": 6},
                          "ssip": "large_separation", "points": 3, "segments": 2}],
        "couplings": [{"name": "link", "a": {"beam": "a", "at": "end"},
                       "b": {"beam": "b", "at": "end"}, "method": "penalty",
                       "penalty": {"translational": EPS_R, "rotational": EPS_PSI}}],
        "solver": {"load_steps": 3, "residual_tolerance": 1e-10},
    }


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("interactions")
    result = sectio.Model.from_dict(two_fibres()).run(out_dir=out)
    with open(os.path.join(out, "result.json")) as f:
        written = json.load(f)
    return result, written, out


def test_interaction_energies_are_the_records(run):
    result, written, _ = run
    assert result.converged, result.message
    assert result.interaction_energies.shape == (3,)
    # attraction, growing as the load pulls b's end towards a
    assert np.all(result.interaction_energies < 0)
    vdw = result.interactions["vdw"]
    np.testing.assert_array_equal(vdw.energies, result.interaction_energies)
    assert vdw.energy == result.interaction_energies[-1]
    # exactly the numbers of result.json, final state and per step
    j = written["interactions"][0]
    assert (j["name"], j["energy"], j["element_pairs"], j["section_pairs"]) == (
        "vdw", vdw.energy, vdw.element_pairs, vdw.section_pairs)
    assert [s["interactions"][0]["energy"] for s in written["steps"]] == list(vdw.energies)
    # loads at the integration points: 2 beams x 3 elements x 2 segments x 3 points
    assert vdw.points.shape == vdw.forces.shape == vdw.moments.shape == (36, 3)
    assert vdw.energy_densities.shape == (36,) and len(vdw.beams) == 36
    np.testing.assert_array_equal(vdw.points, [p["position"] for p in j["points"]])
    np.testing.assert_array_equal(vdw.forces, [p["force"] for p in j["points"]])
    np.testing.assert_array_equal(vdw.energy_densities, [p["energy_density"] for p in j["points"]])
    # the force on a section points towards the other beam
    side = np.where(np.array(vdw.beams) == "b", 1.0, -1.0)
    assert np.all(side * vdw.forces[:, 1] < 0)


def test_coupling_forces(run):
    result, written, _ = run
    link = result.couplings["link"]
    assert link.method == "penalty"
    j = written["couplings"][0]
    np.testing.assert_array_equal(link.force, j["force"])
    np.testing.assert_array_equal(link.moment, j["moment"])
    np.testing.assert_array_equal(link.gap, j["gap"])
    np.testing.assert_array_equal(link.position_b, j["position_b"])
    assert link.energy == j["energy"]
    # history: one row per step, the last is the final state
    assert link.forces.shape == (3, 3) and link.gaps.shape == (3, 6)
    np.testing.assert_array_equal(link.forces[-1], link.force)
    np.testing.assert_array_equal(link.forces, [s["couplings"][0]["force"] for s in written["steps"]])
    # penalty, eq. 66: |force on b| = eps_r |R21 - R21^0|
    for f, g in zip(link.forces, link.gaps):
        assert abs(np.linalg.norm(f) - EPS_R * np.linalg.norm(g[:3])) <= 1e-12 * np.linalg.norm(f)
    assert np.linalg.norm(link.forces[-1]) > 2.5 * np.linalg.norm(link.forces[0])


def test_step_reactions_balance_the_load(run):
    result, _, _ = run
    for lf, step in zip(result.load_factors, result.steps):
        total = lf * LOAD + sum(r["force"] for r in step["reactions"])
        assert np.linalg.norm(total) < 1e-9 * np.linalg.norm(LOAD), (lf, total)
    last = result.steps[-1]["reactions"]
    for a, b in zip(last, result.reactions):
        np.testing.assert_array_equal(a["force"], b["force"])


def test_vtu_parts_hold_the_records(run):
    import vtk  # python3-vtk9, installed by scripts/setup.sh
    from vtk.util.numpy_support import vtk_to_numpy

    result, written, out = run
    sets = ET.parse(result.pvd_path).getroot().findall("./Collection/DataSet")
    parts = {}
    for d in sets:
        parts.setdefault(float(d.get("timestep")), {})[int(d.get("part"))] = d.get("name")
    assert sorted(parts) == pytest.approx(list(result.load_factors), abs=1e-15)
    names = ["curve", "nodes", "gauss", "interaction", "couplings"]
    assert all(p == dict(enumerate(names)) for p in parts.values())

    def grid(name):
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(out, f"sectio_{name}_00003.vtu"))
        reader.Update()
        return reader.GetOutput()

    # ASCII with 17 digits: the numbers of result.json to the last bit
    g = grid("interaction")
    pts = written["interactions"][0]["points"]
    assert g.GetNumberOfPoints() == g.GetNumberOfCells() == len(pts) == 36
    assert {g.GetCellType(c) for c in range(g.GetNumberOfCells())} == {vtk.VTK_VERTEX}
    pd = g.GetPointData()
    np.testing.assert_array_equal(vtk_to_numpy(g.GetPoints().GetData()),
                                  [p["position"] for p in pts])
    for array, key in (("force", "force"), ("moment", "moment"),
                       ("energy_density", "energy_density")):
        np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray(array)), [p[key] for p in pts])
    beams = [b["name"] for b in written["final_state"]]
    np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray("beam")),
                                  [beams.index(p["beam"]) for p in pts])
    np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray("interaction")), 0)

    g = grid("couplings")
    c = written["couplings"][0]
    assert g.GetNumberOfCells() == 1 and g.GetCellType(0) == vtk.VTK_LINE
    np.testing.assert_array_equal(vtk_to_numpy(g.GetPoints().GetData()),
                                  [c["position_a"], c["position_b"]])
    cd = g.GetCellData()
    for array, key in (("force", "force"), ("moment", "moment"), ("energy", "energy")):
        np.testing.assert_array_equal(vtk_to_numpy(cd.GetArray(array))[0], c[key])
    gap = np.concatenate([vtk_to_numpy(cd.GetArray(a))[0] for a in ("gap_R", "gap_Psi")])
    np.testing.assert_array_equal(gap, c["gap"])


def test_restart_reads_the_step_records_back(run, sectio_binary, tmp_path):
    _, written, _ = run
    model = tmp_path / "two_fibres.yaml"
    model.write_text(sectio.Model.from_dict(two_fibres()).text)
    out = tmp_path / "cut"
    for extra, code in ((["--stop-after-steps", "1"], 5), (["--restart"], 0)):
        p = subprocess.run([sectio_binary, "run", str(model), "--out", str(out), "--quiet"] +
                           extra, capture_output=True, text=True, timeout=600)
        assert p.returncode == code, p.stderr
    with open(out / "result.json") as f:
        restarted = json.load(f)
    written = copy.deepcopy(written)
    for j in (written, restarted):
        for s in j["steps"]:
            s.pop("seconds")
        j["restart"].pop("model_hash")  # of the file text; empty for a run from Python
    # bitwise the same (wall-clock times aside), per-step interactions and couplings included
    for key in written:
        assert restarted[key] == written[key], key


def test_plain_model_has_no_interaction_results(source_dir):
    result = sectio.load_model(os.path.join(source_dir, "examples/rollup/rollup.yaml")).run()
    assert result.interactions == {} and result.couplings == {}
    np.testing.assert_array_equal(result.interaction_energies, 0.0)
    assert all(s["interactions"] == [] and s["couplings"] == [] for s in result.steps)
