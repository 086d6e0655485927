"""What a mechanism declares about itself: one :class:`SystemSpec` per ``systems/<name>.py``.

Code above the engines (metrics, reports, studies, campaigns, diagnosis) reads these
declarations and never names a system or one of its channels. A spec holds:

* ``channels``: every channel the engines write, with unit and meaning; per-leg or
  per-adapter channels are one :class:`ChannelSpec` with a ``count`` (a *family*);
* ``headline``: the metrics of the comparison table, summary.json and campaign peaks;
  ``study``: the metrics of a sweep's summary (e.g. the envelope over legs);
* ``limits``: which headline metric each ``[limits]`` key bounds;
* the impact-energy scale (energy-balance check), where gravity lives in the case, the
  keys a synthetic campaign varies, roles used by alignment and diagnosis, and overrides
  that make a run short enough for smoke and conformance tests;
* ``causes``: how each cause of the diagnosis catalog becomes a model extension of this
  system (dotted case overrides or a model switch).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Callable, Mapping

from flexland.results import ChannelSpec  # noqa: F401  (re-exported: systems declare channels)

G0 = 9.80665  # standard gravity: the unit "g" of reported accelerations
REDUCTIONS = ("max", "min", "max_abs", "final", "mean_rate")
# generic roles a system maps to its channels (``SystemSpec.roles``), read by alignment and
# diagnosis: body acceleration, buffer load, buffer stroke, ground contact force
ROLE_ACCEL, ROLE_LOAD, ROLE_STROKE, ROLE_CONTACT_FORCE = "accel", "load", "stroke", "contact_force"


@dataclass(frozen=True)
class Metric:
    """One scalar figure of a run, computed from a channel.

    ``key`` carries its unit (``peak_accel_g``, ``max_stroke_m``); value = reduction of
    ``channel`` (SI) times ``scale``. With ``over_family`` the channel names a family and
    the reduction runs over all its members (envelope over legs). ``display_scale`` and
    ``display_unit`` turn the value into report units. ``filterable``: a sensor low-pass
    applies (accelerations, loads), or not (displacements). ``onset``: report the rise
    time (time to half peak) of this metric's channel in the verdict. ``in_table``: a row
    of the comparison table (else only in comparison.json / summary.json).
    """

    key: str
    channel: str
    label: str
    unit: str
    reduce: str = "max"
    scale: float = 1.0
    display_scale: float = 1.0
    display_unit: str = ""
    over_family: bool = False
    filterable: bool = True
    onset: bool = False
    in_table: bool = True

    def __post_init__(self):
        if self.reduce not in REDUCTIONS:
            raise ValueError(f"metric {self.key}: reduce {self.reduce!r} not in {REDUCTIONS}")

    @property
    def shown_unit(self) -> str:
        return self.display_unit or self.unit


@dataclass(frozen=True)
class Param:
    """A fitted parameter of a cause: a dotted case key or a named transform."""

    name: str
    lo: float
    hi: float
    log: bool = False
    unit: str = ""

    def value(self, u: float) -> float:
        """Map u in [0, 1] to the physical value (log-uniform when ``log``)."""
        u = min(max(float(u), 0.0), 1.0)
        if self.log:
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))

    def unit_of(self, v: float) -> float:
        if self.log:
            return (math.log(v) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (v - self.lo) / (self.hi - self.lo)


@dataclass(frozen=True)
class CauseModel:
    """How one catalog cause extends this system's model.

    Either ``params`` + ``to_overrides`` ((case, {param: value}) -> {dotted key: value}),
    or ``model`` naming another model of the system (e.g. ``"flexible"``) with no
    parameters. ``seeds``: (features, case) -> list of {param: value} fit starts.
    ``forms``: wider model forms of the same cause (more parameters, this form nested in
    each); diagnose fits them all and BIC picks the form."""

    params: tuple = ()
    to_overrides: Callable | None = None
    model: str = "rigid"
    seeds: Callable | None = None
    form: str = ""  # name of this model form (e.g. "constant exponent")
    forms: tuple = ()  # nested second-level forms (CauseModel each); BIC chooses among them
    # the model element the cause changes (e.g. "buffer"): two causes of one element are
    # separate terms of one force law (diagnose's "element" pair order); "" = unstated
    element: str = ""
    # (case, fitted values) -> frequency of the mode the cause adds [Hz], or None: a fit above
    # the analysis band is not named (flexland/validation/band.py)
    mode_frequency_hz: Callable | None = None


ALIGN_ONSET, ALIGN_RECORD_START = "onset", "record_start"


@dataclass(frozen=True)
class RecordWindow:
    """How validation aligns and windows a measured record of this system (read by
    :func:`flexland.validation.fit.settings_for`; a campaign's ``[analysis]`` keys override).

    ``align``: ``"onset"`` (a touchdown: the instant is seeded by onset detection and fitted
    within +-``max_offset_s``) or ``"record_start"`` (no touchdown, e.g. a roll record: data
    time zero is model time zero up to a clock offset fitted within +-``max_offset_s``).
    ``window_s``: compared length after ``start_s`` (record start: skip e.g. a ramp).
    ``None``: the validation layer's default."""

    align: str = ALIGN_ONSET
    window_s: float = 0.45
    start_s: float = 0.0
    max_offset_s: float | None = None
    lowpass_hz: float | None = None
    fit_step_s: float | None = None

    def __post_init__(self):
        if self.align not in (ALIGN_ONSET, ALIGN_RECORD_START):
            raise ValueError(f"record align {self.align!r}: expected {ALIGN_ONSET!r} or "
                             f"{ALIGN_RECORD_START!r}")


def direct_overrides(case, values: dict) -> dict:
    """Cause parameters that are dotted case keys, applied as they are."""
    return dict(values)


@dataclass(frozen=True)
class SystemSpec:
    name: str
    case_class: type
    models: tuple  # e.g. ("rigid", "flexible")
    channels: tuple  # of ChannelSpec
    headline: tuple  # of Metric
    impact_energy_j: Callable  # case -> kinetic energy at touchdown [J]
    gravity_key: str  # dotted case key of the gravity magnitude [m/s^2]
    description: str = ""
    study: tuple = ()  # of Metric; defaults to the headline metrics
    limits: Mapping[str, str] = field(default_factory=dict)  # [limits] key -> headline key
    engines: Mapping[str, tuple] = field(default_factory=lambda: {"exudyn": ("rigid",)})
    energy_tolerance: float = 0.02  # max |energy error| / impact energy, per model (default)
    energy_tolerances: Mapping[str, float] = field(default_factory=dict)  # model -> tolerance
    smoke_overrides: Mapping[str, Any] = field(default_factory=dict)
    plot_channels: tuple = ()  # channels of the report figure, in panel order
    roles: Mapping[str, str] = field(default_factory=dict)  # generic role -> channel
    onset_channels: tuple = ()  # channels whose rise marks touchdown, in preference order
    campaign_conditions: Mapping[str, tuple] = field(default_factory=dict)  # key -> values[i % n] of run i
    causes: Mapping[str, CauseModel] = field(default_factory=dict)
    cause_notes: Mapping[str, str] = field(default_factory=dict)  # id -> why not applicable
    default_case: str = ""  # case name in cases/ (or embedded) that exercises the system
    part_keys: tuple = ()  # dotted keys naming FE part files (tests may coarsen their meshes)
    mode_count_key: str = ""  # dotted key of the flexible model's CB mode count, if any
    mode_count_max_key: str = ""  # dotted key of the largest mode count the cache holds
    convergence_metrics: tuple = ()  # headline keys judged by the mode convergence (default: table)
    auto_modes_key: str = ""  # dotted bool key: choose the mode count by convergence
    explain: Callable | None = None  # (case, {model: Result}) -> markdown lines: why the models differ
    record: RecordWindow = field(default_factory=RecordWindow)  # validation window/alignment

    def __post_init__(self):
        names = [(c.name, c.count > 0) for c in self.channels]
        if len(set(names)) != len(names):
            raise ValueError(f"system {self.name}: duplicate channel names")
        object.__setattr__(self, "limits", MappingProxyType(dict(self.limits)))
        object.__setattr__(self, "roles", MappingProxyType(dict(self.roles)))
        object.__setattr__(self, "engines", MappingProxyType(dict(self.engines)))
        object.__setattr__(self, "causes", MappingProxyType(dict(self.causes)))
        object.__setattr__(self, "cause_notes", MappingProxyType(dict(self.cause_notes)))
        object.__setattr__(self, "campaign_conditions",
                           MappingProxyType(dict(self.campaign_conditions)))
        object.__setattr__(self, "smoke_overrides", MappingProxyType(dict(self.smoke_overrides)))
        if not self.study:
            object.__setattr__(self, "study", tuple(self.headline))

    # -- channels ---------------------------------------------------------------------
    def channel_units(self) -> dict:
        """Every channel member name -> unit."""
        return {n: c.unit for c in self.channels for n in c.members()}

    def channel_spec(self, name: str) -> ChannelSpec:
        """The spec of a channel or family member (``strut_force_2`` -> family spec)."""
        for c in self.channels:
            if name in c.members():
                return c
        raise KeyError(f"system {self.name} declares no channel {name!r}")

    def family(self, name: str) -> tuple:
        """Member names of the family ``name`` (or of the single channel ``name``)."""
        for c in sorted(self.channels, key=lambda c: c.count == 0):
            if c.name == name:
                return c.members()
        raise KeyError(f"system {self.name} declares no channel {name!r}")

    def measured_channels(self) -> tuple:
        """Channels a drop test instruments (accelerometer, load cells, stroke gauge)."""
        return tuple(n for c in self.channels if c.measured for n in c.members())

    def expected_channels(self, model: str, case) -> tuple:
        """Member names a run of ``model`` on ``case`` must write (declared, for that model,
        and their ``when`` condition true)."""
        return tuple(n for c in self.channels
                     if (not c.models or model in c.models)
                     and (not c.when or bool(get_dotted(case, c.when)))
                     for n in c.members())

    def role(self, role: str) -> str | None:
        return self.roles.get(role)

    # -- metrics ----------------------------------------------------------------------
    def headline_metric(self, key: str) -> Metric:
        for m in self.headline:
            if m.key == key:
                return m
        raise KeyError(f"system {self.name} has no headline metric {key!r}")

    def convergence_keys(self) -> tuple:
        return tuple(self.convergence_metrics) or tuple(m.key for m in self.headline if m.in_table)

    def energy_tolerance_for(self, model: str) -> float:
        return float(self.energy_tolerances.get(model, self.energy_tolerance))

    def gravity_m_s2(self, case) -> float:
        return float(get_dotted(case, self.gravity_key))

    def supports(self, model: str, engine: str = "exudyn") -> bool:
        return model in self.engines.get(engine, ())


def get_dotted(obj, key: str):
    """``get_dotted(case, "drop.gravity_m_s2")``: a dotted attribute path."""
    for part in key.split("."):
        obj = getattr(obj, part)
    return obj


def replace_dotted(obj, key: str, value):
    """A copy of frozen dataclass ``obj`` with the dotted attribute ``key`` set."""
    head, _, rest = key.partition(".")
    if not rest:
        return dataclasses.replace(obj, **{head: value})
    return dataclasses.replace(obj, **{head: replace_dotted(getattr(obj, head), rest, value)})
