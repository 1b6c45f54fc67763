"""The recordings of tests/recordings/order/ are still what today's back-ends compute (slow:
every reference file with the recorded methods; ``./dev test-slow``).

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
