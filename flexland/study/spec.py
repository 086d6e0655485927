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

VARY_SYNTAX = "expected KEY=START:STOP:NUM, KEY=START:STOP (lhs/mc) or KEY=V1,V2,..."
DIST_SYNTAX = ("expected KEY=uniform:LOW:HIGH, KEY=normal:MEAN:STD or "
               "KEY=truncnormal:MEAN:STD:LOW:HIGH")


@dataclass(frozen=True)
class SurfaceSpec:
    response: str = "peak_accel_g"
    form: str = "nsf"
    keys: tuple[str, ...] = ()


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


def known_metrics(channel_metrics=()) -> list[str]:
    """Metric names a study can produce (core, requested channel extrema, automatic ones)."""
    from flexland.study.executors import AUTO_CHANNEL_METRICS
    from flexland.study.store import METRIC_UNITS

    extra = [f"{m}_{c}" for m, c in tuple(channel_metrics) + AUTO_CHANNEL_METRICS]
    return list(dict.fromkeys(list(METRIC_UNITS) + extra))


def check_surface(s: SurfaceSpec, keys, channel_metrics, where: str) -> None:
    from flexland.study.response_surface import FORMS

    names = known_metrics(channel_metrics)
    if s.response not in names:
        close = difflib.get_close_matches(s.response, names, n=1, cutoff=0.5)
        hint = f" (did you mean '{close[0]}'?)" if close else f"; expected one of {', '.join(names)}"
        raise UserInputError(f"{where}: unknown response '{s.response}'{hint}")
    if s.form not in FORMS:
        raise UserInputError(f"{where}: form {s.form!r}: expected one of {', '.join(FORMS)}")
    for k in s.keys:
        if k not in keys:
            raise UserInputError(f"{where}: key '{k}' is not varied")


# ----------------------------------------------------------------------------- parsing
def _number(text: str, arg: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise UserInputError(f"{arg}: {what} {text!r} is not a number; {VARY_SYNTAX}") from None
    if not math.isfinite(v):
        raise UserInputError(f"{arg}: {what} {text!r}: expected a finite number")
    return v


def parse_vary(text: str) -> tuple[str, dict]:
    """``KEY=START:STOP:NUM`` -> (key, {"start", "stop", "num"}); ``KEY=START:STOP`` ->
    bounds only; ``KEY=V1,V2,...`` -> {"values": [...]}."""
    arg = f"--vary {text!r}"
    if "=" not in text:
        raise UserInputError(f"{arg}: {VARY_SYNTAX}")
    key, rhs = (s.strip() for s in text.split("=", 1))
    if not key or not rhs:
        raise UserInputError(f"{arg}: {VARY_SYNTAX}")
    if ":" in rhs:
        parts = rhs.split(":")
        if len(parts) not in (2, 3):
            raise UserInputError(f"{arg}: {VARY_SYNTAX}")
        start, stop = _number(parts[0], arg, "START"), _number(parts[1], arg, "STOP")
        spec = {"start": start, "stop": stop}
        if len(parts) == 3:
            try:
                num = int(parts[2])
            except ValueError:
                raise UserInputError(f"{arg}: NUM {parts[2]!r}: expected an integer >= 1") from None
            spec["num"] = num
        return key, _check_range(spec, arg)
    values = [_number(p.strip(), arg, "value") for p in rhs.split(",") if p.strip()]
    if not values:
        raise UserInputError(f"{arg}: {VARY_SYNTAX}")
    return key, {"values": values}


def _check_range(spec: dict, arg: str) -> dict:
    if "num" in spec and spec["num"] < 1:
        raise UserInputError(f"{arg}: NUM {spec['num']}: expected an integer >= 1")
    if spec.get("num", 2) > 1 and not spec["stop"] > spec["start"]:
        raise UserInputError(f"{arg}: STOP {spec['stop']:g} must be greater than START "
                             f"{spec['start']:g}")
    return spec


def parse_dist(text: str) -> tuple[str, D.Distribution]:
    arg = f"--dist {text!r}"
    if "=" not in text:
        raise UserInputError(f"{arg}: {DIST_SYNTAX}")
    key, rhs = (s.strip() for s in text.split("=", 1))
    parts = rhs.split(":")
    if not key or len(parts) < 2:
        raise UserInputError(f"{arg}: {DIST_SYNTAX}")
    kind = parts[0].strip().lower()
    if kind not in D.DISTRIBUTIONS:
        raise UserInputError(f"{arg}: unknown distribution {kind!r}; {DIST_SYNTAX}")
    nums = tuple(_number(p, arg, "parameter") for p in parts[1:])
    try:
        return key, D.Distribution(kind, nums)
    except UserInputError as exc:
        raise UserInputError(f"{arg}: {exc}") from None


def _vary_from_toml(key: str, val, where: str) -> dict:
    if isinstance(val, str):
        return parse_vary(f"{key}={val}")[1]
    if isinstance(val, list):
        return {"values": [float(v) for v in val]}
    if isinstance(val, dict):
        if "values" in val:
            return {"values": [float(v) for v in val["values"]]}
        try:
            spec = {"start": float(val["start"]), "stop": float(val["stop"])}
        except (KeyError, TypeError, ValueError):
            raise UserInputError(f"{where}: [vary] '{key}': expected {{start, stop[, num]}} "
                                 "or {values = [...]}") from None
        if "num" in val:
            spec["num"] = int(val["num"])
        return _check_range(spec, f"{where}: [vary] '{key}'")
    raise UserInputError(f"{where}: [vary] '{key}' = {val!r}: {VARY_SYNTAX}")


def _dist_from_toml(key: str, val, where: str) -> D.Distribution:
    if isinstance(val, str):
        return parse_dist(f"{key}={val}")[1]
    if not isinstance(val, dict) or val.get("kind") not in D.DISTRIBUTIONS:
        raise UserInputError(f"{where}: [dist] '{key}': expected {{kind = "
                             f"{'|'.join(D.DISTRIBUTIONS)}, ...}}")
    names = D.DISTRIBUTIONS[val["kind"]]
    missing = [n for n in names if n not in val]
    if missing:
        raise UserInputError(f"{where}: [dist] '{key}': missing {', '.join(missing)}")
    try:
        return D.Distribution(val["kind"], tuple(float(val[n]) for n in names))
    except UserInputError as exc:
        raise UserInputError(f"{where}: [dist] '{key}': {exc}") from None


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
        node = getattr(node, part)
    if dataclasses.is_dataclass(node):
        raise UserInputError(f"{arg}: key '{key}' is a table, not a number")
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise UserInputError(f"{arg}: key '{key}' = {node!r} is not numeric and cannot be varied")
    return type(node)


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
def parse_metric(text: str, where: str = "--metric") -> tuple[str, str]:
    from flexland.study.executors import EXTREMA

    mode, _, chan = text.partition(":")
    if mode not in EXTREMA or not chan.strip():
        raise UserInputError(f"{where} {text!r}: expected MODE:CHANNEL with MODE one of "
                             f"{', '.join(EXTREMA)} (e.g. min:stability_margin)")
    return mode, chan.strip()


def _post_from_toml(raw: dict, where: str):
    from flexland.study.stats import parse_limit

    metrics = []
    for mode, chans in raw.get("metrics", {}).items():
        for c in (chans if isinstance(chans, list) else [chans]):
            metrics.append(parse_metric(f"{mode}:{c}", f"{where}: [metrics]"))
    limits = [parse_limit(f"{k} {v}" if isinstance(v, str) else f"{k}{v}", f"{where}: [limits]")
              for k, v in raw.get("limits", {}).items()]
    ref = {k: float(v) for k, v in raw.get("reference", {}).items()}
    return metrics, limits, ref


def build_spec(case: str | dict | None = None, vary=(), dists=(), sets=(), lhs: int | None = None,
               mc: int | None = None, seed: int | None = None, study: str | None = None,
               model: str | None = None, sample_seed_key: str | None = None,
               metrics=(), limits=()) -> StudySpec:
    """Validate the arguments and build the study (nothing is run or written)."""
    from flexland.case import parse_override, read_toml, resolve_case_path
    from flexland.study.stats import parse_limit

    tv, td, tset, tdesign, surfaces, tcase, tmodel = {}, {}, {}, {}, [], None, None
    name, tmetrics, tlimits, reference = "study", [], [], {}
    if study:
        where = str(study)
        raw = read_toml(study)
        unknown = set(raw) - {"case", "model", "design", "set", "vary", "dist", "surface", "name",
                              "metrics", "limits", "reference"}
        if unknown:
            raise UserInputError(f"{where}: unknown key '{sorted(unknown)[0]}'")
        base = Path(study).resolve().parent
        if "case" in raw:
            tcase = str(base / raw["case"]) if raw["case"].endswith(".toml") else raw["case"]
        tmodel, name = raw.get("model"), raw.get("name", Path(study).stem)
        tdesign = dict(raw.get("design", {}))
        tset = dict(raw.get("set", {}))
        tv = {k: _vary_from_toml(k, v, where) for k, v in raw.get("vary", {}).items()}
        td = {k: _dist_from_toml(k, v, where) for k, v in raw.get("dist", {}).items()}
        tmetrics, tlimits, reference = _post_from_toml(raw, where)
        for s in raw.get("surface", []):
            surfaces.append(SurfaceSpec(s.get("response", "peak_accel_g"), s.get("form", "nsf"),
                                        tuple(s.get("keys", ()))))
    case = case or tcase
    if not case:
        raise UserInputError("sweep: give a CASE file or a --study file with 'case = ...'")
    model = model or tmodel or "rigid"
    if model not in ("rigid", "flexible"):
        raise UserInputError(f"--model {model!r}: expected one of rigid, flexible")
    if isinstance(case, dict):            # a case built in a Python script
        import copy
        import os

        case_raw, src = copy.deepcopy(case), os.getcwd()
        case_path = f"<{case_raw.get('name', 'case')}>"
    else:
        case_path = str(resolve_case_path(case).resolve())
        case_raw, src = read_toml(case_path), str(Path(case_path).parent)
    fixed = dict(tset)
    for text in sets:
        k, v = parse_override(text)
        fixed[k] = v
    from flexland.study.executors import load_sample_case

    base_case = load_sample_case(case_raw, src, fixed)   # checks the fixed overrides too

    vary_specs = dict(tv)
    for text in vary:
        k, s = parse_vary(text)
        vary_specs[k] = s
    dist_specs = dict(td)
    for text in dists:
        k, d = parse_dist(text)
        dist_specs[k] = d
    both = set(vary_specs) & set(dist_specs)
    if both:
        raise UserInputError(f"--vary/--dist: key '{sorted(both)[0]}' given twice")

    method = tdesign.get("method", "grid")
    n = tdesign.get("samples")
    if lhs is not None and mc is not None:
        raise UserInputError("--lhs and --mc: choose one")
    if lhs is not None:
        method, n = "lhs", lhs
    elif mc is not None:
        method, n = "mc", mc
    if method not in ("grid", "lhs", "mc"):
        raise UserInputError(f"{study}: [design] method {method!r}: expected grid, lhs or mc")
    seed = seed if seed is not None else tdesign.get("seed", 0)
    seed_key = sample_seed_key or tdesign.get("sample_seed_key") or None

    int_keys = set()
    for k in list(vary_specs) + list(dist_specs) + ([seed_key] if seed_key else []):
        arg = "--dist" if k in dist_specs else "--vary"
        if field_type(base_case, k, arg) is int:
            int_keys.add(k)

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
        des = D.grid(axes)
    else:
        all_d = {}
        for k, s in vary_specs.items():
            if "values" in s:
                raise UserInputError(f"--vary {k}: --{method} needs a range START:STOP, "
                                     "not a list of values")
            all_d[k] = D.Distribution("uniform", (s["start"], s["stop"]))
        all_d.update(dist_specs)
        if n is None:
            raise UserInputError(f"{study}: [design] method {method!r} needs 'samples'")
        des = (D.latin_hypercube if method == "lhs" else D.monte_carlo)(all_d, n, seed)
    if seed_key:
        if seed_key in des.keys:
            raise UserInputError(f"sample_seed_key '{seed_key}' is also varied")
        seeds = D.sample_seeds(seed, des.n_samples)
        des = D.Design(des.method, des.keys + (seed_key,),
                       np.column_stack([des.values, seeds]), des.seed,
                       {**des.description, seed_key: f"per-sample seed from study seed {seed}"})

    for j, k in enumerate(des.keys):
        if k == seed_key:
            continue
        d = dist_specs.get(k)
        lo, hi = (d.bounds() if d is not None else
                  (float(des.values[:, j].min()), float(des.values[:, j].max())))
        _check_endpoints(case_raw, src, fixed, k, lo, hi, "--dist" if d else "--vary",
                         k in int_keys)

    chan = tuple(dict.fromkeys(tuple(tmetrics) + tuple(parse_metric(m) for m in metrics)))
    for s in surfaces:
        check_surface(s, des.keys, chan, f"{study}: [[surface]]")
    lims = tuple(tlimits) + tuple(parse_limit(x) for x in limits)
    return StudySpec(case_path, case_raw, model, fixed, des, frozenset(int_keys),
                     tuple(surfaces), name, chan, lims, reference, src)
