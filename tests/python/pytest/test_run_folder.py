"""Model.run(out_dir=...) claims its folder and writes restart points exactly as
`sectio run --out` does (issue 20.2, 20.5): a lock, inputs never replaced, the model's
fingerprint in every restart block, so either side continues the other's run."""
import fcntl
import json
import os
import shutil
import subprocess

import pytest

import sectio

ROLLUP = os.path.join("examples", "rollup", "rollup.yaml")


def comparable(path):
    with open(path) as f:
        j = json.load(f)
    for s in j["steps"]:
        s.pop("seconds", None)
    return j


@pytest.fixture
def rollup(source_dir, tmp_path):
    """A copy of the roll-up example (the model file's bytes are its fingerprint)."""
    path = tmp_path / "rollup.yaml"
    shutil.copy(os.path.join(source_dir, ROLLUP), path)
    return path


def test_restart_block_carries_the_fingerprint_sectio_run_checks(rollup, tmp_path, sectio_binary):
    out = tmp_path / "py"
    r = sectio.load_model(rollup).run(out_dir=out)
    assert r.converged
    block = comparable(out / "result.json")["restart"]
    assert len(block["model_hash"]) == 16
    # The command line accepts the Python run's folder for --restart (nothing left to do) ...
    p = subprocess.run([sectio_binary, "run", str(rollup), "--out", str(out), "--restart",
                        "--quiet"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    # ... and refuses it for a different model text.
    other = tmp_path / "other.yaml"
    other.write_text(rollup.read_text() + "\n# edited\n")
    p = subprocess.run([sectio_binary, "run", str(other), "--out", str(out), "--restart",
                        "--quiet"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 2 and "model" in p.stderr, p.stderr


def test_python_continues_an_interrupted_command_line_run_bit_for_bit(rollup, tmp_path,
                                                                      sectio_binary):
    full, cut = tmp_path / "full", tmp_path / "cut"
    p = subprocess.run([sectio_binary, "run", str(rollup), "--out", str(full), "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    p = subprocess.run([sectio_binary, "run", str(rollup), "--out", str(cut), "--quiet",
                        "--stop-after-steps", "3"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 5, p.stderr
    r = sectio.load_model(rollup).run(out_dir=cut, restart=True)
    assert r.converged
    a, b = comparable(full / "result.json"), comparable(cut / "result.json")
    assert len(a["steps"]) > 3
    for key in ("status", "steps", "final_state", "reactions", "restart"):
        assert a[key] == b[key], key


def test_restart_of_a_different_model_text_is_refused(rollup, tmp_path, sectio_binary):
    cut = tmp_path / "cut"
    p = subprocess.run([sectio_binary, "run", str(rollup), "--out", str(cut), "--quiet",
                        "--stop-after-steps", "2"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 5, p.stderr
    edited = sectio.Model.from_text(rollup.read_text() + "\n# edited\n")
    with pytest.raises(sectio.ModelError, match="model"):
        edited.run(out_dir=cut, restart=True)


def test_a_locked_folder_is_refused_at_once(rollup, tmp_path):
    out = tmp_path / "locked"
    out.mkdir()
    with open(out / ".sectio.lock", "a") as holder:
        fcntl.flock(holder, fcntl.LOCK_EX | fcntl.LOCK_NB)  # another run holds the folder
        with pytest.raises(OSError, match="lock|another|in use|running"):
            sectio.load_model(rollup).run(out_dir=out)
    assert not (out / "result.json").exists()
    # Released: the same call now runs.
    assert sectio.load_model(rollup).run(out_dir=out).converged


def test_an_output_never_replaces_the_model_file(rollup, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    model_in_out = out / "result.json"
    shutil.copy(rollup, model_in_out)
    before = model_in_out.read_bytes()
    with pytest.raises(sectio.ModelError, match="result.json"):
        sectio.load_model(model_in_out).run(out_dir=out)
    assert model_in_out.read_bytes() == before


def test_restart_needs_the_folder(rollup):
    with pytest.raises(ValueError, match="out_dir"):
        sectio.load_model(rollup).run(restart=True)


def test_load_model_keeps_the_file_text(rollup):
    assert sectio.load_model(rollup).text == rollup.read_text()
