"""``flexion shakiness``: the shakiness variety V1 of a framework with symbolic coordinates and
the levels V2, V3, ... of seed 001.

Expected values come from outside the tool:

- the multiplicities of the data files are derived by hand in each file's description
  (flat triangle: seed 001's Leonardo structure for mu = 1);
- the level of X: for a germ with one nontrivial flex and local ring K[t]/(t^(k+1)) the
  point lies on V_k and not on V_(k+1) (Morin's theorem on the Thom-Boardman strata
  Sigma^(1,...,1), whose construction by appended gradients is the seed's, see
  docs/background.md); so the level is the hand-derived multiplicity minus 1;
- V1's factors: the 3 x 3 minors of a triangle's rigidity matrix are multiples of its signed
  area (its pure condition), and for two triangles sharing an edge the block-triangular
  Henneberg structure makes them multiples of the product of the two areas; both computed
  here with sympy from the coordinates;
- the generic rank of K4 with a pendant bar: 2*4 - 3 = 5 for K4 (Laman) plus 1;
- the membership of X in V2, recomputed with sympy from the definition (determinant,
  gradient, rank at X).
"""

from __future__ import annotations

import json

import pytest
import sympy

from pipeline.api import framework, framework_shakiness, from_dict
from pipeline.frameworks.families import nested_flat_triangles
from pipeline.io.values import read_toml
from tests.conftest import REPO, needs_singular, validate_json

FRAMEWORKS = REPO / "data" / "frameworks"
HAND_DERIVED = ["flat_triangle.toml", "guided_point_cusp.toml", "guided_point_swallowtail.toml"]


def _area(p, q, r):
    return sympy.Matrix([[*p, 1], [*q, 1], [*r, 1]]).det()


def _same_up_to_sign(ours: str, theirs) -> bool:
    ours_expr = sympy.sympify(ours.replace("^", "**"))
    return sympy.expand(ours_expr - theirs) == 0 or sympy.expand(ours_expr + theirs) == 0


@needs_singular
@pytest.mark.parametrize("name", HAND_DERIVED)
def test_level_of_x_is_the_hand_derived_multiplicity_minus_one(name):
    path = FRAMEWORKS / name
    expected = read_toml(path)["expect"]["multiplicity"]
    res = framework_shakiness(path, levels=expected + 1)
    assert res.decided, res.error
    assert res.nontrivial_flexes == 1
    assert (res.point_level, res.point_level_exact) == (expected - 1, True)
    assert all(lv.regular_at_point(res.m) for lv in res.levels[:expected - 1])
    assert res.predicted_multiplicity == expected
    assert res.engine_multiplicity == expected and res.agree is True


@needs_singular
def test_triangle_v1_is_the_collinear_triangles():
    res = framework_shakiness(FRAMEWORKS / "flat_triangle.toml")
    (factor,) = res.factors
    xa, ya, xb, yb, xc, yc = sympy.symbols("x_A y_A x_B y_B x_C y_C")
    assert _same_up_to_sign(factor.polynomial, _area((xa, ya), (xb, yb), (xc, yc)))
    assert factor.exponent == 1 and factor.vanishes_at_point
    assert res.residual == (2, False)   # all three points equal: not a triangle, not X


@needs_singular
def test_two_triangles_on_an_edge_give_the_product_of_the_areas():
    # vertices 0..3, triangles 012 and 023 sharing the edge 02; X: 1 on the segment 02
    fw = framework([(0, 1), (1, 2), (0, 2), (2, 3), (0, 3)],
                   {0: [0, 0], 1: [1, 0], 2: [2, 0], 3: [1, 2]})
    res = framework_shakiness(fw, check=False)
    z = {f"{a}_v{i}": sympy.Symbol(f"{a}_v{i}") for i in range(4) for a in "xy"}
    pts = [(z[f"x_v{i}"], z[f"y_v{i}"]) for i in range(4)]
    expected = [_area(pts[0], pts[1], pts[2]), _area(pts[0], pts[2], pts[3])]
    assert len(res.factors) == 2
    for e in expected:
        assert sum(_same_up_to_sign(f.polynomial, e) for f in res.factors) == 1
    on_x = {f.vanishes_at_point for f in res.factors}
    assert on_x == {True, False}          # 0, 1, 2 collinear; 0, 2, 3 not


@needs_singular
def test_level_two_membership_recomputed_with_sympy():
    # the cusp file: R = Jacobian of (bar, guidance) in (x, y); V1 = det R; X on V2 iff
    # rank [R; grad det R] < 2 at X
    x, y = sympy.symbols("x y")
    bar = x ** 2 + (y - 1) ** 2
    guide = y + x * y - x ** 2 / 2 - x ** 3
    R = sympy.Matrix([[sympy.diff(f, v) for v in (x, y)] for f in (bar, guide)])
    s = R.det()
    extended = R.col_join(sympy.Matrix([[sympy.diff(s, x), sympy.diff(s, y)]]))
    at_x = {x: 0, y: 0}
    assert s.subs(at_x) == 0 and extended.subs(at_x).rank() < 2
    res = framework_shakiness(FRAMEWORKS / "guided_point_cusp.toml", check=False)
    assert res.levels[0].contains_point and res.levels[1].contains_point


@needs_singular
def test_two_flexes_make_x_a_singular_point_of_v1():
    fw = from_dict(nested_flat_triangles(2), "nested")
    res = framework_shakiness(fw)
    assert res.nontrivial_flexes == 2
    assert res.predicted_multiplicity is None and "singular point of V1" in res.prediction
    assert len(res.levels) == 1                     # nothing past V1 is needed for X
    assert res.engine_multiplicity == 4             # 2^depth (families docstring)


@needs_singular
def test_generically_flexible_framework_gets_only_v1():
    res = framework_shakiness(FRAMEWORKS / "square_four_bar.toml")
    assert not res.generically_rigid
    assert len(res.levels) == 1 and res.predicted_multiplicity is None
    assert "generically flexible" in res.prediction


@needs_singular
def test_generic_rank_below_the_bound_is_proven_by_the_minors():
    k4 = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    fw = framework(k4 + [(3, 4)], {0: [0, 0], 1: [3, 0], 2: [1, 2], 3: [2, 5], 4: [7, 1]})
    res = framework_shakiness(fw, check=False)
    assert res.generic_rank == 6 and not res.generically_rigid
    assert "every minor of size 7 is zero" in res.rank_proof


def test_too_many_minors_is_refused_without_running_singular():
    res = framework_shakiness(FRAMEWORKS / "pyrigi" / "cube.toml")
    assert not res.decided and "too large" in res.error
    assert res.levels == [] and res.backend == "" and res.engine is None


@needs_singular
def test_collinear_triangle_in_space_is_generically_rigid():
    # at X the rotation about the line moves no point (5 trivial motions there), but a
    # triangle in space has 6 everywhere else and generic rank 3 = 9 - 6.  At X the middle
    # point has two flexes (both directions off the line), a singular point of V1; the two
    # spheres about the ends touch there: x = 0, y^2 + z^2 = 0, two complex lines, so the
    # flexion order is infinite over C (real: only X)
    fw = framework([(0, 1), (1, 2), (0, 2)], {0: [-1, 0, 0], 1: [0, 0, 0], 2: [1, 0, 0]})
    res = framework_shakiness(fw)
    assert res.trivial_motions == 6 and res.generic_rank == 3 and res.generically_rigid
    assert res.nontrivial_flexes == 2 and res.trivial_at_point == 5
    assert res.predicted_multiplicity is None and "dependent at X" in res.prediction
    assert res.point_level == 1 and res.engine.flexion_order == "inf"


@needs_singular
def test_a_crossing_of_v1_is_not_shown_regular(write_toml):
    # the guidance y = x^2/2 + x^3 of the cusp file's description: V1 = {x (3xy - 3x + y) = 0}
    # crosses itself at X, so the theorem does not apply (multiplicity 3 by the same hand
    # computation: y^2 - 2x^3 = -2x^3 + O(x^4))
    path = write_toml("""
        name = "crossing"
        dimension = 2
        pinned = ["A", "B"]
        bars = [["A", "P"]]
        equations = ["y_P - x_P^2/2 - x_P^3"]
        [points]
        A = [0, 1]
        B = [1, 1]
        P = [0, 0]
        """)
    res = framework_shakiness(path)
    assert res.levels[0].regular_at_point(res.m) is False
    assert res.predicted_multiplicity is None and "theorem does not apply" in res.prediction
    assert res.engine_multiplicity == 3 and res.agree is None


@needs_singular
def test_command_json_and_exit_status(run_cli):
    code, out, _ = run_cli("shakiness", "--json", FRAMEWORKS / "guided_point_cusp.toml")
    assert code == 0
    obj = json.loads(out)
    validate_json(obj, "shakiness")
    validate_json(obj["engine"], "order")
    assert obj["point"]["level"] == 2 and obj["predicted_multiplicity"] == 3
    code, out, _ = run_cli("shakiness", FRAMEWORKS / "guided_point_cusp.toml")
    assert code == 0 and "multiplicity 3  -> agrees" in out
    code, _, _ = run_cli("shakiness", FRAMEWORKS / "pyrigi" / "cube.toml")
    assert code == 3


def test_command_refuses_bad_input(run_cli, write_toml):
    code, _, err = run_cli("shakiness", "--levels", "0", FRAMEWORKS / "flat_triangle.toml")
    assert code == 2 and "levels" in err
    code, _, err = run_cli("shakiness", REPO / "data" / "manipulators" / "seed001_design.toml")
    assert code == 2 and "needs a framework file" in err
    approx = write_toml("""
        name = "approximate"
        dimension = 2
        accuracy = 1e-6
        bars = [["A", "B"]]
        [points]
        A = [0, 0]
        B = [1.0, 0]
        """)
    code, _, err = run_cli("shakiness", approx)
    assert code == 2 and "accuracy" in err and "exact coordinates" in err
