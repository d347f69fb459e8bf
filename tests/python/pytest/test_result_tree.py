"""The result tree from Python (issue 19.3): every object answers both `obj.key` and
`obj["key"]` (with keys(), in), the same objects either way, all the way down; per-step
states (nodal positions, rotations, support reactions) on request only; the last state is
the final state exactly, every state agrees with result.json and with the VTU files of the
same run read by VTK's own reader, and its rotations obey the documented conventions."""
import copy
import json
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import sectio
from test_interactions import two_fibres

LOAD = np.array([0.0, 0.3, 0.2])  # large enough for rotations of tens of degrees


def model():
    """test_interactions' two fibres (vdW, linked ends), loaded 150 times harder, 4 steps."""
    d = copy.deepcopy(two_fibres())
    d["title"] = "two fibres, linked"
    d["loads"][0]["force"] = LOAD
    d["solver"]["load_steps"] = 4
    return d


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("states")
    result = sectio.Model.from_dict(model()).run(out_dir=out, keep_states=True)
    assert result.converged, result.message
    with open(os.path.join(out, "result.json")) as f:
        written = json.load(f)
    return result, written, str(out)


def walk(obj, path, seen):
    """Every Record below obj: both ways of access give the same object."""
    if isinstance(obj, list):
        for i, x in enumerate(obj):
            walk(x, f"{path}[{i}]", seen)
        return
    if not isinstance(obj, dict):
        return
    assert isinstance(obj, sectio.Record), f"{path} is a {type(obj).__name__}, not a Record"
    seen.append(path)
    for k in obj.keys():
        assert k in obj and k in dir(obj), f"{path}.{k}"
        assert getattr(obj, k) is obj[k], f"{path}.{k} is not {path}[{k!r}]"
        walk(obj[k], f"{path}.{k}", seen)
    # every public non-method attribute is a key (nothing reachable one way only)
    for a in dir(obj):
        if not a.startswith("_") and not callable(getattr(obj, a)):
            assert a in obj, f"{path}.{a} is an attribute but not a key"
    with pytest.raises(AttributeError, match="no key"):
        getattr(obj, "no_such_key")
    with pytest.raises(KeyError):
        obj["no_such_key"]


def test_mapping_and_attribute_access_agree_across_the_whole_tree(run):
    result, _, _ = run
    seen = []
    walk(result, "result", seen)
    # the tree was walked: beams, steps and their reactions, couplings, states, ...
    for path in ("result.beams.a", "result.couplings.link", "result.interactions.vdw",
                 "result.steps[3].reactions[1]", "result.steps[0].couplings[0]",
                 "result.states[2].beams.b", "result.states[3].reactions[0]"):
        assert path in seen, path
    # the call of issue 19 that raised TypeError
    np.testing.assert_array_equal(result.couplings["link"]["forces"], result.couplings.link.forces)
    assert result.couplings["link"]["forces"].shape == (4, 3)
    assert "link" in result.couplings and list(result.couplings.keys()) == ["link"]
    assert result["converged"] is True and result.converged is True
    assert result.steps[2]["load_factor"] == result.steps[2].load_factor == 0.75


def test_states_only_on_request(run):
    result = sectio.Model.from_dict(model()).run()
    assert result.states is None and result["states"] is None
    with pytest.raises(ValueError, match="keep_states=True"):
        result.step(1)
    # the same solve either way
    np.testing.assert_array_equal(result.beams.b.positions, run[0].beams.b.positions)


def test_last_state_is_the_final_state_exactly(run):
    result, _, _ = run
    assert [s.step for s in result.states] == [s.step for s in result.steps] == [1, 2, 3, 4]
    assert [s.load_factor for s in result.states] == list(result.load_factors)
    last = result.step(4)
    assert last is result.states[-1] is result.step(-1)
    for name, final in result.beams.items():
        for key in ("reference_positions", "positions", "displacements", "triads",
                    "rotation_vectors", "quaternions"):
            np.testing.assert_array_equal(last.beams[name][key], final[key], err_msg=key)
    assert len(last.reactions) == len(result.reactions) == 2
    for a, b in zip(last.reactions, result.reactions):
        assert (a.beam, a.node) == (b.beam, b.node)
        np.testing.assert_array_equal(a.force, b.force)
        np.testing.assert_array_equal(a.moment, b.moment)
    with pytest.raises(KeyError, match="no state of step 9"):
        result.step(9)
    # the states differ from step to step (not one state repeated)
    tip = [s.beams.b.positions[-1] for s in result.states]
    assert all(np.linalg.norm(tip[k + 1] - tip[k]) > 1e-3 for k in range(3))


def test_states_hold_the_reactions_of_result_json(run):
    result, written, _ = run
    for s, w in zip(result.states, written["steps"]):
        assert s.step == w["step"]
        assert [(r.beam, r.node) for r in s.reactions] == [(r["beam"], r["node"])
                                                           for r in w["reactions"]]
        np.testing.assert_array_equal([r.force for r in s.reactions],
                                      [r["force"] for r in w["reactions"]])
        np.testing.assert_array_equal([r.moment for r in s.reactions],
                                      [r["moment"] for r in w["reactions"]])
        # and they balance the dead load of the step
        total = s.load_factor * LOAD + sum(r.force for r in s.reactions)
        assert np.linalg.norm(total) < 1e-9 * np.linalg.norm(LOAD)


def rotation_matrix(psi):
    """exp(skew(psi)) by Rodrigues' formula (independent of the C++ so3 code)."""
    t = np.linalg.norm(psi)
    K = np.array([[0, -psi[2], psi[1]], [psi[2], 0, -psi[0]], [-psi[1], psi[0], 0]])
    if t < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + np.sin(t) / t * K + (1 - np.cos(t)) / t**2 * K @ K


def quaternion_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_rotation_conventions(run):
    result, _, _ = run
    biggest = 0.0
    for s in result.states:
        for b in s.beams.values():
            n = len(b.positions)
            assert b.triads.shape == (n, 3, 3) and b.quaternions.shape == (n, 4)
            np.testing.assert_array_equal(b.displacements, b.positions - b.reference_positions)
            for R, psi, q in zip(b.triads, b.rotation_vectors, b.quaternions):
                assert np.linalg.norm(psi) <= np.pi + 1e-12
                assert q[0] >= 0 and abs(np.linalg.norm(q) - 1) < 1e-14
                np.testing.assert_allclose(rotation_matrix(psi), R, atol=1e-13)
                np.testing.assert_allclose(quaternion_matrix(q), R, atol=1e-13)
                biggest = max(biggest, np.linalg.norm(psi))
    assert biggest > 0.3  # finite rotations, not a test of the identity


def test_states_are_the_vtu_series(run):
    import vtk  # python3-vtk9, installed by scripts/setup.sh
    from vtk.util.numpy_support import vtk_to_numpy

    result, _, out = run
    files = [os.path.join(out, d.get("file"))
             for d in ET.parse(result.pvd_path).getroot().findall("./Collection/DataSet")
             if d.get("name") == "nodes"]
    assert len(files) == len(result.states) == 4
    for path in files:
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(path)
        reader.Update()
        g = reader.GetOutput()
        step = int(vtk_to_numpy(g.GetFieldData().GetArray("step"))[0])
        s = result.step(step)
        pd = g.GetPointData()
        beam = vtk_to_numpy(pd.GetArray("beam"))
        node = vtk_to_numpy(pd.GetArray("node"))
        names = list(s.beams)
        points = vtk_to_numpy(g.GetPoints().GetData())
        psi = vtk_to_numpy(pd.GetArray("rotation_vector"))
        disp = vtk_to_numpy(pd.GetArray("displacement"))
        assert len(points) == sum(len(b.positions) for b in s.beams.values())
        for i in range(len(points)):
            b = s.beams[names[beam[i]]]
            # 17 significant digits in ASCII: the doubles themselves (binary: exact too)
            np.testing.assert_allclose(points[i], b.positions[node[i]], rtol=1e-15, atol=1e-15)
            np.testing.assert_allclose(psi[i], b.rotation_vectors[node[i]], rtol=1e-15,
                                       atol=1e-15)
            np.testing.assert_allclose(disp[i], b.displacements[node[i]], rtol=1e-15,
                                       atol=1e-15)


def test_restarted_run_keeps_the_states_it_solved(tmp_path, sectio_binary):
    import subprocess

    path = tmp_path / "m.yaml"
    m = sectio.Model.from_dict(model())
    path.write_text(m.text)
    out = tmp_path / "out"
    p = subprocess.run([sectio_binary, "run", str(path), "--out", str(out), "--quiet",
                        "--stop-after-steps", "2"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 5, p.stderr
    r = sectio.load_model(path).run(out_dir=out, restart=True, keep_states=True)
    assert r.converged and [s.step for s in r.steps] == [1, 2, 3, 4]
    assert [s.step for s in r.states] == [3, 4]
    np.testing.assert_array_equal(r.step(4).beams.b.positions, r.beams.b.positions)
