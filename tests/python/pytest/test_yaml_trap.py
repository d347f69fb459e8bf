"""The YAML 1.1 trap (issue 19.3): PyYAML's yaml.safe_load reads 1.0e5, 1e5 and 1e-3 (no dot
in the mantissa or no sign in the exponent) as strings. Model.from_dict refuses a number
given as a string where a number belongs, with the command line's location and key path and
a message that names the trap and the fixes; the same text read by sectio's own (YAML 1.2)
reader is a valid model. (The section reader reads a number from a quoted scalar too, so
evaluate_section(dict) gets the numbers.)"""
import pytest
import yaml

import sectio

TEXT = """\
title: cantilever
beams:
  - name: b
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}
    elements: 2
    order: 3
    stiffness: {EA: 1.0e5, GA2: 1e5, GA3: 1.0e+5, GIT: 1.0, EI2: 1.0, EI3: 1.0}
supports:
  - {beam: b, at: start, fix: all}
loads:
  - {type: nodal, beam: b, at: end, force: [0, 0, 1e-6]}
output: {vtu: false}
"""


def test_pyyaml_reads_these_numbers_as_strings():
    d = yaml.safe_load(TEXT)
    s = d["beams"][0]["stiffness"]
    assert s["EA"] == "1.0e5" and s["GA2"] == "1e5" and s["GA3"] == 1.0e5
    assert d["loads"][0]["force"][2] == "1e-6"


def test_from_dict_names_the_key_and_the_trap():
    with pytest.raises(sectio.InputError) as info:
        sectio.Model.from_dict(yaml.safe_load(TEXT))
    e = info.value
    assert e.key == "beams[0].stiffness.EA"
    assert e.file == "<dict>" and e.line > 0 and e.column > 0
    text = str(e)
    assert text.startswith(f"<dict>:{e.line}:{e.column}: beams[0].stiffness.EA: ")
    for words in ("'1.0e5'", "YAML 1.1 trap", "PyYAML", "1.0e+5", "sectio.load_model",
                  "float('1.0e5')"):
        assert words in text, words
    assert "YAML 1.1 trap" in e.message
    # the line is the one of the generated text that holds the value
    assert "1.0e5" in e.text.splitlines()[e.line - 1]


def test_each_string_number_is_named_in_turn():
    d = yaml.safe_load(TEXT)
    d["beams"][0]["stiffness"]["EA"] = 1.0e5
    with pytest.raises(sectio.InputError, match=r"(?s)stiffness\.GA2: .*'1e5'.*YAML 1\.1 trap"):
        sectio.Model.from_dict(d)
    d["beams"][0]["stiffness"]["GA2"] = 1e5
    with pytest.raises(sectio.InputError, match=r"(?s)loads\[0\]\.force\[2\]: .*'1e-6'.*YAML 1\.1"):
        sectio.Model.from_dict(d)
    d["loads"][0]["force"][2] = 1e-6
    assert sectio.Model.from_dict(d).run().converged


def test_sectio_reads_the_same_text_as_numbers(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(TEXT)
    m = sectio.load_model(path)
    assert m.text == TEXT  # Model.text kept after load_model
    r = m.run()
    assert r.converged
    assert sectio.Model.from_text(TEXT).run().beams.b.positions.tolist() == \
        r.beams.b.positions.tolist()


def test_other_bad_strings_get_no_yaml_hint():
    d = yaml.safe_load(TEXT.replace("EA: 1.0e5", "EA: ten"))
    with pytest.raises(sectio.InputError) as info:
        sectio.Model.from_dict(d)
    assert info.value.key == "beams[0].stiffness.EA" and "YAML 1.1" not in str(info.value)


def test_a_number_like_string_where_text_belongs_is_accepted():
    d = yaml.safe_load(TEXT.replace("title: cantilever", "title: 1e5"))
    assert d["title"] == "1e5"
    d["beams"][0]["stiffness"] = {k: 1.0 for k in ("EA", "GA2", "GA3", "GIT", "EI2", "EI3")}
    d["loads"][0]["force"] = [0, 0, 1e-6]
    assert sectio.Model.from_dict(d).title == "1e5"


def test_evaluate_section_dict_refuses_such_strings_with_the_hint():
    # The section reader (io/ssip_input), like the model reader, takes no number from a
    # quoted scalar: PyYAML's strings are refused, and the message explains the trap.
    text = """\
section1: {shape: circle, radius: 0.5}
section2: {shape: circle, radius: 0.5}
law: {type: power, k: -1e0, m: 6}
R21: [0, 1.5, 0]
resolution: 4
"""
    d = yaml.safe_load(text)
    assert d["law"]["k"] == "-1e0"
    with pytest.raises(sectio.InputError) as info:
        sectio.evaluate_section(d)
    assert info.value.key == "law.k" and "YAML 1.1" in str(info.value), str(info.value)
    assert 'got string "-1e0"' in str(info.value)
    plain = yaml.safe_load(text.replace("-1e0", "-1.0"))
    assert sectio.evaluate_section(plain)["pi"] < 0
    d = plain
    d["resolution"] = "ten"  # a string that is no number is refused, without the hint
    with pytest.raises(sectio.InputError) as info:
        sectio.evaluate_section(d)
    assert info.value.key == "resolution" and "YAML 1.1" not in str(info.value)
