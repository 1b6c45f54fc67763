"""Batch runs of 3-RPR designs: the ``hierarchy`` analysis kind and sweeps of perturbed
designs.

Expected values: the seed design's V_3 has 32 points off the line q0 = q1 = 0, 10 of them
real (seed 001, printed in ``data/manipulators/seed001_design.toml``).  A design moved by a
rigid motion of the base frame and another of the platform frame has the same hierarchy: the
Blaschke-Gruenwald parameters of the poses change by a projective linear map that keeps the
line q0 = q1 = 0 and the real points (left and right multiplication by fixed motions), so
the moved design must give the seed's counts too.
"""

from __future__ import annotations

import textwrap
from fractions import Fraction

import pytest

from pipeline.batch.analyses import run_case
from pipeline.batch.jobfile import Case, read_job
from pipeline.io.values import read_toml
from pipeline.reports.html_report import compared_values
from tests.conftest import REPO, needs_singular

SEED = REPO / "data" / "manipulators" / "seed001_design.toml"


def _job(tmp_path, sweep: str = "", analysis: str = "levels = 3") -> str:
    path = tmp_path / "job.toml"
    path.write_text(textwrap.dedent(f"""
        timeout = 120
        [[analyses]]
        kind = "hierarchy"
        {analysis}
        [inputs]
        files = ["{SEED}"]
        """) + sweep)
    return str(path)


def test_manipulator_sweep_moves_the_named_points_by_whole_numbers(tmp_path):
    sweep = (f'[[sweeps]]\ntemplate = "{SEED}"\ncopies = 25\nseed = 3\nperturb = "2"\n'
             'denominator = 1\npoints = ["M2", "m3"]\n')
    job = read_job(_job(tmp_path, sweep, "levels = 4\ncheck = true"))
    template = read_toml(SEED)
    assert job.analyses[0].key == "hierarchy[levels=4,check]"
    assert len(job.cases) == 26
    moved_any = False
    for case in job.cases[1:]:
        d = case.data
        assert d["base"][0] == template["base"][0] and d["base"][2] == template["base"][2]
        assert d["platform"][:2] == template["platform"][:2]
        for new, old in ((d["base"][1], template["base"][1]),
                         (d["platform"][2], template["platform"][2])):
            offsets = [Fraction(x) - Fraction(str(y)) for x, y in zip(new, old)]
            assert all(o.denominator == 1 and abs(o) <= 2 for o in offsets)
            moved_any |= any(offsets)
        assert "expect_hierarchy" not in d
    assert moved_any
    assert read_job(_job(tmp_path, sweep)).cases[5].data == job.cases[5].data  # reproducible


@pytest.mark.parametrize("analysis, sweep, field", [
    ("levels = 0", "", "analyses[0].levels"),
    ('check = "yes"', "", "analyses[0].check"),
    ("levels = 3\nmethods = [\"local\"]", "", "analyses[0].methods"),
    ("", '[[sweeps]]\ntemplate = "{seed}"\ncopies = 2\ndenominator = 0', "sweeps[0].denominator"),
    ("", '[[sweeps]]\ntemplate = "{seed}"\ncopies = 2\nperturb = "1/100"\ndenominator = 10',
     "sweeps[0].denominator"),
    ("", '[[sweeps]]\ntemplate = "{seed}"\ncopies = 2\npoints = ["B"]', "sweeps[0].points"),
])
def test_bad_hierarchy_job_one_message_and_status_2(tmp_path, run_cli, analysis, sweep, field):
    path = _job(tmp_path, sweep.format(seed=SEED), analysis)
    code, _, err = run_cli("batch", path, "--out", tmp_path / "out")
    assert code == 2
    assert err.count("\n") == 1 and f"{path}: {field}:" in err


def test_order_analysis_does_not_take_levels(tmp_path, run_cli):
    path = tmp_path / "job.toml"
    path.write_text(f'[[analyses]]\nkind = "order"\nlevels = 2\n[inputs]\nfiles = ["{SEED}"]\n')
    code, _, err = run_cli("batch", path, "--out", tmp_path / "out")
    assert code == 2 and f"{path}: analyses[0]:" in err


@needs_singular
def test_seed_design_and_a_moved_copy_have_the_seeds_counts(tmp_path):
    job = read_job(_job(tmp_path))
    seed_case = job.cases[0]
    moved = dict(read_toml(SEED))
    # base rotated by 90 degrees about the origin and shifted by (2, 1); platform shifted
    moved["base"] = [[2 - y, 1 + x] for x, y in moved["base"]]
    moved["platform"] = [[x + 1, y - 1] for x, y in moved["platform"]]
    moved.pop("expect_hierarchy")
    rows = [run_case(c, job.analyses[0], job.timeout)
            for c in (seed_case, Case("moved", moved))]
    for row in rows:
        assert row["status"] == "ok", row["error"]
        answer = row["answer"]
        assert answer["finite_level"] == 3 and answer["degrees"][:2] == [4, 18]
        assert (answer["points"], answer["real_points"], answer["real_points_sympy"]) == (32, 10, 10)
    published = rows[0]["published"]
    assert published["v3_real_points"] == 10 and "source" not in published
    assert compared_values(rows[0]) == [("V_3 points", 32, 32), ("V_3 real points", 10, 10)]
    assert rows[1]["published"] is None


def test_regression_row_of_a_hierarchy_without_a_finite_v3_differs():
    row = {"analysis": "hierarchy[levels=2]", "published": {"v3_real_points": 10},
           "answer": {"finite_level": None, "real_points": None}}
    assert compared_values(row) == [("V_3 real points", 10, None)]
    order = {"analysis": "order[local]", "published": {"flexion_order": 1},
             "answer": {"flexion_order": 1, "multiplicity": 2}}
    assert compared_values(order) == [("order", 1, 1)]
