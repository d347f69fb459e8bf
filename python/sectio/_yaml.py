"""A small YAML emitter for model and section dictionaries.

`Model.from_dict` and `evaluate_section(dict)` write the dictionary as YAML text, one key per
line, and hand it to the same C++ reader as a file, so validation and error messages are
identical to the command line's (the line numbers then refer to this text).
"""
import json
import math
import numbers
import re

_PLAIN_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_PLAIN_TEXT = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-/]*$")
_RESERVED = {"true", "false", "yes", "no", "on", "off", "null", "y", "n", "~"}


def _normalize(v):
    """numpy arrays and scalars -> Python lists and numbers; tuples -> lists."""
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        return _normalize(v.tolist())
    if isinstance(v, dict):
        return {str(k): _normalize(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_normalize(x) for x in v]
    return v


def _scalar(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        f = float(v)
        if math.isnan(f):
            return ".nan"
        if math.isinf(f):
            return ".inf" if f > 0 else "-.inf"
        return repr(f)  # shortest text that reads back to the same double
    if isinstance(v, str):
        if _PLAIN_TEXT.match(v) and v.lower() not in _RESERVED:
            return v
        return json.dumps(v)  # a double-quoted YAML scalar
    raise TypeError(f"cannot write {type(v).__name__} {v!r} into a model")


def _is_inline(v):
    if isinstance(v, dict):
        return len(v) == 0
    if isinstance(v, list):
        return all(_is_inline(x) and not isinstance(x, dict) for x in v) or len(v) == 0
    return True


def _inline(v):
    if isinstance(v, dict):
        return "{}"
    if isinstance(v, list):
        return "[" + ", ".join(_inline(x) for x in v) + "]"
    return _scalar(v)


def _key(k):
    return k if _PLAIN_KEY.match(k) else json.dumps(k)


def _emit(v, indent, lines):
    pad = " " * indent
    if isinstance(v, dict):
        for k, x in v.items():
            if _is_inline(x):
                lines.append(f"{pad}{_key(k)}: {_inline(x)}")
            else:
                lines.append(f"{pad}{_key(k)}:")
                _emit(x, indent + 2, lines)
    elif isinstance(v, list):
        for x in v:
            if _is_inline(x):
                lines.append(f"{pad}- {_inline(x)}")
            else:
                sub = []
                _emit(x, indent + 2, sub)
                sub[0] = pad + "- " + sub[0][indent + 2:]
                lines.extend(sub)
    else:
        lines.append(pad + _scalar(v))


def dump(d):
    """YAML text of a dictionary (block style; lists of scalars in flow style)."""
    d = _normalize(d)
    if not isinstance(d, dict):
        raise TypeError("expected a dictionary at the top level")
    lines = []
    _emit(d, 0, lines)
    return "\n".join(lines) + "\n"


# A number that PyYAML (YAML 1.1) hands over as a string: 1.0e5, 1e5, 1e+5 (YAML 1.1 floats
# need a dot in the mantissa and a sign in the exponent; yaml-cpp and YAML 1.2 read them).
_NUMBER = re.compile(r"^[-+]?(\d[\d_]*\.?\d*|\.\d+)([eE][-+]?\d+)?$")
_PATH_PART = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def value_at(d, key_path):
    """The value at a key path of the reader's messages (``beams[0].stiffness.EA``) in the
    dictionary `d`, or None if the path does not lead anywhere."""
    v = _normalize(d)
    for m in _PATH_PART.finditer(key_path or ""):
        try:
            v = v[m.group(1)] if m.group(1) is not None else v[int(m.group(2))]
        except (KeyError, IndexError, TypeError):
            return None
    return v


def string_number_hint(d, key_path):
    """If the reader refused the value at `key_path` and it is a number given as a string
    (the YAML 1.1 trap of PyYAML output), the explanation to add to the message."""
    v = value_at(d, key_path)
    if not isinstance(v, str) or not _NUMBER.match(v.strip()):
        return None
    return (f"the dictionary holds the string {v!r} at {key_path}, not a number (the YAML 1.1 "
            f"trap): PyYAML's yaml.safe_load follows YAML 1.1, which reads numbers like 1.0e5 and 1e5 (no "
            f"dot in the mantissa or no sign in the exponent) as strings. Write 1.0e+5 in "
            f"the file, read the file with sectio.load_model(path) (a YAML 1.2 reader), or "
            f"give the value as a number (float({v!r})).")
