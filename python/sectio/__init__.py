"""sectio: geometrically exact (Simo-Reissner) beams and section-section interaction
potentials (SSIPs), after Meier, Grill & Wall, from Python.

The module drives the same C++ code as the command line: ``sectio run`` is
:func:`load_model` + :meth:`Model.run`, ``sectio section`` is :func:`evaluate_section`;
numbers are identical (bit for bit) to the command line's result.json.

Example::

    import sectio
    model = sectio.load_model("examples/rollup/rollup.yaml")
    result = model.run()                     # nothing written unless out_dir is given
    beam = result.beams["cantilever"]
    beam.positions                           # (n, 3) numpy array, final nodal positions
    beam.quaternions                         # (n, 4) [w, x, y, z]
    result.energies                          # elastic energy per converged load step
    result.couplings["link"]["forces"]       # every result object: obj["key"] is obj.key

    states = model.run(keep_states=True)     # also the nodal state of every converged step
    states.step(3).beams["cantilever"].positions

    pair = sectio.evaluate_section("examples/sections/ellipse_rectangle_vdw.yaml")
    pair["pi"], pair["F2"], pair["M2"]

Errors in a model or section description raise :class:`InputError` with ``file``, ``line``,
``column``, ``key`` and ``message``; the text is the command line's message.
"""
import json as _json
import os as _os

from . import _yaml
from ._errors import InputError, ModelError
from . import _sectio

__all__ = ["InputError", "ModelError", "Model", "Result", "Record", "BeamResult", "BeamState",
           "StepState", "InteractionResult", "CouplingResult", "load_model", "evaluate_section"]
__version__ = "0.1.0"


class Record(dict):
    """A dictionary whose keys are also attributes: ``obj.key is obj["key"]``, with
    ``keys()``, ``in``, ``items()`` and ``len`` as for any dict. Every object of a
    :class:`Result` (the result itself, beams, steps, reactions, interactions, couplings,
    states) is one; attributes that start with "_" are not keys."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no key {name!r} "
                                 f"(keys: {', '.join(self)})") from None

    def __setattr__(self, name, value):
        if name.startswith("_"):
            object.__setattr__(self, name, value)
        else:
            self[name] = value

    def __delattr__(self, name):
        if name.startswith("_"):
            object.__delattr__(self, name)
        else:
            try:
                del self[name]
            except KeyError:
                raise AttributeError(name) from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | {k for k in self if isinstance(k, str)})


def _records(v):
    """dicts (from the compiled core) -> Records, recursively through lists."""
    if isinstance(v, dict):
        return Record((k, _records(x)) for k, x in v.items())
    if isinstance(v, list):
        return [_records(x) for x in v]
    return v


class BeamResult(Record):
    """Final (last converged) state of one beam, as numpy arrays.

    Nodes (n = number of nodes of the beam, in beam-local order):
        reference_positions (n, 3), positions (n, 3), displacements (n, 3),
        triads (n, 3, 3) (columns g1, g2, g3), rotation_vectors (n, 3) (|psi| <= pi),
        quaternions (n, 4) as [w, x, y, z] (the sign of result.json: w >= 0).
    Gauss points (g of them, element by element):
        gauss_element (g,), gauss_xi (g,), gauss_weights (g,) (Gauss weight times reference
        Jacobian), gauss_positions (g, 3), gauss_triads (g, 3, 3),
        gauss_forces F (g, 3) and gauss_moments M (g, 3): material stress resultants,
        gauss_spatial_forces f = Lambda F, gauss_spatial_moments m = Lambda M,
        gauss_Gamma (g, 3), gauss_Omega (g, 3): material deformation measures.
    Also: name, elements (beam-local node indices per element), curve (smooth centerline,
    subdivided as in the VTU output) and curve_triads.
    """

    def __init__(self, d):
        super().__init__(_records(d))

    def __repr__(self):
        return (f"BeamResult({self.name!r}, {len(self.positions)} nodes, "
                f"{len(self.gauss_positions)} Gauss points)")


class BeamState(Record):
    """The nodal state of one beam at one converged step (:attr:`StepState.beams`):
    name, reference_positions (n, 3), positions (n, 3), displacements (n, 3),
    triads (n, 3, 3), rotation_vectors (n, 3), quaternions (n, 4), with the conventions of
    :class:`BeamResult` (the same conversions as result.json and the VTU files)."""

    def __repr__(self):
        return f"BeamState({self.name!r}, {len(self.positions)} nodes)"


class StepState(Record):
    """The state of the model at one converged step (``model.run(keep_states=True)``).

    step: the step number (as in :attr:`Result.steps` and the VTU series' "step"),
    load_factor: the step's load factor, beams: dict beam name -> :class:`BeamState`
    (nodal positions and rotations), reactions: list of {beam, node, force (3,),
    moment (3,)} at the supports (the step's ``Result.steps[k].reactions``).
    """

    def __repr__(self):
        return (f"StepState(step {self.step}, load factor {self.load_factor:g}, "
                f"beams {list(self.beams)})")


class InteractionResult(Record):
    """One SSIP interaction of the model (docs/results.md, "interactions").

    Final (last converged) state: name, energy, element_pairs (found by the pair search),
    section_pairs (evaluated inside the cutoff), and per integration point (p of them; none
    for a range-limited interaction within one beam) points (p, 3), forces (p, 3) and
    moments (p, 3) per unit length acting on the section there, energy_densities (p,)
    (energy per unit length) and beams (list of p beam names).
    History: energies (one per converged step), section_pairs_history (ints per step).
    """

    def __init__(self, d, steps):
        import numpy as np

        super().__init__(_records(d))
        mine = [next((i for i in s["interactions"] if i["name"] == self.name), None)
                for s in steps]
        self.energies = np.array([np.nan if i is None else i["energy"] for i in mine])
        self.section_pairs_history = np.array([-1 if i is None else i["section_pairs"]
                                               for i in mine], dtype=int)

    def __repr__(self):
        return (f"InteractionResult({self.name!r}, energy {self.energy:.6g}, "
                f"{self.section_pairs} section pairs)")


class CouplingResult(Record):
    """One coupling of the model (docs/results.md, "couplings").

    Final (last converged) state: name, method ("penalty" or "lagrange"), force (3,) and
    moment (3,) exerted by the coupling ON section b (spatial; on section a the reaction),
    gap (6,): the constrained relative coordinates q - q0 (R21, then Psi21; zero where not
    constrained), position_a (3,), position_b (3,), energy (penalty energy; 0 for lagrange).
    History, one row per converged step: forces (n, 3), moments (n, 3), gaps (n, 6),
    positions_a (n, 3), positions_b (n, 3), energies (n,).
    """

    def __init__(self, d, steps):
        import numpy as np

        super().__init__(_records(d))
        mine = [next(c for c in s["couplings"] if c["name"] == self.name) for s in steps
                if any(c["name"] == self.name for c in s["couplings"])]

        def stack(key, n):
            return np.array([c[key] for c in mine], dtype=float).reshape(len(mine), n)

        self.forces, self.moments, self.gaps = stack("force", 3), stack("moment", 3), stack("gap", 6)
        self.positions_a, self.positions_b = stack("position_a", 3), stack("position_b", 3)
        self.energies = np.array([c["energy"] for c in mine], dtype=float)

    def __repr__(self):
        return f"CouplingResult({self.name!r}, {self.method}, force {self.force})"


class Result(Record):
    """What a run produced (the contents of result.json, as Python objects).

    A :class:`Record`: every entry below is both ``result.key`` and ``result["key"]``, and
    so on down the tree (``result.couplings["link"].forces``, ``result.steps[0]["reactions"]``).

    Entries:
        status: "converged" or "failed" (Newton failed after its step cut-backs; every
            converged step is kept and the final state is the last converged one).
        converged: status == "converged".
        message: the solver's message (for a failure it names the worst dofs).
        title: the model's title.
        load_factor: load factor of the final state.
        steps: list of dicts per converged step (step, load_factor, iterations,
            residual_norms, increment_norms, energy, seconds, and reactions, interactions
            [{name, energy, element_pairs, section_pairs}], couplings [{name, force, moment,
            gap, position_a, position_b, energy}] as in result.json's "steps").
        load_factors, energies, iterations, seconds: numpy arrays, one entry per step.
        energies: the total potential energy of the converged state per step (elastic
            strain energy of the beams, SSIP interaction energy, penalty coupling energy;
            dead loads enter the residual only).
        interaction_energies: per step, the energy of fiber-fiber interaction: the sum of
            the model's SSIP interaction energies (zero without interactions).
        interactions: dict name -> :class:`InteractionResult` (energies and loads at the
            integration points of the final state, energy per step).
        couplings: dict name -> :class:`CouplingResult` (force, moment, gap of the final
            state, and per step).
        residual_norms, increment_norms: lists (per step) of numpy arrays (per Newton
            iteration).
        beams: dict beam name -> :class:`BeamResult`.
        reactions: list of dicts {beam, node, force (3,), moment (3,)} at the supports
            (final state; per step in steps[k]["reactions"]).
        log: the Newton log text (also printed if run with quiet=False).
        out_dir, pvd_path: where result.json and the ParaView series were written (or None).
        states: None, or with ``model.run(keep_states=True)`` a list of :class:`StepState`,
            one per converged step solved by this call (after a restart: the steps after
            the restart point), in step order; the last one is the final state, exactly.
            :meth:`step` picks one by its step number.
    """

    def __init__(self, outcome, out_dir, keep_states=False):
        import numpy as np

        self._outcome = outcome
        self.status = outcome.status
        self.converged = self.status == "converged"
        self.message = outcome.message
        self.title = outcome.title
        self.load_factor = outcome.load_factor
        self.steps = _records(outcome.steps)
        self.load_factors = np.array([s["load_factor"] for s in self.steps], dtype=float)
        self.energies = np.array([s["energy"] for s in self.steps], dtype=float)
        self.interaction_energies = np.array(
            [sum(i["energy"] for i in s["interactions"]) for s in self.steps], dtype=float)
        self.interactions = Record((d["name"], InteractionResult(d, self.steps))
                                   for d in outcome.interactions)
        self.couplings = Record((d["name"], CouplingResult(d, self.steps))
                                for d in outcome.couplings)
        self.iterations = np.array([s["iterations"] for s in self.steps], dtype=int)
        self.seconds = np.array([s["seconds"] for s in self.steps], dtype=float)
        self.residual_norms = [s["residual_norms"] for s in self.steps]
        self.increment_norms = [s["increment_norms"] for s in self.steps]
        self.beams = Record((b["name"], BeamResult(b)) for b in outcome.beams)
        self.reactions = _records(outcome.reactions)
        self.log = outcome.log
        self.out_dir = out_dir
        self.pvd_path = outcome.pvd_path or None
        self.states = self._states(outcome.states) if keep_states else None

    def _states(self, states):
        # The kept states are those of the last len(states) converged steps (the earlier
        # ones of a restarted run were solved by the run that wrote the restart point).
        steps = self.steps[len(self.steps) - len(states):]
        out = []
        for s, rec in zip(states, steps):
            if s["step"] != rec["step"]:  # the core keeps one state per converged step
                raise RuntimeError(f"state of step {s['step']} beside step {rec['step']}")
            out.append(StepState(step=s["step"], load_factor=rec["load_factor"],
                                 beams=Record((b["name"], BeamState(_records(b)))
                                              for b in s["beams"]),
                                 reactions=rec["reactions"]))
        return out

    def step(self, k):
        """The :class:`StepState` of converged step number ``k`` (``model.run(keep_states=True)``
        only); ``k = -1`` is the last one."""
        if self.states is None:
            raise ValueError("no per-step states: run the model with run(keep_states=True)")
        if k == -1 and self.states:
            return self.states[-1]
        for s in self.states:
            if s.step == k:
                return s
        raise KeyError(f"no state of step {k} (steps {[s.step for s in self.states]})")

    def to_json(self):
        """The result.json document (as written by ``sectio run``) as a dict."""
        return _json.loads(self._outcome.to_json())

    def __repr__(self):
        return (f"Result({self.status!r}, load factor {self.load_factor:g}, "
                f"{len(self.steps)} steps, beams {list(self.beams)})")


class Model:
    """A validated model, read from a file (:func:`load_model`), from text
    (:meth:`from_text`) or built in code (:meth:`from_dict`). Validation is the command
    line's: the same checks, the same messages."""

    def __init__(self, definition, path=None, text=None, source=None):
        self._definition = definition
        self.path = path
        # The bytes the model was read from: the fingerprint of its restart points.
        self._source = source if source is not None else (text or "").encode()
        self.text = text  # the model's text: the file's, or the YAML of from_dict / from_text

    @classmethod
    def from_dict(cls, d, name="<dict>"):
        """A model from a dictionary with the keys of a model file (docs/model-file.md).

        The dictionary is written as YAML text (one key per line, see :attr:`text`) and read
        by the same reader as a file, so errors are identical; :class:`InputError`'s
        ``line`` refers to that text, which the error carries as ``err.text``.
        numpy arrays are accepted wherever a list is.

        A number given as a string (``"1.0e5"``: what PyYAML's ``yaml.safe_load``, a YAML 1.1
        reader, makes of ``1.0e5`` and ``1e5``) is refused like any string where a number
        belongs, and the message names the YAML 1.1 trap and how to avoid it.
        """
        try:
            return cls.from_text(_yaml.dump(d), name)
        except InputError as e:
            raise _explained(e, d) from None

    @classmethod
    def from_text(cls, text, name="<text>"):
        """A model from YAML or JSON text; ``name`` stands for the file in messages."""
        try:
            definition = _sectio.read_model_string(text, name)
        except InputError as e:
            e.text = text
            raise
        return cls(definition, text=text)

    @property
    def title(self):
        return self._definition.title

    @property
    def beam_names(self):
        return list(self._definition.beam_names)

    def run(self, out_dir=None, quiet=True, restart=False, keep_states=False):
        """Solves the model (load stepping with Newton-Raphson) and returns a :class:`Result`.

        out_dir: if given, result.json and the ParaView series (if the model's output.vtu)
            are written there, exactly as by ``sectio run --out out_dir``.
        quiet: if False, the Newton log and a progress line per step go to the process's
            standard output while the run goes on (the log is in Result.log either way).

        restart: continue from the last restart point in out_dir (written by an interrupted
            or failed run of the same model text, from Python or ``sectio run``), as
            ``sectio run --restart`` does.
        keep_states: also keep the nodal state (positions, rotations) of every converged
            step, with its support reactions: Result.states, Result.step(k). Off by
            default: it holds 25 numbers per node and step.

        The output folder is claimed as ``sectio run`` claims it: locked while the run
        goes on (a second run into it raises OSError at once, naming the first), and never
        one that would replace the model file or a table file it reads (ModelError).
        Every restart point carries the fingerprint of the model's text.

        A Newton failure is not an exception: Result.status is "failed". Raises OSError if
        the output cannot be written.
        """
        if restart and out_dir is None:
            raise ValueError("restart=True needs the out_dir of the run to continue")
        outcome = _sectio.run(self._definition, "" if out_dir is None else _os.fspath(out_dir),
                              quiet, self._source, self.path or "", bool(restart),
                              bool(keep_states))
        if outcome.status_code == 2:
            raise ModelError(outcome.error)
        if outcome.status_code == 4:
            raise OSError(outcome.error)
        return Result(outcome, None if out_dir is None else _os.fspath(out_dir),
                      keep_states=bool(keep_states))

    def __repr__(self):
        return f"Model({self.title!r}, beams {self.beam_names})"


def _explained(e, d):
    """InputError `e` raised for the dictionary `d`, with the YAML 1.1 trap explained if the
    refused value is a number given as a string."""
    hint = _yaml.string_number_hint(d, e.key)
    if hint is None:
        return e
    out = InputError(f"{e}\n  {hint}", e.file, e.line, e.column, e.key, f"{e.message}; {hint}")
    out.text = getattr(e, "text", None)
    return out


def load_model(path):
    """Reads and validates a model file (YAML or JSON; docs/model-file.md).

    Raises :class:`InputError` (file, line, column, key) for bad input, :class:`ModelError`
    for a model that cannot be built (as ``sectio run`` does before writing anything).
    """
    path = _os.fspath(path)
    definition = _sectio.read_model_file(path)
    # The file's text as read: Model.text, and the fingerprint of its restart points (the
    # one `sectio run` computes from the same bytes).
    with open(path, "rb") as f:
        source = f.read()
    return Model(definition, path=path, text=source.decode("utf-8", errors="replace"),
                 source=source)


_SECTION_ARRAYS = {"R21", "Psi21", "F2", "M2", "f1", "m1", "f2", "m2", "hessian", "tangent"}


def _section_value(key, v):
    import numpy as np

    if isinstance(v, dict):
        return {k: _section_value(k, x) for k, x in v.items()}
    if key in _SECTION_ARRAYS:
        return np.array(v, dtype=float)
    return v


def evaluate_section(source, hessian=False, table=None, name="<dict>"):
    """Evaluates one section-section interaction, as ``sectio section`` does.

    source: a section-pair file (path) or a dict with the keys of such a file
        (docs/section-file.md: section1, section2, law, R21 and Psi21 or r1, Lambda1, r2,
        Lambda2, resolution, ssip).
    hessian: also return the 6x6 law Hessian ("hessian") and the 12x12 pair tangent
        ("tangent").
    table: a file name: also build a tabulated law for the pair and save it there.

    Returns a dict: "pi" (float), "R21", "Psi21", "F2", "M2" (eq. 53b), "f1", "m1", "f2",
    "m2" (eqs. 46, 53a) as numpy arrays of shape (3,), "hessian" (6, 6) and "tangent"
    (12, 12) on request, and the descriptive entries of the command's JSON ("law", "ssip",
    "resolution", "quadrature_pairs" or "quadrature", "table").
    Raises :class:`InputError` (file, line, key) for bad input.
    """
    table = "" if table is None else _os.fspath(table)
    if isinstance(source, dict):
        try:
            text = _sectio.evaluate_section_text(_yaml.dump(source), name, hessian, table)
        except InputError as e:
            raise _explained(e, source) from None
    else:
        text = _sectio.evaluate_section_file(_os.fspath(source), hessian, table)
    return {k: _section_value(k, v) for k, v in _json.loads(text).items()}
