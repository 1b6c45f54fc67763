"""Batch runs of Stewart–Gough designs: the kinds ``sg-solve`` and ``sg-singularity`` and
sweeps of perturbed designs.

Expected values: the octahedral 3-3 platform has 16 realizations over C (Nanua, Waldron and
Murthy 1990, cited in its data file); the constructed pose of
``legs_meeting_an_axis.toml`` is singular (its six legs meet the z-axis, cited there); a
sweep's copy of a design with a pose keeps the pose, so the pose is a realization of the
copy: at least one real realization, and the copies differ from the template.
"""

from __future__ import annotations

import textwrap

import pytest

from pipeline.batch.analyses import run_case
from pipeline.batch.jobfile import read_job
from pipeline.errors import DefinitionError
from tests.conftest import REPO

PLATFORMS = REPO / "data" / "platforms"


def _job(tmp_path, body: str) -> str:
    path = tmp_path / "job.toml"
    path.write_text(textwrap.dedent(body))
    return str(path)


def test_the_two_kinds_answer_with_their_keys(tmp_path):
    job = read_job(_job(tmp_path, f"""
        timeout = 60
        [[analyses]]
        kind = "sg-solve"
        check = false
        [[analyses]]
        kind = "sg-singularity"
        [inputs]
        files = ["{PLATFORMS / 'octahedral_generic_pose.toml'}",
                 "{PLATFORMS / 'legs_meeting_an_axis.toml'}"]
        """))
    assert [a.key for a in job.analyses] == ["sg-solve", "sg-singularity"]
    rows = {(c.case_id.split("/")[-1], a.kind): run_case(c, a, 60)
            for c in job.cases for a in job.analyses}
    octahedral = rows[("octahedral_generic_pose.toml", "sg-solve")]
    assert octahedral["status"] == "ok" and octahedral["answer"]["complex_count"] == 16
    assert octahedral["published"]["complex"] == 16      # its [expect_solve] beside it
    singular = rows[("legs_meeting_an_axis.toml", "sg-singularity")]
    assert singular["status"] == "ok" and singular["answer"]["singular"] is True
    assert singular["answer"]["line_rank"] == 5


def test_a_sweep_of_a_platform_with_a_pose_moves_its_anchor_points(tmp_path):
    job = read_job(_job(tmp_path, f"""
        timeout = 60
        [[analyses]]
        kind = "sg-solve"
        check = false
        [[sweeps]]
        template = "{PLATFORMS / 'octahedral_generic_pose.toml'}"
        copies = 2
        seed = 5
        perturb = "1/10"
        points = ["P1", "B3"]
        """))
    from fractions import Fraction

    from pipeline.io.values import read_toml

    original = read_toml(PLATFORMS / "octahedral_generic_pose.toml")
    exact = lambda point: [Fraction(str(x)) for x in point]  # noqa: E731
    assert len(job.cases) == 2
    for case in job.cases:
        assert "legs" not in case.data                       # the legs follow the pose
        moved = {("platform", 0), ("base", 2)}
        for key in ("base", "platform"):
            for i, point in enumerate(case.data[key]):
                same = exact(point) == exact(original[key][i])
                assert same != ((key, i) in moved), (key, i)
    row = run_case(job.cases[0], job.analyses[0], 60)
    assert row["status"] == "ok" and row["answer"]["real_count"] >= 1
    # the template's published counts are about the template, not about its copies
    assert "expect_solve" in original and "expect" in original
    assert all(not any(k.startswith("expect") for k in c.data) for c in job.cases)
    assert row["published"] is None


@pytest.mark.parametrize("analysis, problem", [
    ('kind = "sg-singularity"\ncheck = true', "only kinds 'hierarchy' and 'sg-solve' take check"),
    ('kind = "sg-solve"\ncheck = "yes"', "must be true or false"),
    ('kind = "sg-solve"\nlevels = 2', "only kind 'hierarchy' takes levels"),
])
def test_bad_platform_analyses_are_one_line(tmp_path, analysis, problem):
    with pytest.raises(DefinitionError, match=problem):
        read_job(_job(tmp_path, f"[[analyses]]\n{analysis}\n[inputs]\nfiles = "
                                f"[\"{PLATFORMS / 'octahedral_generic_pose.toml'}\"]\n"))


def test_a_sweep_point_of_a_platform_must_be_an_anchor(tmp_path):
    with pytest.raises(DefinitionError, match=r"sweeps\[0\]\.points: must be a list of point "
                                              r"names of the template \(B1, B2"):
        read_job(_job(tmp_path, f"""
            [[sweeps]]
            template = "{PLATFORMS / 'octahedral_generic_pose.toml'}"
            copies = 1
            perturb = "1/10"
            points = ["M1"]
            """))
