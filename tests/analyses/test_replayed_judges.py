"""``flexion shakiness`` and ``flexion infinitesimal`` judged on their transcripts
(pipeline.analyses.replayed): the judged result is the live one, and transcripts edited by
hand show what real runs rarely do -- the engine's multiplicity against seed 001's
prediction, Singular failing on the levels.

Expected values: the flat triangle's multiplicity 2 (data/frameworks/flat_triangle.toml,
published there with its source) and seed 001's theorem (X on V_1 and not on V_2, regular:
multiplicity 2); the rules of the protocol for the outcomes.
"""

from __future__ import annotations

import copy
import dataclasses

import pytest

from pipeline.analyses.infinitesimal import INFINITESIMAL, InfinitesimalOptions
from pipeline.analyses.models import load
from pipeline.analyses.protocol import run
from pipeline.analyses.shakiness import SHAKINESS, ShakinessOptions
from tests.conftest import DATA, needs_singular

pytestmark = needs_singular


def _shakiness_raw() -> dict:
    options = ShakinessOptions(timeout=60)
    model = load(DATA / "flat_triangle.toml")
    return SHAKINESS.compute(SHAKINESS.prepare(model, options), options)


def _without_seconds(obj):
    """``obj`` without its measured times (two live runs differ in those only), at any
    depth, and without the evidence lines that quote them."""
    if isinstance(obj, dict):
        return {k: _without_seconds(v) for k, v in obj.items()
                if k not in ("seconds", "evidence")}
    if isinstance(obj, list):
        return [_without_seconds(v) for v in obj]
    return obj


def test_the_judged_shakiness_is_the_live_one_and_its_prediction_holds():
    raw = _shakiness_raw()
    assert [c["call"] for c in raw["calls"] if c["call"] != "clock"] == [
        "singular_shakiness.shakiness_levels_data", "methods.flexion_order_of_system"]
    judged = SHAKINESS.judge(copy.deepcopy(raw))
    live = run(SHAKINESS, load(DATA / "flat_triangle.toml"), ShakinessOptions(timeout=60))
    assert _without_seconds(judged.to_json()) == _without_seconds(live.to_json())
    assert (judged.point_level, judged.predicted_multiplicity, judged.engine_multiplicity,
            judged.outcome) == (1, 2, 2, "ok")


def test_an_engine_multiplicity_against_the_prediction_is_a_disagreement():
    raw = _shakiness_raw()
    check = next(c for c in raw["calls"] if c["call"] == "methods.flexion_order_of_system")
    engine = check["answer"]["fields"]["methods"][0]["fields"]
    assert engine["multiplicity"] == 2
    engine["multiplicity"] = 3
    res = SHAKINESS.judge(raw)
    assert (res.predicted_multiplicity, res.engine_multiplicity) == (2, 3)
    assert res.agree is False and res.outcome == "disagree"


def test_singular_failing_on_the_levels_is_a_failure_not_an_answer():
    raw = _shakiness_raw()
    raw["calls"] = [{"call": "singular_shakiness.shakiness_levels_data",
                     "error": {"class": "CasCrash", "backend": "Singular",
                               "message": "killed by signal 11"}}]
    res = SHAKINESS.judge(raw)
    assert res.outcome == "failed" and "signal 11" in res.error
    assert res.predicted_multiplicity is None and res.engine is None


def test_the_judged_infinitesimal_analysis_is_the_live_one():
    path = DATA / "pyrigi" / "second_order_rigid.toml"
    options = InfinitesimalOptions(timeout=60)
    raw = INFINITESIMAL.compute(INFINITESIMAL.prepare(load(path), options), options)
    assert [c["call"] for c in raw["calls"] if c["call"] != "clock"] == [
        "rigidity.flexes_and_stresses", "rigidity.generic_rigidity"]
    judged = INFINITESIMAL.judge(raw)
    live = run(INFINITESIMAL, load(path), options)
    assert _without_seconds(judged.to_json()) == _without_seconds(live.to_json())
    assert judged.second_order.second_order_rigid is True    # Connelly and Whiteley 1996


def test_a_model_not_read_from_definition_data_says_it_cannot_be_recorded():
    model = dataclasses.replace(load(DATA / "flat_triangle.toml"), definition=None)
    with pytest.raises(ValueError, match="was not read from definition data"):
        run(INFINITESIMAL, model, InfinitesimalOptions(timeout=60))


@pytest.mark.parametrize("analysis_name", ["classical", "compare"])
def test_the_judged_classical_and_comparison_are_the_live_ones_without_a_cas(analysis_name,
                                                                              monkeypatch):
    # compare runs the infinitesimal analysis and the order methods inside: each answer is in
    # the transcript (methods.run_method), so judging starts no CAS
    from pipeline.analyses.classical import (
        CLASSICAL,
        COMPARE,
        ClassicalOptions,
        CompareOptions,
    )

    analysis, options = ((CLASSICAL, ClassicalOptions(max_order=3, max_k=1, timeout=60))
                         if analysis_name == "classical" else
                         (COMPARE, CompareOptions(max_order=3, max_k=1, timeout=60)))
    model = load(DATA / "flat_triangle.toml")
    raw = analysis.compute(analysis.prepare(model, options), options)
    live = run(analysis, load(DATA / "flat_triangle.toml"), options)

    def forbidden(*args, **kwargs):
        raise AssertionError("judging started a CAS")
    monkeypatch.setattr("pipeline.backends.runner.run_script", forbidden)
    monkeypatch.setattr("pipeline.backends.runner.subprocess.Popen", forbidden)
    judged = analysis.judge(raw)
    assert _without_seconds(judged.to_json()) == _without_seconds(live.to_json())
    assert judged.outcome == "ok"


def test_a_time_budget_used_up_live_is_used_up_when_judged():
    # classical shares its time budget by reading the clock; the clock is in the transcript,
    # so a run whose budget ran out before the CAS call for n = 2 is judged the same way:
    # it stops there ("the time limit", N(1) at least 1), and asks the transcript for no call
    from pipeline.analyses.classical import CLASSICAL, ClassicalOptions

    options = ClassicalOptions(max_order=4, max_k=1, timeout=60)
    raw = CLASSICAL.compute(CLASSICAL.prepare(load(DATA / "flat_triangle.toml"), options),
                            options)
    calls = raw["calls"]
    cas = next(i for i, c in enumerate(calls) if c["call"] == "singular_forms.real_jet_flexible")
    assert calls[cas - 1]["call"] == "clock"
    over = dict(calls[cas - 1], answer=calls[0]["answer"] + 1000.0)
    raw["calls"] = calls[:cas - 1] + [over] + calls[cas + 1:]
    (entry,) = CLASSICAL.judge(raw).to_json()["orders"]
    assert (entry["largest_n"], entry["at_least"]) == (1, True)
    live = CLASSICAL.judge(CLASSICAL.compute(CLASSICAL.prepare(
        load(DATA / "flat_triangle.toml"), options), options)).to_json()["orders"]
    assert (live[0]["largest_n"], live[0]["at_least"]) == (1, False)    # rigid of order 2
