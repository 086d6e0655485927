"""Case files: TOML -> frozen dataclasses, with one-line validation errors.

A case file names its ``system`` (a registered system name); the system module declares the case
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
import os
from pathlib import Path
from typing import Any

from flexland.errors import UserInputError
from flexland.schema import (  # noqa: F401  (re-exported: the case API callers use)
    _show, apply_overrides, build_dataclass, parse_override, quantity, read_toml, section)
from flexland.systems.registry import get_system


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
    system = child.get("system", parent.get("system"))
    return merge_tables(_rebase_part_paths(parent, system, parent_path.parent, base_dir), child)


def _rebase_part_paths(raw: dict, system: Any, from_dir: Path, to_dir: Path) -> dict:
    """``raw`` (a parent case read in ``from_dir``) with the relative part-file paths its
    system declares (``SystemSpec.part_keys``) rewritten to resolve from ``to_dir``, the
    directory of the file that extends it: a path means what it says in the file that says it."""
    if not isinstance(system, str) or from_dir.resolve() == to_dir.resolve():
        return raw
    try:
        keys = get_system(system, "<case>").part_keys
    except UserInputError:          # an unknown system is reported once the case is built
        return raw
    out = copy.deepcopy(raw)
    for key in keys:
        *heads, last = key.split(".")
        table = out
        for head in heads:
            table = table.get(head) if isinstance(table, dict) else None
        value = table.get(last) if isinstance(table, dict) else None
        if isinstance(value, str) and value and not Path(value).is_absolute():
            table[last] = os.path.relpath(from_dir.resolve() / value, to_dir.resolve())
    return out


def resolve_case_raw(source: str | Path | dict) -> tuple[dict, str, Path]:
    """A case source (path, case name or raw dict) as ``(raw, where, base_dir)``.

    ``raw`` is the case table with its ``extends`` chain merged in (:func:`merge_tables`) and
    no ``extends`` key; ``where`` names the source in messages; ``base_dir`` is the directory
    of the case file (the working directory for a dict), from which its relative paths
    resolve. A parent's ``extends`` and the part-file paths a parent sets resolve from the
    parent's own directory (they are rebased onto ``base_dir`` when merged).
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

    raw, where, base_dir = resolve_case_raw(source)
    raw = apply_overrides(raw, overrides)
    system = raw.get("system")
    if system is None:
        raise UserInputError(f"{where}: missing key 'system'")
    if not isinstance(system, str):
        raise UserInputError(f"{where}: key 'system' = {_show(system)}: expected a string (a system name)")
    cls = get_system(system, where).case_class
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
