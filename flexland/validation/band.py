"""The analysis-band rule (session 8 of the diagnosis study, issue 15): a cause whose fitted
model is a mode above the analysis low-pass cut-off is not named.

The diagnosis compares model and data after the analysis low-pass (``Settings.lowpass_hz``,
150 Hz on the drop rig). A lumped structural mode fitted above that cut-off is not resolved in
the compared band: what it changes there is quasi-static (the mass it takes from the carriage,
a series compliance), not structural dynamics. In the session-7 study both null false
positives were such modes — the truth rig's own stiff leg (351 Hz vs 357 Hz, 405 Hz vs 408 Hz)
— while every true structural effect was fitted at 35-81 Hz. A cause declares its mode
frequency through ``CauseModel.mode_frequency_hz`` ((case, values) -> Hz); causes without it
are never above the band.
"""
from __future__ import annotations

import math


def mode_frequency_hz(spec, cause_id: str, case, params: dict) -> float | None:
    """The fitted mode frequency of ``cause_id`` from ``params`` (a single or pair fit's
    values), or None when the cause declares none or its parameters are absent."""
    model = spec.causes.get(cause_id)
    fn = getattr(model, "mode_frequency_hz", None)
    if fn is None:
        return None
    try:
        f = fn(case, params)
    except KeyError:
        return None
    return float(f) if f is not None and math.isfinite(f) else None


def mark(entries: list, spec, case, lowpass_hz: float) -> None:
    """Record on each scored fit (single cause ``A`` or pair ``A+B``) the mode frequency of
    every part that declares one and ``above_band`` = any of them above ``lowpass_hz``."""
    for e in entries or []:
        freqs = {}
        for cid in e["cause"].split("+"):
            f = mode_frequency_hz(spec, cid, case, e["params"])
            if f is not None:
                freqs[cid] = f
        e["mode_frequency_hz"] = freqs
        e["above_band"] = any(f > lowpass_hz for f in freqs.values())


def in_band(entries: list | None) -> list | None:
    """The fits that may name a cause (none of their modes above the band)."""
    return None if entries is None else [e for e in entries if not e.get("above_band")]


def note(ranking: list, lowpass_hz: float) -> str:
    """Report text for the causes kept out by the rule (empty when none)."""
    out = [f"{e['cause']} fitted a mode at {max(e['mode_frequency_hz'].values()):.0f} Hz (dBIC "
           f"{e['delta_bic']:.0f}), above the {lowpass_hz:g} Hz analysis band: not named (a stiff "
           "mode the nominal model lacks, e.g. the rig's own leg: give the case its known mode)"
           for e in ranking if e.get("above_band")]
    return ("; " + "; ".join(out)) if out else ""
