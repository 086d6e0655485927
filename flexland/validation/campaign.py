"""Measured campaigns: a directory with ``campaign.toml`` plus CSV files (DESIGN.md).

Time-series runs::

    case = "<case name>"               # case name in cases/ or a path relative to the campaign
    [sensors]                          # optional: what is known per channel
    <channel> = {lowpass_hz = 300}     # a known sensor low-pass (Butterworth, order 2)
    <channel> = {gain_known = true}    # trust the gauge calibration (no gain nuisance)
    [analysis]                         # optional: lowpass_hz (comparison filter), window_s,
                                       # max_offset_s, fit_step_s
    [[run]]
    file = "run_01.csv"                # columns: time [s], then any declared channels
    role = "calibrate"                 # or "validate"
    [run.condition]
    "<section>.<key>" = 2.0            # dotted case keys overridden for this run

Channels are those the case's system declares (``SystemSpec.channels``; a family's members
by their column names). Peak-only runs (a peaks table, e.g. a paper's test table) replace
``file`` by ``peaks``::

    [[run]]
    name = "all_legs"
    role = "calibrate"
    peaks = {peak_accel_g = 2.91, peak_strut_force_n = 0.988e5, max_stroke_m = 0.0998}

or name a CSV table at top level: ``peaks_file = "peaks.csv"`` with columns ``name, role``,
optional ``case``, peak keys, and condition columns (any column with a ``.`` in its name is a
dotted case key). Any run may name its own ``case`` (e.g. another landing condition).
Peak keys: a headline metric key of the system (``SystemSpec.headline``: value and unit as
declared there), or ``peak_<channel>_<unit>`` / ``max_<channel>_<unit>`` of a declared
channel or family member with unit ``g``, ``n``, ``m``, ``m_s2`` matching the channel's.
``peaks_uncertainty`` (relative, default 0.03) states the 1-sigma uncertainty of table peaks.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from flexland.case import load_case, read_toml, resolve_case_path, resolve_case_raw
from flexland.schema import apply_overrides, build_dataclass
from flexland.errors import UserInputError
from flexland.systems.registry import get_system, system_of
from flexland.systems.spec import G0, Metric
from flexland.validation.campaign_schema import (
    check_campaign_data,
    check_campaign_toml,
    read_csv_rows,
)

ROLES = ("calibrate", "validate")
PEAK_PREFIXES = ("peak", "max")
PEAK_UNITS = MappingProxyType({"g": ("m/s^2", G0), "n": ("N", 1.0), "m": ("m", 1.0),
                               "m_s2": ("m/s^2", 1.0)})  # key suffix -> (channel SI unit, SI/unit)
_TOP_KEYS = frozenset({"case", "description", "run", "sensors", "analysis", "peaks_file", "peaks_uncertainty",
             "notes", "name"})
_RUN_KEYS = frozenset({"file", "role", "condition", "name", "peaks", "notes", "case"})
_SENSOR_KEYS = frozenset({"lowpass_hz", "gain_known", "order"})


@dataclass
class Run:
    name: str
    role: str
    condition: dict
    time_s: np.ndarray | None = None  # None for a peak-only run
    channels: dict = field(default_factory=dict)  # channel -> samples (SI)
    peaks: dict = field(default_factory=dict)  # peak key -> value in the key's unit
    source: str = ""
    case_source: str = ""  # per-run case (e.g. another landing condition); "" = campaign case
    peak_metrics: dict = field(default_factory=dict)  # peak key -> Metric computing it

    @property
    def is_peaks(self) -> bool:
        return self.time_s is None


@dataclass
class Campaign:
    directory: Path
    case_source: str
    runs: list
    sensors: dict
    analysis: dict
    peaks_uncertainty: float = 0.03
    description: str = ""
    system: str = ""  # name of the campaign case's system

    def by_role(self, role: str) -> list:
        return [r for r in self.runs if r.role == role]

    _raw: dict = field(default_factory=dict, repr=False, compare=False)  # source -> resolved

    def case_for(self, run: Run, extra: dict | None = None):
        """The run's case: campaign case + run condition + extra overrides (e.g. a cause).
        The case file is read and its ``extends`` chain resolved once per campaign (a fit
        loads a case per simulation); overrides and validation as :func:`load_case`."""
        ov = dict(run.condition)
        ov.update(extra or {})
        src = run.case_source or self.case_source
        if src not in self._raw:
            self._raw[src] = resolve_case_raw(src)
        raw, where, base_dir = self._raw[src]
        return _case_from_raw(raw, where, base_dir, ov)

    def spec(self):
        """The SystemSpec of the campaign case."""
        return get_system(self.system)


def _case_from_raw(raw: dict, where: str, base_dir: Path, overrides: dict):
    """:func:`flexland.case.load_case` on an already resolved case table."""
    raw = apply_overrides(raw, overrides)  # a copy
    system = raw.get("system")
    if not isinstance(system, str):
        return load_case(raw, {})  # the loader's own message for a missing or bad system
    case = build_dataclass(get_system(system, where).case_class, raw, where)
    return dataclasses.replace(case, source_dir=str(base_dir)) if hasattr(case, "source_dir") else case


def parse_peak_key(key: str, spec) -> Metric | None:
    """The metric a peak key names on system ``spec``: one of its headline metrics
    (``peak_accel_g``), or the maximum of a declared channel in the key's unit
    (``peak_<channel>_<unit>``); None when the system declares no such figure."""
    for m in spec.headline:
        if m.key == key:
            return m
    for name, unit in spec.channel_units().items():
        for prefix in PEAK_PREFIXES:
            for suffix, (si_unit, factor) in PEAK_UNITS.items():
                if unit == si_unit and key == f"{prefix}_{name}_{suffix}":
                    shown = "g" if suffix == "g" else si_unit
                    return Metric(key, name, f"{prefix} {name}", shown, scale=1.0 / factor)
    return None


def expected_peak_keys(spec) -> str:
    return (f"a headline metric of system {spec.name} ({', '.join(m.key for m in spec.headline)}) "
            f"or peak_<channel>_<{'|'.join(PEAK_UNITS)}> of a declared channel")


def declared_channels(spec) -> str:
    """The system's channels for messages (families as ``name[1..n]``)."""
    return ", ".join(dict.fromkeys(c.label() for c in spec.channels))


def _load_csv(path: Path, spec) -> tuple[np.ndarray, dict]:
    """Read a time-series CSV of system ``spec``'s channels; one-line errors name the file,
    line and column."""
    if not path.is_file():
        raise UserInputError(f"{path}: file not found")
    rows = read_csv_rows(path)
    if not rows:
        raise UserInputError(f"{path}: empty file (expected a header 'time,<channels>' and data rows)")
    header = [h.strip() for h in rows[0]]
    if not header or header[0] not in ("time", "time_s"):
        raise UserInputError(f"{path}: line 1: first column must be 'time' [s], got {header[0]!r}")
    declared = spec.channel_units()
    for j, h in enumerate(header[1:], start=2):
        if h not in declared:
            raise UserInputError(f"{path}: line 1, column {j}: unknown channel {h!r} (system "
                                 f"{spec.name} declares {declared_channels(spec)})")
        if header.count(h) > 1:
            raise UserInputError(f"{path}: line 1, column {j}: duplicated channel {h!r}")
    if len(header) < 2:
        raise UserInputError(f"{path}: line 1: no channel columns after 'time'")
    if len(rows) < 11:
        raise UserInputError(f"{path}: only {len(rows) - 1} data rows (expected at least 10)")
    data = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise UserInputError(f"{path}: line {i}: {len(row)} values, header has {len(header)}")
        for j, cell in enumerate(row):
            try:
                v = float(cell)
            except ValueError:
                raise UserInputError(f"{path}: line {i}, column '{header[j]}': "
                                     f"not a number: {cell.strip()!r}") from None
            if not math.isfinite(v):
                raise UserInputError(f"{path}: line {i}, column '{header[j]}': "
                                     f"{cell.strip()!r} (NaN/inf not allowed)")
            data[i - 2, j] = v
    dt = np.diff(data[:, 0])
    bad = np.flatnonzero(dt <= 0)
    if bad.size:
        i = int(bad[0]) + 3  # line of the second sample of the offending pair
        kind = "duplicated" if dt[bad[0]] == 0 else "non-monotonic"
        raise UserInputError(f"{path}: line {i}, column 'time': {kind} time "
                             f"{data[bad[0] + 1, 0]!r} after {data[bad[0], 0]!r}")
    return data[:, 0].copy(), {h: data[:, j].copy() for j, h in enumerate(header) if j > 0}


def _check_condition(where: str, case_source: str, cond) -> tuple[dict, object]:
    """The flattened condition and the run's case loaded with it."""
    if not isinstance(cond, dict):
        raise UserInputError(f"{where}: 'condition' must be a table of dotted case keys")
    flat = _flatten(cond)
    try:
        case = load_case(case_source, flat)
    except UserInputError as exc:
        raise UserInputError(f"{where}: condition: {exc}") from None
    return flat, case


def _flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _check_peaks(where: str, peaks, spec) -> tuple[dict, dict]:
    """(peak key -> value, peak key -> Metric) of a run of system ``spec``."""
    if not isinstance(peaks, dict) or not peaks:
        raise UserInputError(f"{where}: 'peaks' must be a non-empty table like "
                             f"{{{spec.headline[0].key} = 2.9}}")
    out, metrics = {}, {}
    for k, v in peaks.items():
        metrics[k] = parse_peak_key(k, spec)
        if metrics[k] is None:
            raise UserInputError(f"{where}: unknown peak key {k!r} (expected {expected_peak_keys(spec)})")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise UserInputError(f"{where}: peak {k!r} = {v!r}: expected a finite number")
        out[k] = float(v)
    return out, metrics


def _role(where: str, role) -> str:
    if role not in ROLES:
        raise UserInputError(f"{where}: role {role!r}: expected one of {', '.join(ROLES)}")
    return role


def _load_peaks_table(path: Path, case_source: str) -> list:
    if not path.is_file():
        raise UserInputError(f"{path}: file not found")
    rows = read_csv_rows(path)
    if len(rows) < 2:
        raise UserInputError(f"{path}: empty peaks table (expected header name,role,<peaks>)")
    header = [h.strip() for h in rows[0]]
    for col in ("name", "role"):
        if col not in header:
            raise UserInputError(f"{path}: line 1: missing column {col!r}")
    spec = system_of(load_case(case_source))
    for j, h in enumerate(header, start=1):
        if h in ("name", "role", "notes", "case") or "." in h:
            continue
        if parse_peak_key(h, spec) is None:
            raise UserInputError(f"{path}: line 1, column {j}: unknown peak key {h!r} "
                                 f"(expected {expected_peak_keys(spec)})")
    runs = []
    for i, row in enumerate(rows[1:], start=2):
        where = f"{path}: line {i}"
        if len(row) != len(header):
            raise UserInputError(f"{where}: {len(row)} values, header has {len(header)}")
        rec = dict(zip(header, (c.strip() for c in row)))
        peaks, cond = {}, {}
        for h, cell in rec.items():
            if h in ("name", "role", "notes", "case") or cell == "":
                continue
            try:
                v = float(cell)
            except ValueError:
                raise UserInputError(f"{where}, column '{h}': not a number: {cell!r}") from None
            if not math.isfinite(v):
                raise UserInputError(f"{where}, column '{h}': {cell!r} (NaN/inf not allowed)")
            (cond if "." in h else peaks)[h] = v
        run_case = _resolve_case(path, path.parent, rec["case"], f"line {i} case") if rec.get("case") else ""
        cond, case = _check_condition(where, run_case or case_source, cond)
        peaks, metrics = _check_peaks(where, peaks, system_of(case))
        runs.append(Run(rec["name"], _role(where, rec["role"]), cond, peaks=peaks,
                        source=str(path), case_source=run_case, peak_metrics=metrics))
    return runs


def _resolve_case(toml: Path, d: Path, case_source, key: str = "case") -> str:
    if not isinstance(case_source, str):
        raise UserInputError(f"{toml}: key {key!r} = {case_source!r}: expected a case name or path")
    rel = d / case_source
    if case_source.endswith(".toml") and rel.is_file():
        case_source = str(rel)
    try:
        resolve_case_path(case_source)
        load_case(case_source)
    except UserInputError as exc:
        raise UserInputError(f"{toml}: key {key!r}: {exc}") from None
    return case_source


def load_campaign(directory: str | Path) -> Campaign:
    """Read and validate a campaign directory; raise UserInputError (one line) when bad."""
    d = Path(directory)
    toml = d / "campaign.toml"
    if not d.is_dir():
        raise UserInputError(f"{d}: campaign directory not found")
    raw = check_campaign_toml(read_toml(toml), toml)
    for k in raw:
        if k not in _TOP_KEYS:
            raise UserInputError(f"{toml}: unknown key {k!r} (expected {', '.join(sorted(_TOP_KEYS))})")
    if "case" not in raw or not isinstance(raw["case"], str):
        raise UserInputError(f"{toml}: missing key 'case' (a case name or case file path)")
    case_source = _resolve_case(toml, d, raw["case"])
    system = system_of(load_case(case_source))
    sensors = raw.get("sensors", {})
    for ch, spec in sensors.items():
        if ch not in system.channel_units():
            raise UserInputError(f"{toml}: [sensors]: unknown channel {ch!r} (system "
                                 f"{system.name} declares {declared_channels(system)})")
        if not isinstance(spec, dict) or any(k not in _SENSOR_KEYS for k in spec):
            raise UserInputError(f"{toml}: [sensors].{ch}: expected a table with keys "
                                 f"{', '.join(sorted(_SENSOR_KEYS))}")
    analysis = raw.get("analysis", {})
    for k in analysis:
        if k not in ("lowpass_hz", "window_s", "max_offset_s", "fit_step_s"):
            raise UserInputError(f"{toml}: [analysis]: unknown key {k!r}")
    runs = []
    seen = set()
    for i, spec in enumerate(raw.get("run", []), start=1):
        where = f"{toml}: run {i}"
        if not isinstance(spec, dict):
            raise UserInputError(f"{where}: expected a [[run]] table")
        for k in spec:
            if k not in _RUN_KEYS:
                raise UserInputError(f"{where}: unknown key {k!r} (expected {', '.join(sorted(_RUN_KEYS))})")
        role = _role(where, spec.get("role", "calibrate"))
        run_case = _resolve_case(toml, d, spec["case"], f"run {i} case") if "case" in spec else ""
        cond, case = _check_condition(where, run_case or case_source, spec.get("condition", {}))
        if "file" in spec and "peaks" in spec:
            raise UserInputError(f"{where}: give either 'file' or 'peaks', not both")
        if "file" in spec:
            path = d / spec["file"]
            t, chans = _load_csv(path, system_of(case))
            name = spec.get("name", Path(spec["file"]).stem)
            run = Run(name, role, cond, t, chans, source=str(path))
        elif "peaks" in spec:
            name = spec.get("name", f"run_{i:02d}")
            peaks, metrics = _check_peaks(where, spec["peaks"], system_of(case))
            run = Run(name, role, cond, peaks=peaks, source=str(toml), peak_metrics=metrics)
        else:
            raise UserInputError(f"{where}: missing key 'file' (time series) or 'peaks' (peak table)")
        run.case_source = run_case
        runs.append(run)
    if "peaks_file" in raw:
        runs += _load_peaks_table(d / raw["peaks_file"], case_source)
    for r in runs:
        if r.name in seen:
            raise UserInputError(f"{toml}: duplicated run name {r.name!r}")
        seen.add(r.name)
    if not runs:
        raise UserInputError(f"{toml}: no runs (expected [[run]] tables or peaks_file)")
    if not any(r.role == "calibrate" for r in runs):
        raise UserInputError(f"{toml}: no run with role 'calibrate' (nothing to fit on)")
    unc = raw.get("peaks_uncertainty", 0.03)
    if isinstance(unc, bool) or not isinstance(unc, (int, float)) or not 0 < unc < 1:
        raise UserInputError(f"{toml}: peaks_uncertainty = {unc!r}: expected a number in (0, 1)")
    return check_campaign_data(Campaign(d, case_source, runs, sensors, analysis, float(unc),
                                        raw.get("description", ""), system.name))
