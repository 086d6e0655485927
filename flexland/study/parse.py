"""Parsing of study arguments: ``--vary``/``--dist``/``--metric`` strings and the tables of a
study TOML file (see :mod:`flexland.study.spec` for the file format), into plain data."""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path

from flexland.case import read_toml
from flexland.errors import UserInputError
from flexland.study import design as D
from flexland.study.executors import EXTREMA
from flexland.study.stats import parse_limit

VARY_SYNTAX = "expected KEY=START:STOP:NUM, KEY=START:STOP (lhs/mc) or KEY=V1,V2,..."
DIST_SYNTAX = ("expected KEY=uniform:LOW:HIGH, KEY=normal:MEAN:STD or "
               "KEY=truncnormal:MEAN:STD:LOW:HIGH")


@dataclass(frozen=True)
class SurfaceSpec:
    response: str = ""  # a study metric; "" = the system's first study metric (build_spec)
    form: str = "nsf"
    keys: tuple[str, ...] = ()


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


def parse_metric(text: str, where: str = "--metric") -> tuple[str, str]:
    mode, _, chan = text.partition(":")
    if mode not in EXTREMA or not chan.strip():
        raise UserInputError(f"{where} {text!r}: expected MODE:CHANNEL with MODE one of "
                             f"{', '.join(EXTREMA)} and CHANNEL a declared channel or family")
    return mode, chan.strip()


def _post_from_toml(raw: dict, where: str):
    metrics = []
    for mode, chans in raw.get("metrics", {}).items():
        for c in (chans if isinstance(chans, list) else [chans]):
            metrics.append(parse_metric(f"{mode}:{c}", f"{where}: [metrics]"))
    limits = [parse_limit(f"{k} {v}" if isinstance(v, str) else f"{k}{v}", f"{where}: [limits]")
              for k, v in raw.get("limits", {}).items()]
    ref = {k: float(v) for k, v in raw.get("reference", {}).items()}
    return metrics, limits, ref


_STUDY_KEYS = ("case", "model", "design", "set", "vary", "dist", "surface", "name", "metrics",
               "limits", "reference")
_DESIGN_KEYS = ("method", "samples", "seed", "sample_seed_key")


def _read_study(study) -> dict:
    """A study TOML file as the pieces ``build_spec`` combines with the CLI arguments."""
    out = {"vary": {}, "dist": {}, "set": {}, "design": {}, "surfaces": [], "case": None,
           "model": None, "name": "study", "metrics": [], "limits": [], "reference": {}}
    if not study:
        return out
    where = str(study)
    raw = read_toml(study)
    for table, allowed in ((raw, _STUDY_KEYS), (raw.get("design", {}), _DESIGN_KEYS)):
        unknown = sorted(set(table) - set(allowed))
        if unknown:
            close = difflib.get_close_matches(unknown[0], allowed, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise UserInputError(f"{where}: unknown key '{unknown[0]}'{hint}")
    if "case" in raw:
        c = raw["case"]
        out["case"] = str(Path(study).resolve().parent / c) if c.endswith(".toml") else c
    out.update(model=raw.get("model"), name=raw.get("name", Path(study).stem),
               design=dict(raw.get("design", {})), set=dict(raw.get("set", {})))
    out["vary"] = {k: _vary_from_toml(k, v, where) for k, v in raw.get("vary", {}).items()}
    out["dist"] = {k: _dist_from_toml(k, v, where) for k, v in raw.get("dist", {}).items()}
    out["metrics"], out["limits"], out["reference"] = _post_from_toml(raw, where)
    for t in raw.get("surface", []):
        bad = sorted(set(t) - {"response", "form", "keys"})
        if bad:
            raise UserInputError(f"{where}: [[surface]] unknown key '{bad[0]}'")
        out["surfaces"].append(SurfaceSpec(t.get("response", ""),
                                           t.get("form", "nsf"), tuple(t.get("keys", ()))))
    return out


