"""What a study is: base case + fixed overrides + design + model (+ response surfaces).

Built from CLI strings (``--vary``, ``--dist``, ``--set``) and/or a study TOML file::

    case = "../drop_rig.toml"          # relative to the study file
    model = "rigid"
    [design]
    method = "grid"                    # grid | lhs | mc
    samples = 20                       # lhs / mc
    seed = 1                           # lhs / mc
    sample_seed_key = ""               # optional: an integer case key set per sample
    [set]                              # fixed overrides for every sample
    "simulation.end_time_s" = 0.3
    [vary]                             # grid levels, or uniform bounds for lhs / mc
    "drop.touchdown_velocity_m_s" = { start = 1.5, stop = 3.0, num = 4 }
    "carriage.mass_kg" = { values = [1100, 1300, 1500] }    # or "1100,1300,1500"
    [dist]                             # lhs / mc only
    "buffer.seal_friction_n" = { kind = "normal", mean = 300, std = 30 }   # or "normal:300:30"
    [[surface]]
    response = "peak_ground_force_n"
    form = "nsf"                       # nsf | quadratic | cubic
    keys = ["carriage.mass_kg", "drop.touchdown_velocity_m_s"]   # default: the varied keys
    [metrics]                          # extra per-sample metrics "<mode>_<channel>" (all legs)
    min = ["stability_margin"]         # also: max = [...], absmax = [...]
    [limits]                           # acceptable regions -> exceedance probabilities
    peak_accel_g = "< 4"
    [reference]                        # a reference value per metric (report column)
    peak_accel_g = 2.36

Every key is checked against the case schema before anything runs (one-line error naming
the argument and key, with a "did you mean").
"""
from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexland.errors import UserInputError
from flexland.study import design as D
from flexland.study.parse import (VARY_SYNTAX, SurfaceSpec, _read_study, parse_dist,
                                  parse_metric, parse_vary)

@dataclass(frozen=True)
class StudySpec:
    case_path: str                       # absolute path of the base case file (or "<name>")
    case_raw: dict                       # its TOML content (sent to workers as data)
    model: str
    fixed: dict                          # dotted key -> value, every sample
    design: D.Design
    int_keys: frozenset = frozenset()    # varied keys whose case field is an integer
    surfaces: tuple[SurfaceSpec, ...] = ()
    name: str = "study"
    channel_metrics: tuple = ()          # ((mode, channel), ...)
    limits: tuple = ()                   # flexland.study.stats.Limit, post-processing only
    reference: dict = field(default_factory=dict)
    source_dir: str = ""                 # relative paths in the case resolve from here
    seed_key: str | None = None          # the per-sample seed key (not an input to fit)
    system_metrics: tuple = ()           # the base case's system's headline + study metric keys

    def sample_overrides(self, i: int) -> dict:
        ov = dict(self.fixed)
        for k, v in self.design.overrides(i).items():
            ov[k] = int(round(v)) if k in self.int_keys else v
        return ov

    def fingerprint(self) -> str:
        """Identifies the study: base case content, model, fixed overrides and design."""
        blob = json.dumps({"case": self.case_raw, "model": self.model, "fixed": self.fixed,
                           "design": self.design.fingerprint(),
                           "channel_metrics": [list(m) for m in self.channel_metrics]},
                          sort_keys=True, default=repr)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


def known_metrics(channel_metrics=(), system_metrics=()) -> list[str]:
    """Metric names a study can produce (core, the system's headline and study metrics,
    requested channel extrema, automatic ones)."""
    from flexland.study.executors import AUTO_CHANNEL_METRICS
    from flexland.study.store import METRIC_UNITS

    extra = [f"{m}_{c}" for m, c in tuple(channel_metrics) + AUTO_CHANNEL_METRICS]
    return list(dict.fromkeys(list(METRIC_UNITS) + list(system_metrics) + extra))


def system_metric_keys(case) -> tuple:
    """Headline and study metric keys of the system of ``case`` (what a sample reports)."""
    from flexland.systems.registry import system_of

    spec = system_of(case)
    return tuple(dict.fromkeys(m.key for m in spec.headline + spec.study))


def check_surface(s: SurfaceSpec, keys, channel_metrics, where: str, system_metrics=()) -> None:
    from flexland.study.response_surface import FORMS

    names = known_metrics(channel_metrics, system_metrics)
    if s.response not in names:
        close = difflib.get_close_matches(s.response, names, n=1, cutoff=0.5)
        hint = f" (did you mean '{close[0]}'?)" if close else f"; expected one of {', '.join(names)}"
        raise UserInputError(f"{where}: unknown response '{s.response}'{hint}")
    if s.form not in FORMS:
        raise UserInputError(f"{where}: form {s.form!r}: expected one of {', '.join(FORMS)}")
    for k in s.keys:
        if k not in keys:
            raise UserInputError(f"{where}: key '{k}' is not varied")


# ----------------------------------------------------------------------------- key checks
def field_type(case, key: str, arg: str):
    """Python type of the case field at dotted ``key``; one-line error if there is none."""
    node = case
    parts = key.split(".")
    for depth, part in enumerate(parts):
        if not dataclasses.is_dataclass(node):
            raise UserInputError(f"{arg}: key '{key}': '{'.'.join(parts[:depth])}' is not a table")
        names = [f.name for f in dataclasses.fields(node) if f.name != "source_dir"]
        if part not in names:
            close = difflib.get_close_matches(part, names, n=1, cutoff=0.5)
            hint = f" (did you mean '{'.'.join(parts[:depth] + [close[0]])}'?)" if close else ""
            raise UserInputError(f"{arg}: unknown case key '{key}'{hint}")
        parent, node = node, getattr(node, part)
    if dataclasses.is_dataclass(node):
        raise UserInputError(f"{arg}: key '{key}' is a table, not a number")
    declared = _declared_type(type(parent), parts[-1])
    if declared in (int, float):
        return declared
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise UserInputError(f"{arg}: key '{key}' = {node!r} is not numeric and cannot be varied")
    return type(node)


def _declared_type(cls, name: str):
    """The field's declared type, ``Optional[X]`` unwrapped to X (None if not resolvable)."""
    import types
    import typing

    try:
        t = typing.get_type_hints(cls)[name]
    except Exception:  # unresolvable annotation: fall back to the value's type
        return None
    if typing.get_origin(t) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(t) if a is not type(None)]
        return args[0] if len(args) == 1 else None
    return t


def _check_endpoints(case_raw: dict, src: str, fixed: dict, key: str, lo: float, hi: float,
                     arg: str, is_int: bool) -> None:
    from flexland.study.executors import load_sample_case

    for v in sorted({lo, hi}):
        if not math.isfinite(v):
            continue
        val = int(round(v)) if is_int else v
        try:
            load_sample_case(case_raw, src, {**fixed, key: val})
        except UserInputError as exc:
            msg = str(exc).split(": ", 1)[-1]
            raise UserInputError(f"{arg}: {key} = {v:g} is out of range: {msg}") from None


# ----------------------------------------------------------------------------- build
def _make_design(method, n, seed, vary_specs: dict, dist_specs: dict, where) -> D.Design:
    if method == "grid":
        if dist_specs:
            raise UserInputError(f"--dist {sorted(dist_specs)[0]}: distributions need --lhs N "
                                 "or --mc N (a grid takes --vary KEY=START:STOP:NUM)")
        axes = {}
        for k, s in vary_specs.items():
            if "values" in s:
                axes[k] = s["values"]
            elif "num" not in s:
                raise UserInputError(f"--vary {k}: a grid needs NUM ({VARY_SYNTAX})")
            else:
                axes[k] = np.linspace(s["start"], s["stop"], s["num"])
        return D.grid(axes)
    all_d = {}
    for k, s in vary_specs.items():
        if "values" in s:
            raise UserInputError(f"--vary {k}: --{method} needs a range START:STOP, "
                                 "not a list of values")
        all_d[k] = D.Distribution("uniform", (s["start"], s["stop"]))
    all_d.update(dist_specs)
    if n is None:
        raise UserInputError(f"{where}: [design] method {method!r} needs 'samples'")
    return (D.latin_hypercube if method == "lhs" else D.monte_carlo)(all_d, n, seed)


def build_spec(case: str | dict | None = None, vary=(), dists=(), sets=(), lhs: int | None = None,
               mc: int | None = None, seed: int | None = None, study: str | None = None,
               model: str | None = None, sample_seed_key: str | None = None,
               metrics=(), limits=()) -> StudySpec:
    """Validate the arguments and build the study (nothing is run or written).

    ``case`` is a case file, a case name, or a raw case dict (a case built in a script).
    The CLI's lists (``vary``, ``dists``, ``sets``, ``metrics``, ``limits``) add to those of
    the ``study`` file; ``lhs``/``mc``/``seed``/``model`` override it.
    """
    from flexland.case import parse_override, resolve_case_path, resolve_case_raw
    from flexland.study.executors import load_sample_case
    from flexland.study.stats import parse_limit

    st = _read_study(study)
    case = case or st["case"]
    if not case:
        raise UserInputError("sweep: give a CASE file or a --study file with 'case = ...'")
    model = model or st["model"] or "rigid"
    if model not in ("rigid", "flexible"):
        raise UserInputError(f"--model {model!r}: expected one of rigid, flexible")
    if isinstance(case, dict):            # a case built in a Python script
        import copy
        import os

        case_raw, src = copy.deepcopy(case), os.getcwd()
        case_path = f"<{case_raw.get('name', 'case')}>"
    else:
        case_path = str(resolve_case_path(case).resolve())
        case_raw, _, base_dir = resolve_case_raw(case_path)  # 'extends' merged in
        src = str(base_dir)
    fixed = dict(st["set"])
    fixed.update(parse_override(text) for text in sets)
    base_case = load_sample_case(case_raw, src, fixed)   # checks the fixed overrides too

    vary_specs = {**st["vary"], **dict(parse_vary(text) for text in vary)}
    dist_specs = {**st["dist"], **dict(parse_dist(text) for text in dists)}
    both = set(vary_specs) & set(dist_specs)
    if both:
        raise UserInputError(f"--vary/--dist: key '{sorted(both)[0]}' given twice")

    method, n = st["design"].get("method", "grid"), st["design"].get("samples")
    if lhs is not None and mc is not None:
        raise UserInputError("--lhs and --mc: choose one")
    if lhs is not None:
        method, n = "lhs", lhs
    elif mc is not None:
        method, n = "mc", mc
    if method not in ("grid", "lhs", "mc"):
        raise UserInputError(f"{study}: [design] method {method!r}: expected grid, lhs or mc")
    seed = seed if seed is not None else st["design"].get("seed", 0)
    seed_key = sample_seed_key or st["design"].get("sample_seed_key") or None

    int_keys = set()
    for k in list(vary_specs) + list(dist_specs) + ([seed_key] if seed_key else []):
        if field_type(base_case, k, "--dist" if k in dist_specs else "--vary") is int:
            int_keys.add(k)
    des = _make_design(method, n, seed, vary_specs, dist_specs, study)
    if seed_key:
        if seed_key in des.keys:
            raise UserInputError(f"--sample-seed-key '{seed_key}' is also varied")
        des = D.Design(des.method, des.keys + (seed_key,),
                       np.column_stack([des.values, D.sample_seeds(seed, des.n_samples)]),
                       des.seed, {**des.description,
                                  seed_key: f"per-sample seed from study seed {seed}"})
    for j, k in enumerate(des.keys):
        if k == seed_key:
            continue
        d = dist_specs.get(k)
        lo, hi = (d.bounds() if d is not None else
                  (float(des.values[:, j].min()), float(des.values[:, j].max())))
        _check_endpoints(case_raw, src, fixed, k, lo, hi, "--dist" if d else "--vary",
                         k in int_keys)

    chan = tuple(dict.fromkeys(tuple(st["metrics"]) + tuple(parse_metric(m) for m in metrics)))
    sys_metrics = system_metric_keys(base_case)
    for s in st["surfaces"]:
        check_surface(s, des.keys, chan, f"{study}: [[surface]]", sys_metrics)
    lims = tuple(st["limits"]) + tuple(parse_limit(x) for x in limits)
    return StudySpec(case_path, case_raw, model, fixed, des, frozenset(int_keys),
                     tuple(st["surfaces"]), st["name"], chan, lims, st["reference"], src,
                     seed_key, sys_metrics)
