"""The recordings of tests/recordings/order/, hierarchy/, linkage/ and classical/ are still
what today's back-ends compute (slow: every reference file with the recorded options; ``./dev test-slow``).

A method that answered in the recording must give the same answer today; one that did not
(a time-out, say) is not compared, since whether it finishes depends on the machine's load.
When a back-end changes what it prints, rerun ``scripts/record_raw.py`` and review the diff.
"""

from __future__ import annotations

import json

import pytest

from pipeline.analyses.models import load
from pipeline.analyses.order import ORDER, OrderOptions
from tests.analyses.test_order_judge import RECORDINGS
from tests.conftest import REPO, needs_m2, needs_phcpy, needs_singular

pytestmark = [pytest.mark.slow, needs_singular, needs_m2, needs_phcpy]


@pytest.mark.parametrize("path", RECORDINGS, ids=lambda p: p.stem)
def test_the_recording_is_what_the_backends_compute_today(path):
    rec = json.loads(path.read_text())
    options = OrderOptions(timeout=rec["options"]["timeout"], model=rec["model"],
                           methods=tuple(rec["options"]["methods"]))
    raw = ORDER.compute(ORDER.prepare(load(REPO / rec["file"]), options), options)
    today = {m["method"]: m for m in raw["methods"]}
    for old in rec["raw"]["methods"]:
        if old["status"] != "ok":
            continue
        new = today[old["method"]]
        assert (new["status"], new["multiplicity"], new["infinite"]) == \
            (old["status"], old["multiplicity"], old["infinite"]), old["method"]


HIERARCHY_RECORDINGS = sorted((REPO / "tests" / "recordings" / "hierarchy").glob("*.json"))


@pytest.mark.parametrize("path", HIERARCHY_RECORDINGS, ids=lambda p: p.stem)
def test_the_hierarchy_recording_is_what_the_backends_compute_today(path):
    # Singular's levels must be the same to the last coefficient; Macaulay2's count the
    # same; each checked pose's answering methods the same multiplicity
    from pipeline.analyses.hierarchy import HIERARCHY, HierarchyOptions
    from pipeline.backends.singular_rpr import parse_hierarchy_output

    rec = json.loads(path.read_text())
    o = rec["options"]
    options = HierarchyOptions(levels=o["levels"], methods=tuple(o["methods"]),
                               timeout=o["timeout"])
    raw = HIERARCHY.compute(HIERARCHY.prepare(load(REPO / rec["file"]), options), options)
    old = rec["raw"]
    assert parse_hierarchy_output(raw["hierarchy"]).levels == \
        parse_hierarchy_output(old["hierarchy"]).levels
    keep = ("level", "charts", "error")
    assert {k: raw["recount"][k] for k in keep} == {k: old["recount"][k] for k in keep}
    assert [(c["level"], c["chart"], c["index"]) for c in raw["checks"]] == \
        [(c["level"], c["chart"], c["index"]) for c in old["checks"]]
    for new, was in zip(raw["checks"], old["checks"]):
        answered = {m["method"]: m["multiplicity"] for m in was["engine"]["methods"]
                    if m["status"] == "ok"}
        today = {m["method"]: m["multiplicity"] for m in new["engine"]["methods"]}
        assert all(today[m] == k for m, k in answered.items()), (new["index"], today)


LINKAGE_RECORDINGS = sorted((REPO / "tests" / "recordings" / "linkage").glob("*.json"))


def _rerun(analysis, path):
    """A transcript recording (pipeline.analyses.replayed) and today's live raw output of the
    same analysis on the same file with the recorded options."""
    rec = json.loads(path.read_text())
    options = analysis.options(**rec["raw"]["options"])
    raw = analysis.compute(analysis.prepare(load(REPO / rec["file"]), options), options)
    return rec, raw


@pytest.mark.parametrize("path", LINKAGE_RECORDINGS, ids=lambda p: p.stem)
def test_the_linkage_transcript_is_what_singular_answers_today(path):
    # the same calls in the same order, and the result judged from today's transcript equal
    # to the one judged from the recording (seconds and the version line aside)
    from pipeline.analyses.linkage import LINKAGE

    rec, raw = _rerun(LINKAGE, path)
    assert [c["call"] for c in raw["calls"]] == [c["call"] for c in rec["raw"]["calls"]]
    raw["file"] = rec["raw"]["file"]

    def judged(r):
        obj = LINKAGE.judge(r).to_json()
        return {k: v for k, v in obj.items() if k not in ("seconds", "strata_seconds",
                                                           "backend")}
    assert judged(raw) == judged(rec["raw"])


CLASSICAL_RECORDINGS = sorted((REPO / "tests" / "recordings" / "classical").glob("*.json"))


@pytest.mark.parametrize("path", CLASSICAL_RECORDINGS, ids=lambda p: p.stem)
def test_the_classical_transcript_is_what_singular_answers_today(path):
    # the same real-radical answers in the same order, and the same sequence judged
    from pipeline.analyses.classical import CLASSICAL

    rec, raw = _rerun(CLASSICAL, path)
    answers = lambda r: [c.get("answer", c.get("error")) for c in r["calls"]  # noqa: E731
                         if c["call"] != "clock"]
    assert answers(raw) == answers(rec["raw"])
    assert CLASSICAL.judge(raw).to_json()["orders"] == CLASSICAL.judge(rec["raw"]).to_json()["orders"]
