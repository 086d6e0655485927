"""Case files: TOML -> frozen dataclasses, with one-line validation errors.

A case file names its ``system`` (e.g. ``"drop_rig"``); the system module declares the case
schema as nested frozen dataclasses whose fields carry SI units in their names and bounds in
their metadata (:func:`quantity`). Every value, from the file or from a ``--set`` override,
passes the same checks: unknown key (with a "did you mean"), missing key, wrong type,
non-finite or out-of-bounds value, and cross-field checks (``validate()`` on a section).
"""
from __future__ import annotations

import dataclasses
import difflib
import math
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


def _check_value(where: str, key: str, value: Any, ftype: Any, meta: dict) -> Any:
    """Return the value converted to ``ftype`` or raise UserInputError."""
    ftype = _unwrap_optional(ftype)
    if ftype is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UserInputError(f"{where}: key '{key}' = {value!r}: expected a number")
        value = float(value)
        if not math.isfinite(value):
            raise UserInputError(f"{where}: key '{key}' = {value!r}: expected a finite number")
    elif ftype is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise UserInputError(f"{where}: key '{key}' = {value!r}: expected an integer")
    elif ftype is bool:
        if not isinstance(value, bool):
            raise UserInputError(f"{where}: key '{key}' = {value!r}: expected true or false")
    elif ftype is str:
        if not isinstance(value, str):
            raise UserInputError(f"{where}: key '{key}' = {value!r}: expected a string")
    elif typing.get_origin(ftype) is tuple:
        if not isinstance(value, (list, tuple)):
            raise UserInputError(f"{where}: key '{key}' = {value!r}: expected a list")
        inner = typing.get_args(ftype)[0]
        value = tuple(_check_value(where, key, v, inner, {}) for v in value)
    choices = meta.get("choices")
    if choices is not None and value not in choices:
        raise UserInputError(
            f"{where}: key '{key}' = {value!r}: expected one of {', '.join(map(repr, choices))}")
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        for bound, ok in (("gt", lambda a, b: a > b), ("ge", lambda a, b: a >= b),
                          ("lt", lambda a, b: a < b), ("le", lambda a, b: a <= b)):
            b = meta.get(bound)
            if b is not None and not ok(value, b):
                raise UserInputError(
                    f"{where}: key '{key}' = {value!r}: expected {_describe_bounds(meta)}")
    return value


def _suggest(name: str, options) -> str:
    close = difflib.get_close_matches(name, list(options), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def build_dataclass(cls, raw: dict, where: str, prefix: str = ""):
    """Build frozen dataclass ``cls`` from a dict, validating every key."""
    if not isinstance(raw, dict):
        raise UserInputError(f"{where}: key '{prefix.rstrip('.')}' = {raw!r}: expected a table")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    hints = typing.get_type_hints(cls)
    for key in raw:
        if key not in fields:
            raise UserInputError(
                f"{where}: unknown key '{prefix}{key}'{_suggest(key, fields)}")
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
    validate = getattr(obj, "validate", None)
    if validate is not None:
        problem = validate()
        if problem:
            raise UserInputError(f"{where}: {problem}")
    return obj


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
    except tomllib.TOMLDecodeError:
        parsed = value  # bare word: a string
    return key, parsed


def apply_overrides(raw: dict, overrides: dict[str, Any] | list[str] | tuple = ()) -> dict:
    """Return a copy of ``raw`` with dotted-key overrides set (validated later with the rest)."""
    import copy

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


def read_toml(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"{path}: file not found")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{path}: not valid TOML: {exc}") from None


def resolve_case_path(name_or_path: str | Path) -> Path:
    """A path, or a case name in the repository's ``cases/`` or the embedded defaults."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        return p
    for base in (Path.cwd() / "cases", Path(__file__).parent / "data" / "cases"):
        candidate = base / f"{p.name}.toml"
        if candidate.is_file():
            return candidate
    raise UserInputError(f"case {str(name_or_path)!r}: no such file or case name")


def load_case(source: str | Path | dict, overrides: dict | list[str] | tuple = ()):
    """Load a case (path, case name, or raw dict) with overrides, as its system's dataclass."""
    from flexland.systems import case_class_for

    if isinstance(source, dict):
        raw, where = source, "<case>"
        base_dir = Path.cwd()
    else:
        path = resolve_case_path(source)
        raw, where = read_toml(path), str(path)
        base_dir = path.resolve().parent
    raw = apply_overrides(raw, overrides)
    system = raw.get("system")
    if system is None:
        raise UserInputError(f"{where}: missing key 'system'")
    cls = case_class_for(system, where)
    case = build_dataclass(cls, raw, where)
    return dataclasses.replace(case, source_dir=str(base_dir)) if hasattr(case, "source_dir") else case


def case_to_dict(case) -> dict:
    return dataclasses.asdict(case)
