"""Singularities of Stewart–Gough platforms (flexion sg singularity): the leg lines' rank and
the platform's infinitesimal motion, the Study Jacobian beside it, the singularity surface of
an orientation against a determinant built here with sympy from the file's numbers, the
architectural test, and the multiplicity of a constructed singular pose.

Expected values: derived from the construction of each design (cited in the data files):
lines that meet one line have rank at most 5 (Merlet 1989), lines in one plane rank at most
3, six collinear base points make every pose singular; the cubic degree of a general
platform's surface (Mayer St-Onge and Gosselin, IJRR 19(3), 2000); the fold criterion
(corank 1 and a nonzero second-order term: multiplicity exactly 2).
"""

from __future__ import annotations

import json

import pytest
import sympy

from pipeline.analyses.models import from_dict, load
from pipeline.analyses.protocol import run
from pipeline.analyses.sg_singularity import SG_SINGULARITY, SingularityOptions, \
    judge_singularity
from tests.conftest import REPO, needs_singular, validate_json

PLATFORMS = REPO / "data" / "platforms"
GENERIC = {"name": "generic integer design",
           "base": [[0, 0, 0], [5, 1, -2], [1, 6, 3], [-4, 2, 1], [2, -3, 5], [-1, -5, -3]],
           "platform": [[1, 2, 0], [-2, 1, 1], [0, -3, 2], [3, 1, -1], [-1, 0, -2], [2, 2, 3]],
           "quaternion": [2, 1, -1, 3], "translation": [1, -2, 4]}


def _analyse(model):
    return run(SG_SINGULARITY, model, SingularityOptions(timeout=60))


def _sympy_surface(data: dict):
    """det of the rows (b x d, d), d = R p + t - b, with t symbolic, R from the quaternion
    (R = E p Ē / Δ written out as a matrix): an implementation independent of ours."""
    tx, ty, tz = sympy.symbols("tx ty tz")
    q0, q1, q2, q3 = (sympy.Rational(str(c)) for c in data["quaternion"])
    n = q0**2 + q1**2 + q2**2 + q3**2
    R = sympy.Matrix([[q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1*q2 - q0*q3), 2 * (q1*q3 + q0*q2)],
                      [2 * (q1*q2 + q0*q3), q0**2 - q1**2 + q2**2 - q3**2, 2 * (q2*q3 - q0*q1)],
                      [2 * (q1*q3 - q0*q2), 2 * (q2*q3 + q0*q1), q0**2 - q1**2 - q2**2 + q3**2]]) / n
    t = sympy.Matrix([tx, ty, tz])
    rows = []
    for b, p in zip(data["base"], data["platform"]):
        b = sympy.Matrix([sympy.Rational(str(c)) for c in b])
        d = R * sympy.Matrix([sympy.Rational(str(c)) for c in p]) + t - b
        rows.append(list(b.cross(d)) + list(d))
    return sympy.expand(sympy.Matrix(rows).det()), (tx, ty, tz)


def _ours(res, names):
    return sympy.expand(sympy.sympify(res.surface, locals=dict(zip(("tx", "ty", "tz"), names))))


def test_a_general_platforms_surface_is_the_cubic_of_an_independent_determinant():
    res = _analyse(from_dict(GENERIC))
    expected, names = _sympy_surface(GENERIC)
    ours = _ours(res, names)
    ratio = sympy.cancel(ours / expected)
    assert ratio.is_number and ratio > 0          # the same surface (ours scaled by Δ^6)
    assert res.surface_degree == sympy.Poly(expected, *names).total_degree() == 3
    assert (res.singular, res.line_rank, res.study_rank, res.agree) == (False, 6, 8, True)
    assert res.architecturally_singular is False and res.outcome == "ok"


def test_the_octahedral_pose_is_regular_and_coplanar_platforms_are_singular():
    # planar base and platform, no rotation: with tz = 0 all six legs lie in one plane
    # (rank <= 3), so tz divides the surface; the file's pose (tz = 2) is regular
    path = PLATFORMS / "octahedral_generic_pose.toml"
    res = _analyse(load(path))
    data = __import__("tomllib").loads(path.read_text())
    expected, names = _sympy_surface(data)
    assert sympy.cancel(_ours(res, names) / expected).is_number
    assert sympy.rem(sympy.Poly(expected, *names), sympy.Poly(names[2], *names)).is_zero
    assert (res.singular, res.line_rank, res.study_rank, res.pose_on_surface) == \
        (False, 6, 8, False)
    assert res.motions == []


def test_six_legs_meeting_the_z_axis_are_singular_with_the_rotation_about_it():
    res = _analyse(load(PLATFORMS / "legs_meeting_an_axis.toml"))
    assert (res.singular, res.line_rank, res.study_rank, res.pose_on_surface) == \
        (True, 5, 7, True)
    assert res.motions == [["0", "0", "1", "0", "0", "0"]]      # omega = e_z, v = 0
    assert res.architecturally_singular is False and res.outcome == "ok"


def test_the_constructed_singular_pose_is_a_fold_of_multiplicity_two():
    # the fold criterion by hand, with sympy on the system's printed equations: the Jacobian
    # has corank 1 and w . (v^T H v) != 0 (v its kernel, w its cokernel), so the local ring
    # is Q[x]/(x^2): multiplicity exactly 2, the data file's [expect]
    from pipeline.platforms.system import platform_system

    sg = load(PLATFORMS / "legs_meeting_an_axis.toml")
    system = platform_system(sg)
    z = sympy.symbols("z1:9")
    eqs = [sympy.sympify(system.ring.format(f).replace("^", "**"),
                         locals={f"z{i}": z[i - 1] for i in range(1, 9)})
           for f in system.equations]
    point = dict(zip(z, (sympy.Rational(str(p.constant_value())) for p in system.point)))
    J = sympy.Matrix([[sympy.diff(f, v) for v in z] for f in eqs]).subs(point)
    assert J.rank() == 7
    (v,), (w,) = J.nullspace(), J.T.nullspace()
    second = sum(w[i] * (v.T * sympy.hessian(eqs[i], z).subs(point) * v)[0] for i in range(8))
    assert second != 0
    assert sg.expect.multiplicity == 2


@needs_singular
def test_the_flexion_order_methods_agree_on_the_singular_pose():
    # three methods of the engine: a local standard basis (Singular), modular counts
    # (msolve) and the numerical dual space; all must answer 2
    from pipeline.api import flexion_order

    res = flexion_order(PLATFORMS / "legs_meeting_an_axis.toml", ("local", "modular", "dual"),
                        timeout=60)
    assert {m.method: (m.status, m.multiplicity) for m in res.methods} == \
        {"local": ("ok", 2), "modular": ("ok", 2), "dual": ("ok", 2)}


def test_six_collinear_base_points_are_proven_architecturally_singular():
    # every leg meets the base line, at every pose: the proof runs the 455 orientations of
    # the grid (about 5 s); the generic design is refused at its first orientation
    from pipeline.platforms.singularity import architecturally_singular

    collinear = dict(GENERIC, base=[[k, 0, 0] for k in range(6)])
    res = _analyse(from_dict(collinear))
    assert res.architecturally_singular is True and res.singular and res.line_rank <= 5
    assert "all 455 orientations" in res.architecture_reason
    value, reason = architecturally_singular(from_dict(GENERIC))
    assert value is False and "pose's orientation is a nonzero polynomial" in reason


def test_the_judge_shows_contradicting_ranks_as_a_disagreement():
    raw = {"file": "t.toml", "name": "t", "field": "Q", "line_rank": 5, "motions": [],
           "study_rank": 8, "surface": "tz", "surface_degree": 1, "pose_on_surface": True,
           "architectural": [False, "nonzero"], "seconds": 0.1}
    res = judge_singularity(raw)
    assert res.agree is False and res.outcome == "disagree"
    assert any(line.startswith("DISAGREE") for line in res.evidence)
    undecided = judge_singularity(dict(raw, study_rank=7, architectural=[None, "not decided"]))
    assert undecided.outcome == "undecided"


def test_json_validates_and_a_design_without_a_pose_is_exit_2(run_cli):
    code, out, _ = run_cli("sg", "singularity", PLATFORMS / "legs_meeting_an_axis.toml",
                           "--json")
    assert code == 0
    validate_json(json.loads(out), "sg-singularity")
    code, out, err = run_cli("sg", "singularity", PLATFORMS / "dietmaier_40_real.toml")
    assert code == 2 and out == "" and "dietmaier_40_real.toml" in err and "quaternion" in err
