"""Case files: TOML -> frozen dataclasses, with one-line validation errors.

A case file names its ``system`` (e.g. ``"drop_rig"``); the system module declares the case
schema as nested frozen dataclasses whose fields carry SI units in their names and bounds in
their metadata (:func:`quantity`). Every value, from the file or from a ``--set`` override,
passes the same checks: unknown key (with a "did you mean"), missing key, wrong type,
non-finite or out-of-bounds value, and cross-field checks (``validate()`` on a section).

A case file may say ``extends = "parent.toml"`` (relative to itself, or a case name) and hold
only what differs: tables deep-merge over the parent's, arrays and scalars replace, chains of
any depth work, and ``--set`` overrides apply after the merge (:func:`resolve_case_raw`).
:func:`resolved_case_toml` writes the whole loaded case back as TOML.
"""
from __future__ import annotations

import copy
import dataclasses
import difflib
import math
import os
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

from flexland.errors import UserInputError

_PRIMITIVES = (bool, int, float, str)


def quantity(default: Any = dataclasses.MISSING, *, gt=None, ge=None, lt=None, le=None,
             choices=None, doc: str = ""):
    """A case field with bounds; ``doc`` says what it means (and where its value comes from)."""
    meta = {"gt": gt, "ge": ge, "lt": lt, "le": le, "choices": choices, "doc": doc}
    if default is dataclasses.MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def section(cls):
    """A nested section with all-default fields may be omitted from the file."""
    return dataclasses.field(default_factory=cls)


def _describe_bounds(meta: dict) -> str:
    parts = []
    for key, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        if meta.get(key) is not None:
            parts.append(f"{sym} {meta[key]:g}")
    return " and ".join(parts)


def _unwrap_optional(ftype: Any) -> Any:
    """``X | None`` -> X; anything else unchanged."""
    if typing.get_origin(ftype) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(ftype) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return ftype


def _show(value: Any, limit: int = 80) -> str:
    """``repr(value)`` for a message, shortened when long (a 400-digit integer, a big table)."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[:limit - 20]}... ({len(text)} characters)"


def _check_value(where: str, key: str, value: Any, ftype: Any, meta: dict) -> Any:
    """Return the value converted to ``ftype`` or raise UserInputError."""
    ftype = _unwrap_optional(ftype)
    if ftype is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected a number")
        try:
            value = float(value)
        except OverflowError:                  # an integer beyond the float range
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected a finite number "
                                 "(within +-1.8e308)") from None
        if not math.isfinite(value):
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected a finite number")
    elif ftype is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected an integer")
    elif ftype is bool:
        if not isinstance(value, bool):
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected true or false")
    elif ftype is str:
        if not isinstance(value, str):
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected a string")
    elif typing.get_origin(ftype) is tuple:
        if not isinstance(value, (list, tuple)):
            raise UserInputError(f"{where}: key '{key}' = {_show(value)}: expected a list")
        inner = typing.get_args(ftype)[0]
        value = tuple(_check_value(where, key, v, inner, {}) for v in value)
    choices = meta.get("choices")
    if choices is not None and value not in choices:
        raise UserInputError(
            f"{where}: key '{key}' = {_show(value)}: expected one of {', '.join(map(repr, choices))}")
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        for bound, ok in (("gt", lambda a, b: a > b), ("ge", lambda a, b: a >= b),
                          ("lt", lambda a, b: a < b), ("le", lambda a, b: a <= b)):
            b = meta.get(bound)
            if b is not None and not ok(value, b):
                raise UserInputError(
                    f"{where}: key '{key}' = {_show(value)}: expected {_describe_bounds(meta)}")
    return value


def _suggest(name: str, options) -> str:
    close = difflib.get_close_matches(name, list(options), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def build_dataclass(cls, raw: dict, where: str, prefix: str = ""):
    """Build frozen dataclass ``cls`` from a dict, validating every key."""
    if not isinstance(raw, dict):
        raise UserInputError(f"{where}: key '{prefix.rstrip('.')}' = {_show(raw)}: expected a table")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    hints = typing.get_type_hints(cls)
    for key in raw:
        if key not in fields:
            raise UserInputError(
                f"{where}: unknown key '{prefix}{key}'{_suggest(str(key), fields)}")
    kwargs = {}
    for name, f in fields.items():
        full = f"{prefix}{name}"
        ftype = _unwrap_optional(hints[name])
        if name not in raw:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise UserInputError(f"{where}: missing key '{full}'")
            continue
        if dataclasses.is_dataclass(ftype):
            kwargs[name] = build_dataclass(ftype, raw[name], where, prefix=f"{full}.")
        else:
            kwargs[name] = _check_value(where, full, raw[name], ftype, dict(f.metadata))
    obj = cls(**kwargs)
    if getattr(obj, "validate", None) is not None:
        problem = _validate(obj, where, prefix)
        if problem:
            raise UserInputError(f"{where}: {problem}")
    return obj


def _largest_number(obj, prefix: str) -> tuple[str, float]:
    """The (dotted key, value) of largest magnitude among a section's numbers (message hint)."""
    best = ("", 0.0)
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            cand = _largest_number(v, f"{prefix}{f.name}.")
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            cand = (f"{prefix}{f.name}", v)
        else:
            continue
        if cand[0] and (not best[0] or abs(cand[1]) > abs(best[1])):
            best = cand
    return best


def _validate(obj, where: str, prefix: str) -> str | None:
    """``obj.validate()``; extreme values that break its arithmetic (overflow, inf - inf, a
    math domain error) are bad input too, reported in one line instead of a traceback or
    numpy warnings."""
    import numpy as np

    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            return obj.validate()
    except (ArithmeticError, ValueError) as exc:
        key, value = _largest_number(obj, prefix)
        section = prefix.rstrip(".") or "the case"
        raise UserInputError(
            f"{where}: key '{key}' = {_show(value)}: the cross-field checks of {section} fail "
            f"on these values ({_one_line(exc) or type(exc).__name__}); expected physically "
            "sized numbers (this key holds the largest magnitude)") from None


def parse_override(text: str) -> tuple[str, Any]:
    """``"buffer.polytropic_exponent=1.2"`` -> ("buffer.polytropic_exponent", 1.2)."""
    if "=" not in text:
        raise UserInputError(f"--set {text!r}: expected dotted.key=value")
    key, value = text.split("=", 1)
    key, value = key.strip(), value.strip()
    if not key:
        raise UserInputError(f"--set {text!r}: expected dotted.key=value")
    try:
        parsed = tomllib.loads(f"v = {value}")["v"]
    except (ValueError, RecursionError):  # TOMLDecodeError, a >4300-digit integer, deep nesting
        parsed = value  # bare word: a string (a wrong type is then reported with its key)
    return key, parsed


def apply_overrides(raw: dict, overrides: dict[str, Any] | list[str] | tuple = ()) -> dict:
    """Return a copy of ``raw`` with dotted-key overrides set (validated later with the rest)."""
    raw = copy.deepcopy(raw)
    items = overrides.items() if isinstance(overrides, dict) else map(parse_override, overrides)
    for key, value in items:
        node = raw
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise UserInputError(f"--set {key}: '{part}' is not a table")
        node[parts[-1]] = value
    return raw


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def read_toml(path: str | Path) -> dict:
    """A TOML file as a dict; every failure is one ``UserInputError`` line naming the file."""
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"{path}: file not found")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UserInputError(f"{path}: cannot read: {_one_line(exc.strerror or exc)}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{path}: byte 0x{data[exc.start]:02x} at offset {exc.start}: "
                             "expected a UTF-8 text (TOML) file") from None
    try:
        return tomllib.loads(text)
    except (ValueError, RecursionError) as exc:  # TOMLDecodeError, >4300-digit integers, deep nesting
        raise UserInputError(f"{path}: not valid TOML: {_one_line(exc)}") from None


def _case_name_candidates(name: str) -> list[Path]:
    """Where a case *name* is looked up: the working directory's ``cases/``, then the
    embedded defaults."""
    return [base / f"{name}.toml"
            for base in (Path.cwd() / "cases", Path(__file__).parent / "data" / "cases")]


def resolve_case_path(name_or_path: str | Path) -> Path:
    """A path, or a case name in the repository's ``cases/`` or the embedded defaults."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        return p
    for candidate in _case_name_candidates(p.name):
        if candidate.is_file():
            return candidate
    raise UserInputError(f"case {str(name_or_path)!r}: no such file or case name")


# --- inheritance: ``extends = "parent.toml"`` --------------------------------------------
EXTENDS_KEY = "extends"


def merge_tables(parent: dict, child: dict) -> dict:
    """Deep merge, returning a new dict: child keys override parent keys, a table present in
    both merges recursively, arrays and scalars (and a table meeting a non-table) replace."""
    out = copy.deepcopy(parent)
    for key, value in child.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _extends_target(value: Any, where: str, base_dir: Path) -> Path:
    """The parent file named by ``extends = value`` in ``where`` (resolved, existing)."""
    expected = "expected a case file path (relative to the file saying it) or a case name"
    if not isinstance(value, str) or not value.strip():
        raise UserInputError(f"{where}: key '{EXTENDS_KEY}' = {_show(value)}: {expected}")
    p = Path(value)
    if p.suffix == ".toml" or len(p.parts) > 1:
        candidates, what = [base_dir / p], "no such file"
    else:                                      # a case name: beside the file, then like load_case
        candidates, what = [base_dir / f"{value}.toml", *_case_name_candidates(value)], \
            "no such file or case name"
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    looked = ", ".join(str(c) for c in candidates)
    raise UserInputError(f"{where}: key '{EXTENDS_KEY}' = {_show(value)}: {what} "
                         f"(looked for {looked}); {expected}")


def _resolve_extends(raw: dict, where: str, base_dir: Path, chain: tuple[Path, ...],
                     shown_from: Path) -> dict:
    """``raw`` merged over its ``extends`` chain, without the ``extends`` key."""
    if EXTENDS_KEY not in raw:
        return copy.deepcopy(raw)
    child = {k: v for k, v in raw.items() if k != EXTENDS_KEY}
    value = raw[EXTENDS_KEY]
    parent_path = _extends_target(value, where, base_dir)
    if parent_path in chain:
        names = [os.path.relpath(p, shown_from) for p in chain[chain.index(parent_path):]]
        cycle = " -> ".join([*names, os.path.relpath(parent_path, shown_from)])
        raise UserInputError(f"{where}: key '{EXTENDS_KEY}' = {_show(value)}: cycle {cycle}; "
                             "expected a chain that ends in a file without 'extends'")
    parent = _resolve_extends(read_toml(parent_path), str(parent_path), parent_path.parent,
                              (*chain, parent_path), shown_from)
    return merge_tables(parent, child)


def resolve_case_raw(source: str | Path | dict) -> tuple[dict, str, Path]:
    """A case source (path, case name or raw dict) as ``(raw, where, base_dir)``.

    ``raw`` is the case table with its ``extends`` chain merged in (:func:`merge_tables`) and
    no ``extends`` key; ``where`` names the source in messages; ``base_dir`` is the directory
    of the case file (the working directory for a dict), from which its relative paths --
    ``extends`` and any part-file paths, including those inherited from a parent --
    resolve. A parent's ``extends`` resolves from the parent's own directory.
    """
    if isinstance(source, dict):
        where, base_dir, chain = "<case>", Path.cwd(), ()
        raw = source
    else:
        path = resolve_case_path(source)
        where, base_dir = str(path), path.resolve().parent
        chain = (path.resolve(),)
        raw = read_toml(path)
    return _resolve_extends(raw, where, base_dir, chain, base_dir), where, base_dir


def load_case(source: str | Path | dict, overrides: dict | list[str] | tuple = ()):
    """Load a case (path, case name, or raw dict) with overrides, as its system's dataclass.

    ``extends`` is merged first (:func:`resolve_case_raw`), then the overrides are applied."""
    from flexland.systems import case_class_for

    raw, where, base_dir = resolve_case_raw(source)
    raw = apply_overrides(raw, overrides)
    system = raw.get("system")
    if system is None:
        raise UserInputError(f"{where}: missing key 'system'")
    if not isinstance(system, str):
        raise UserInputError(f"{where}: key 'system' = {_show(system)}: expected a string (a system name)")
    cls = case_class_for(system, where)
    case = build_dataclass(cls, raw, where)
    return dataclasses.replace(case, source_dir=str(base_dir)) if hasattr(case, "source_dir") else case


# --- the resolved case as TOML ----------------------------------------------------------
LOADER_KEYS = ("source_dir",)          # set by load_case, never written
RESOLVED_NAME = "case.resolved.toml"


def _plain(value: Any, top: bool = False) -> Any:
    """Dataclasses -> dicts (``None`` fields omitted), tuples -> lists."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out = {}
        for f in dataclasses.fields(value):
            v = getattr(value, f.name)
            if v is None or (top and f.name in LOADER_KEYS):
                continue
            out[f.name] = _plain(v)
        return out
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def resolved_case_toml(case) -> str:
    """The whole case -- every key, defaults and inherited values included -- as TOML text.

    Loading the text from a file in the case's own directory gives back an equal case
    (relative paths in it resolve from there)."""
    import tomli_w

    name, system = getattr(case, "name", "?"), getattr(case, "system", "?")
    header = (f"# Resolved case '{name}' (system '{system}'): every key, defaults and inherited "
              "values included, as loaded by flexland; relative paths are from the case's directory\n")
    return header + tomli_w.dumps(_plain(case, top=True))


def write_resolved_case(case, out_dir: str | Path) -> Path:
    """Write ``out_dir/case.resolved.toml`` atomically (``.partial`` then rename)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    final = out_dir / RESOLVED_NAME
    partial = final.with_name(final.name + ".partial")
    partial.write_text(resolved_case_toml(case), encoding="utf-8")
    os.replace(partial, final)
    return final


def case_to_dict(case) -> dict:
    return dataclasses.asdict(case)
