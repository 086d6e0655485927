"""The pair order rule of :mod:`flexland.validation.compete` (session 5): a supported pair is
named in the order of each part's own effect, a relabelling after the naming decision. Pure
logic on a fake evaluator and tiny ranking dicts (no simulation)."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from flexland.validation import compete

T = np.linspace(0.0, 0.1, 201)


class _Param:
    def __init__(self, name):
        self.name = name


class _Cause:
    """A cause whose model signal is the baseline plus ``gain`` x its parameter."""

    def __init__(self, cid, pname):
        self.id, self.params, self.model = cid, (_Param(pname),), "rigid"

    def overrides(self, case, values):
        return {self.params[0].name: values[self.params[0].name]}


def _fake_ev(noise=None):
    base = {"accel": SimpleNamespace(t=T, y=np.sin(40 * T)), "force": SimpleNamespace(t=T, y=np.cos(30 * T))}
    runs = [SimpleNamespace(name=n, is_peaks=False) for n in ("r1", "r2")]

    def traces(run, ov, channels, model):
        # parameter "a" moves accel, "b" moves force; run r2 sees half of every effect
        k = 0.5 if run.name == "r2" else 1.0
        out = {}
        for c in channels:
            y = base[c].y + k * (ov.get("a", 0.0) if c == "accel" else ov.get("b", 0.0))
            out[c] = SimpleNamespace(t=T, y=y, at=lambda tq, y=y: np.interp(tq, T, y))
        return out

    return SimpleNamespace(
        campaign=SimpleNamespace(by_role=lambda role: runs),
        nominal={r.name: base for r in runs},
        prepared={r.name: SimpleNamespace(y={"accel": None, "force": None}) for r in runs},
        raw_noise={r.name: noise or {"accel": 0.1, "force": 0.1} for r in runs},
        base_case=lambda run: None, _traces=traces)


def test_part_effect_is_rms_change_over_noise_best_channel_weakest_run():
    ev = _fake_ev()
    # accel moved by 2.0 in r1 and 1.0 in r2: weakest run 1.0 / 0.1 noise = 10 sigma
    assert np.isclose(compete.part_effect(ev, _Cause("A", "a"), {"a": 2.0}), 10.0)
    ev2 = _fake_ev({"accel": 0.4, "force": 0.1})
    assert np.isclose(compete.part_effect(ev2, _Cause("A", "a"), {"a": 2.0}), 2.5)


def test_pair_parts_are_split_and_the_larger_own_effect_is_named_first():
    ev = _fake_ev()
    causes = {"A": _Cause("A", "a"), "B": _Cause("B", "b")}
    effects = compete.pair_part_effects(ev, ("A", "B"), {"a": 0.3, "b": 1.2},
                                        lambda key, spec: causes[key[0]], None)
    assert np.isclose(effects["A"], 1.5) and np.isclose(effects["B"], 6.0)
    order = compete.order_pair(["A", "B"], effects)
    assert order["swapped"] and order["order"] == ["B", "A"] and order["from"] == "pair"
    kept = compete.order_pair(["A", "B"], {"A": 6.0, "B": 1.5})
    assert not kept["swapped"] and kept["order"] == ["A", "B"]
    # unknown or equal effects keep the BIC order
    assert not compete.order_pair(["A", "B"], {"A": float("nan"), "B": 3.0})["swapped"]
    assert not compete.order_pair(["A", "B"], {"A": 3.0, "B": 3.0})["swapped"]


def test_apply_order_swaps_ranks_and_restates_the_pair_against_the_new_first():
    a = {"cause": "A", "bic": 100.0, "secondary": False}
    b = {"cause": "B", "bic": 130.0, "secondary": True,
         "pair": {"delta_bic_over_top": 25.0, "validate_error": 0.1}}  # pair BIC 75
    c = {"cause": "C", "bic": 140.0}
    ranking = [a, b, c]
    compete.apply_order(ranking, {"swapped": False})
    assert [e["cause"] for e in ranking] == ["A", "B", "C"]
    compete.apply_order(ranking, {"swapped": True})
    assert [e["cause"] for e in ranking] == ["B", "A", "C"]
    assert ranking[1]["secondary"] and not ranking[0]["secondary"]
    assert np.isclose(ranking[1]["pair"]["delta_bic_over_top"], 130.0 - 75.0)


def test_bad_partner_or_order_option_is_user_input(tmp_path):
    import pytest

    from flexland.errors import UserInputError
    from flexland.validation.diagnose import diagnose
    with pytest.raises(UserInputError, match="pair_order"):
        diagnose(tmp_path, pair_order="size")
    with pytest.raises(UserInputError, match="partners"):
        diagnose(tmp_path, partners="some")


def test_study_summary_counts_order_changes_and_undoes_them_exactly():
    from benchmarks.diagnose_summary import clopper_pearson, summarise
    lo, hi = clopper_pearson(1, 30)
    assert 0.0008 < lo < 0.0009 and 0.17 < hi < 0.175  # exact binomial, 1 of 30
    assert clopper_pearson(0, 30)[0] == 0.0

    def row(name, exp, sec, named, rank2, by_bic=None):
        order = ({"by_bic": by_bic, "order": [named, rank2], "swapped": True, "effects": {}}
                 if by_bic else None)
        return {"scenario": name, "expected": exp, "secondary": sec, "named": named, "rank2": rank2,
                "named_secondary": rank2 if by_bic else None, "order": order, "gain": 0.9,
                "wall_s": 1.0, "snr_weakest_run": 6.0, "form": "", "sizing": None}
    rows = [row("a", "gas", "seal", "gas", "seal", by_bic=["seal", "gas"]),  # swap right
            row("b", "ground", "seal", "seal", "ground", by_bic=["ground", "seal"]),  # swap wrong
            row("c", "gas", None, "gas", "seal"), row("n", None, None, None, "gas"),
            dict(row("x", "seal", "gas", None, None), not_sized=True)]
    s = summarise(rows)
    assert s["n_two"] == 2 and s["not_sized"] == ["x"] and s["n_null"] == 1
    assert [c["right"] for c in s["order_changes"]] == [True, False]
    assert s["top1_accuracy"] == 2 / 3 and s["secondary_second"] == 0.5
    assert s["bic_order"]["top1_correct"] == 2 and s["bic_order"]["secondary_second_count"] == 1


def _ranked(top_score=0.70):
    """Ranked single fits (top A) and pair fits of A with B and C (pair BIC = BIC of A - gain)."""
    a = {"cause": "A", "bic": 100.0, "delta_bic": 200.0, "score": top_score}
    b = {"cause": "B", "bic": 180.0, "delta_bic": 120.0, "score": 0.30}
    c = {"cause": "C", "bic": 190.0, "delta_bic": 110.0, "score": 0.20}

    def pair(partner, dbic_over_top, score):
        return {"cause": "A+" + partner, "bic": 100.0 - dbic_over_top, "delta_bic": 200.0 + dbic_over_top,
                "score": score, "validate_error": 0.1, "calibrate_error": 0.1, "params": {}}
    return [a, b, c], pair


def test_secondary_gate_drops_a_pair_that_fits_better_but_does_not_predict_better():
    from flexland.validation import diagnose as dg
    assert dg.MIN_SECONDARY_GAIN == 0.10 and "secondary_calibration.json" in dg.SECONDARY_GAIN_FROM
    # C's pair is best by BIC (+40 > 10) but lifts the validate gain by 0.05 only: no secondary,
    # ranks unchanged, the extended model is the top cause alone
    ranking, pair = _ranked()
    pairs = [pair("B", 15.0, 0.95), pair("C", 40.0, 0.75)]
    gate, ext = dg.secondary_decision(ranking, pairs)
    assert [e["cause"] for e in ranking] == ["A", "B", "C"] and not any(e.get("secondary") for e in ranking)
    assert ext is ranking[0] and gate["partner"] == "C" and not gate["passed"]
    assert gate["failed_on"] == "validate_gain" and np.isclose(gate["score_over_top"], 0.05)
    # the same best pair lifting the gain by 0.15: C is the secondary, the pair the extended model
    ranking, pair = _ranked()
    pairs = [pair("B", 15.0, 0.95), pair("C", 40.0, 0.85)]
    gate, ext = dg.secondary_decision(ranking, pairs)
    assert [e["cause"] for e in ranking] == ["A", "C", "B"] and ranking[1]["secondary"]
    assert gate["passed"] and ext["cause"] == "A+C"
    # the BIC test still applies: +8 over the top alone is no secondary whatever the gain
    ranking, pair = _ranked()
    gate, ext = dg.secondary_decision(ranking, [pair("B", 8.0, 0.99)])
    assert gate["failed_on"] == "delta_bic" and ext is ranking[0] and not ranking[1].get("secondary")
    # no pair fits: no gate, the top alone
    ranking, _ = _ranked()
    assert dg.secondary_decision(ranking, None) == (None, ranking[0])


def test_pair_order_default_is_element():
    import inspect

    from flexland.validation.diagnose import diagnose
    assert inspect.signature(diagnose).parameters["pair_order"].default == "element"
    assert inspect.signature(diagnose).parameters["partners"].default == "all"


def test_validate_order_names_the_member_that_predicts_the_held_out_run_better_first():
    """Session 5c: a supported pair (A by BIC, B secondary) is relabelled by the members'
    single-fit validate scores; within the tie the BIC order stays; the extended model's gain
    moves with the name (the decision is unchanged)."""
    from flexland.validation import diagnose as dg
    assert dg.ORDER_TIE == 0.01
    # the seal case: A (seal) leads by calibrate BIC but predicts the validate run worse than B
    ranking, pair = _ranked(top_score=0.24)
    gate, ext = dg.secondary_decision(ranking, [pair("B", 40.0, 0.85), pair("C", 5.0, 0.5)])
    assert gate["passed"] and [e["cause"] for e in ranking[:2]] == ["A", "B"]
    order = dg.validate_order(ranking, ext)
    assert order["from"] == "validate" and order["swapped"] and order["by_bic"] == ["A", "B"]
    assert order["order"] == ["B", "A"] and order["scores"] == {"A": 0.24, "B": 0.30}
    assert [e["cause"] for e in ranking] == ["B", "A", "C"]
    assert ranking[1]["secondary"] and not ranking[0]["secondary"]
    assert ranking[0]["extended_score"] == 0.85  # the pair's gain, now under B's name
    assert "swapped from the BIC order" in dg._order_note(order)
    # the top predicts better, or the scores tie within 0.01: the BIC order stays
    for top_score in (0.70, 0.295):
        ranking, pair = _ranked(top_score=top_score)
        _, ext = dg.secondary_decision(ranking, [pair("B", 40.0, 0.95)])
        order = dg.validate_order(ranking, ext)
        assert not order["swapped"] and [e["cause"] for e in ranking] == ["A", "B", "C"]
        assert "as the BIC order" in dg._order_note(order)


def test_secondary_gate_constant_matches_its_calibration_rows():
    """MIN_SECONDARY_GAIN against the committed session-4/5 rows it was derived from
    (benchmarks/diagnose_secondary.py): 2 of 60 spurious secondaries reach it, every correct
    secondary passes."""
    from benchmarks.diagnose_secondary import secondary_calibration, table
    from flexland.validation.diagnose import MIN_SECONDARY_GAIN
    doc = secondary_calibration()
    row = table(doc["rows"], doc["n_single_cause_campaigns"], (MIN_SECONDARY_GAIN,))[0]
    assert doc["n_single_cause_campaigns"] == 60 and row["false_secondary"] == 2
    assert row["correct_secondary_kept"] == row["n_correct_secondary"] == 14
    no_gate = table(doc["rows"], 60, (None,))[0]
    assert no_gate["false_secondary"] == 30


def test_order_calibration_reproduces_the_pre_registered_table():
    """The session-5c evidence from the committed session-4/5a/5b rows
    (benchmarks/diagnose_secondary.py, order_calibration.json): right pairs in the right order by
    the validate score (tie 0.01) vs the diagnosis' BIC order, and the coordinator's variants."""
    from benchmarks.diagnose_secondary import order_calibration
    tot = order_calibration()["total"]
    assert tot == {"n": 32, "bic": 25, "validate": 26, "bic_strict": 22, "validate_no_tie": 27}


def test_element_order_uses_own_effects_within_one_force_law_and_validate_scores_across():
    """Session 7 rule: a supported pair of two causes of one model element (two terms of the
    buffer's force law) is ordered by each part's own effect in the pair fit; a pair across
    elements (buffer / ground) keeps the validate order. Both orders are recorded."""
    from flexland.systems.spec import CauseModel
    from flexland.validation import diagnose as dg
    ev = _fake_ev()
    causes = {"A": _Cause("A", "a"), "B": _Cause("B", "b")}
    # A leads by BIC and by validate score (0.70 vs 0.30), but B's own effect is 4x A's
    params = {"a": 0.3, "b": 1.2}

    def run(elements, rule):
        spec = SimpleNamespace(causes={c: CauseModel(element=e) for c, e in zip("ABC", elements)})
        ranking, pair = _ranked(top_score=0.70)
        for e in ranking:
            e["key"] = ((e["cause"], 0),)
        _, ext = dg.secondary_decision(ranking, [dict(pair("B", 40.0, 0.9), params=params)])
        old = dg._cause_of
        dg._cause_of = lambda key, spec: causes[key[0][0]]
        try:
            order = dg.order_supported_pair(rule, ranking, ext, ev, spec)
        finally:
            dg._cause_of = old
        return order, [e["cause"] for e in ranking]

    order, names = run(("buffer", "buffer", "ground"), "element")
    assert order["shared_element"] == "buffer" and order["from"] == "pair" and order["swapped"]
    assert names[:2] == ["B", "A"]
    assert order["alternatives"]["validate"]["order"] == ["A", "B"]
    assert order["alternatives"]["effect"]["order"] == ["B", "A"]
    assert "both change the buffer" in dg._order_note(order)
    order, names = run(("buffer", "ground", "ground"), "element")
    assert order["shared_element"] == "" and order["from"] == "validate" and not order["swapped"]
    assert names[:2] == ["A", "B"]
    order, names = run(("", "", ""), "element")  # elements unstated: the validate order
    assert order["from"] == "validate" and names[:2] == ["A", "B"]
    # the drop rig declares the buffer terms as one element, ground and structure apart
    from flexland.systems.registry import get_system
    from flexland.validation import compete as cp
    spec = get_system("drop_rig")
    assert cp.shared_element(spec, "gas_polytropic_exponent", "seal_friction") == "buffer"
    assert cp.shared_element(spec, "orifice_damping", "gas_polytropic_exponent") == "buffer"
    assert cp.shared_element(spec, "seal_friction", "ground_compliance") == ""
    assert cp.shared_element(spec, "structural_flexibility", "ground_compliance") == ""


def test_study_summary_reads_the_recorded_alternative_orders_exactly():
    from benchmarks.diagnose_summary import summarise

    def row(name, exp, sec, named, rank2, alts=None):
        order = ({"by_bic": [named, rank2], "order": [named, rank2], "swapped": False,
                  "alternatives": {k: {"order": v} for k, v in alts.items()}} if alts else None)
        return {"scenario": name, "expected": exp, "secondary": sec, "named": named, "rank2": rank2,
                "named_secondary": rank2 if alts else None, "order": order, "gain": 0.9,
                "wall_s": 1.0, "snr_weakest_run": 6.0, "form": "", "sizing": None}
    rows = [row("a", "gas", "seal", "gas", "seal", {"validate": ["seal", "gas"], "effect": ["gas", "seal"]}),
            row("b", "orifice", "gas", "orifice", "gas", {"validate": ["orifice", "gas"], "effect": ["gas", "orifice"]}),
            row("c", "seal", None, "seal", "ground")]
    s = summarise(rows)
    assert s["validate_order"]["top1_correct"] == 2 and s["validate_order"]["secondary_second_count"] == 1
    assert s["effect_order"]["top1_correct"] == 2 and s["effect_order"]["secondary_second_count"] == 1
    assert summarise([rows[2]])["validate_order"] is None
