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
    assert [c["call"] for c in raw["calls"]] == ["singular_shakiness.shakiness_levels_data",
                                                 "methods.flexion_order_of_system"]
    judged = SHAKINESS.judge(copy.deepcopy(raw))
    live = run(SHAKINESS, load(DATA / "flat_triangle.toml"), ShakinessOptions(timeout=60))
    assert _without_seconds(judged.to_json()) == _without_seconds(live.to_json())
    assert (judged.point_level, judged.predicted_multiplicity, judged.engine_multiplicity,
            judged.outcome) == (1, 2, 2, "ok")


def test_an_engine_multiplicity_against_the_prediction_is_a_disagreement():
    raw = _shakiness_raw()
    engine = raw["calls"][1]["answer"]["fields"]["methods"][0]["fields"]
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
    assert [c["call"] for c in raw["calls"]] == ["rigidity.flexes_and_stresses"]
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
