"""The judging of the ``linkage`` analysis on recorded transcripts of Singular's answers
(tests/recordings/linkage/, written by ``scripts/record_raw.py --analysis linkage``, the
Singular version named in each file), and on transcripts edited by hand for what real runs
rarely show: a time-out in a rank stratum, a failure of the first call, a stale transcript.

Expected values: the published ``[expect]`` tables of the data files (each cites its source),
compared by the main job's own row check (:func:`pipeline.reports.kinematic_regression.
kinematic_row`: the numbers exactly, the cones as sets of components over C by Singular); for
the hand-edited transcripts, the rules of :mod:`pipeline.kinematics.strata` and the protocol.
"""

from __future__ import annotations

import copy
import json

import pytest

from pipeline.analyses.linkage import LINKAGE
from pipeline.analyses.models import load
from pipeline.backends.transcript import TranscriptMismatch
from pipeline.reports.kinematic_regression import kinematic_reference_files, kinematic_row
from tests.conftest import REPO, needs_singular, validate_json

RECORDINGS = sorted((REPO / "tests" / "recordings" / "linkage").glob("*.json"))


def _recording(stem: str) -> dict:
    return json.loads((REPO / "tests" / "recordings" / "linkage" /
                       f"{stem}.linkage.json").read_text())


def test_there_is_a_recording_of_every_reference_file():
    recorded = {json.loads(p.read_text())["file"] for p in RECORDINGS}
    assert recorded == {str(p.relative_to(REPO))
                        for p in kinematic_reference_files(REPO / "data")}


@needs_singular     # the published cones are compared as sets of components by Singular
@pytest.mark.parametrize("path", RECORDINGS, ids=lambda p: p.stem)
def test_the_judged_recording_has_every_published_value(path):
    rec = json.loads(path.read_text())
    res = LINKAGE.judge(rec["raw"])
    row = kinematic_row(REPO / rec["file"], load(REPO / rec["file"]), res)
    assert row.status == "ok", [(c.what, c.published, c.computed) for c in row.checks]
    assert row.checks, "a reference file must publish something"
    # with symbolic parameters only the published orders are computed (the main job's
    # options), so the cones may not have stabilised yet: then the outcome says so
    model = load(REPO / rec["file"])
    assert res.outcome == "ok" or (getattr(model, "parameters", ()) and
                                   res.status == "not-stabilised" and res.outcome == "undecided")
    validate_json(res.to_json(), "linkage")


def test_judging_needs_no_cas(monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("judging started a CAS")
    monkeypatch.setattr("pipeline.backends.runner.run_script", forbidden)
    monkeypatch.setattr("pipeline.backends.runner.subprocess.Popen", forbidden)
    for path in RECORDINGS:
        LINKAGE.judge(json.loads(path.read_text())["raw"])


def _cas_calls(raw: dict) -> list[str]:
    """The back-end calls of a transcript, without the clock's readings."""
    return [c["call"] for c in raw["calls"] if c["call"] != "clock"]


def _index(raw: dict, name: str) -> int:
    return next(i for i, c in enumerate(raw["calls"]) if c["call"] == name)


def test_a_time_out_in_the_first_call_is_a_time_out_not_an_answer():
    raw = _recording("linkages__planar_4bar")["raw"]
    first = _index(raw, "singular.reduced_cones")
    # the clock read before the call, the call timed out, the clock read for the seconds
    raw["calls"] = raw["calls"][:first] + [
        {"call": "singular.reduced_cones",
         "error": {"class": "CasTimeout", "backend": "Singular",
                   "message": "no answer within 300 s"}},
        {"call": "clock", "answer": raw["calls"][first - 1]["answer"] + 300.0}]
    res = LINKAGE.judge(raw)
    assert res.status == "timeout" and res.outcome == "undecided"
    assert res.delta_loc is None and res.cones == []


def test_a_crash_in_a_rank_stratum_keeps_the_cones_and_says_where():
    # the four-bar's second call is the stratum L_4; a crash there leaves the cones of V
    # (decided by the first call) and marks the stratum, without a guess about it
    raw = _recording("linkages__planar_4bar")["raw"]
    assert _cas_calls(raw) == ["singular.reduced_cones", "singular_strata.stratum_cones"]
    whole = LINKAGE.judge(copy.deepcopy(raw))
    raw["calls"][_index(raw, "singular_strata.stratum_cones")] = {
        "call": "singular_strata.stratum_cones",
        "error": {"class": "CasCrash", "backend": "Singular", "message": "killed by signal 9"}}
    res = LINKAGE.judge(raw)
    assert res.delta_loc == whole.delta_loc == 1 and res.kappa == whole.kappa
    (stratum,) = res.rank_strata
    assert stratum.status == "crash" and "signal 9" in stratum.message


def test_a_stale_transcript_is_refused():
    # a transcript that ends early (or has a call the analysis does not make) cannot be
    # judged: the analysis took another path than the one recorded
    raw = _recording("linkages__planar_4bar")["raw"]
    n = len(raw["calls"])
    short = dict(raw, calls=raw["calls"][:-1])
    with pytest.raises(TranscriptMismatch, match="after the last recorded call"):
        LINKAGE.judge(short)
    extra = dict(raw, calls=raw["calls"] + raw["calls"][-1:])
    with pytest.raises(TranscriptMismatch, match=f"used {n} of the {n + 1}"):
        LINKAGE.judge(extra)
    swapped = copy.deepcopy(raw)
    swapped["calls"][_index(raw, "singular.reduced_cones")]["call"] = "singular.kinematic_cones"
    with pytest.raises(TranscriptMismatch, match="the transcript has singular.kinematic_cones"):
        LINKAGE.judge(swapped)


def test_the_seconds_are_the_recorded_clocks():
    # the analysis reads the clock first and last: its seconds are their difference, as live
    raw = _recording("linkages__double_watt")["raw"]
    clocks = [c["answer"] for c in raw["calls"] if c["call"] == "clock"]
    res = LINKAGE.judge(raw)
    assert res.seconds == clocks[-1] - clocks[0] > 0
