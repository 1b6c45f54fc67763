"""Rank stratification of linkages, L_s = {q in V | rank J(q) < s} (seed 000 L1846), against
classical geometry checked independently with exact sympy ranks."""

from __future__ import annotations

import json

import sympy

from pipeline.io.linkage_file import load_linkage
from pipeline.kinematics.cones import linkage_analysis
from pipeline.kinematics.strata import RankStratum, stratification_verdict
from tests.conftest import REPO, needs_singular
from tests.linkages.test_linkages import TRIANGLE_LOOP, planar_linkage

# A parallelogram (ground pivots A = (0,0), B = (2,0), cranks of length 1, vertical at q = 0)
# and a dyad O-R-P from O = (1,0) to the coupler point P = (1,1), stretched straight
# (|OR| + |RP| = |OP| = 1).  P moves on the circle of radius 1 about O, so the dyad stays
# straight along the whole motion: one degree of freedom, and the straight dyad's extra
# infinitesimal motion at every point -- rank J constant and one less than generic.
PARALLELOGRAM_DYAD = planar_linkage("parallelogram with a straight dyad", [
    ((0, 0), "G", "C1"), ((0, 1), "C1", "K"), ((2, 1), "K", "C2"), ((2, 0), "C2", "G"),
    ((1, 0), "D1", "G"), ((1, '"1/2"'), "D2", "D1"), ((1, 1), "K", "D2")])


def planar_rank(points: list[tuple], loops: list[list[int]]) -> int:
    """Exact rank of the planar loop equations sum_j S_j x_j = 0 with S_j = (1, p_y, -p_x)
    for the joints at ``points`` (independent of the pipeline: plain sympy)."""
    rows = []
    for loop in loops:
        for r in range(3):
            row = [0] * len(points)
            for j in loop:
                px, py = points[j]
                row[j] = (1, py, -px)[r]
            rows.append(row)
    return sympy.Matrix(rows).rank()


def parallelogram_dyad_points(m: int) -> list[tuple]:
    """Joint positions when the cranks have turned by the angle with tan(angle/2) = 1/m
    (exact rational cos and sin)."""
    s, c = (sympy.Rational(2 * m, m * m + 1), sympy.Rational(m * m - 1, m * m + 1)) if m else (0, 1)
    a, b = (0, 0), (2, 0)
    a1, b1 = (-s, c), (2 - s, c)
    p = (1 - s, c)
    o = (1, 0)
    r = ((o[0] + p[0]) / sympy.Integer(2), (o[1] + p[1]) / sympy.Integer(2))
    return [a, a1, b1, b, o, r, p]


def test_independent_rank_of_the_parallelogram_dyad_is_constant():
    loops = [[0, 1, 2, 3], [0, 1, 6, 5, 4]]
    assert [planar_rank(parallelogram_dyad_points(m), loops) for m in (0, 5, 20, 100)] == [5] * 4
    # a generic planar linkage of this topology has rank 6: the straight dyad costs one
    bent = parallelogram_dyad_points(0)
    bent[5] = (sympy.Rational(3, 2), sympy.Rational(1, 2))
    assert planar_rank(bent, loops) == 6


@needs_singular
def test_parallelogram_dyad_rank_is_constant_on_v(write_toml):
    f = write_toml(PARALLELOGRAM_DYAD)
    res = linkage_analysis(load_linkage(f))
    assert res.rank_j == 5 and res.delta_diff == 2 and res.constraint_singularity
    assert res.delta_loc == 1
    # rank J < 6 along the whole motion: C^K L_6 = C^K V, no kinematic singularity
    assert [s.below for s in res.rank_strata] == [6] and res.rank_strata[0].same_as_v
    assert res.if_stable["kinematic_singularity"].value is False
    # planar: rank J <= 6 < 12 rows everywhere (proven); and rank 5 < 6 all along the motion
    assert res.overconstrained.value is True and res.if_stable["rank_deficient"].value is True


@needs_singular
def test_four_bar_rank_drops_only_at_the_folded_configuration():
    # classical: a planar 4-bar loses rank only where its four joints are collinear, so on
    # both branches through the folded configuration the rank is 3 off q: C^K L_3 = {0}
    res = linkage_analysis(load_linkage(REPO / "data" / "linkages" / "planar_4bar.toml"))
    assert res.rank_j == 2
    st = res.rank_strata[0]
    assert st.below == 3 and st.zero_order == 1 and not st.same_as_v
    assert res.if_stable["kinematic_singularity"].value is True
    assert res.if_stable["rank_deficient"].value is False  # rank 3 off q, the most a planar loop has


@needs_singular
def test_maximal_rank_is_never_a_kinematic_singularity(write_toml, run_cli):
    f = write_toml(TRIANGLE_LOOP)
    code, out, _ = run_cli("linkage", f, "--json")
    obj = json.loads(out)
    assert code == 0 and obj["rank_J"] == 3 and obj["rank_strata"] == []
    assert obj["kinematic_singularity"]["value"] is False and obj["rank_deficient"]["value"] is False
    assert obj["overconstrained"]["value"] is True  # a planar loop in space: 3 < 6 rows


def test_verdict_needs_a_component_outside_the_stratum():
    class C:  # the two attributes the verdict reads
        def __init__(self, eqs, dim):
            self.equations, self.real_dimension, self.complex_dimension = eqs, dim, dim

    class K:
        def __init__(self, order, comps):
            self.order, self.components = order, comps
            self.real_dimension = max((c.real_dimension for c in comps), default=0)

    v = K(3, [C(["x1"], 1), C(["x2"], 1)])
    inside = RankStratum(2, [K(3, [C(["x1"], 1), C(["x2"], 1)])], same_as_v=True)
    verdict = stratification_verdict(1, 2, v, [inside])
    assert (verdict.value, verdict.proven) == (False, False)  # not proven
    one_branch = RankStratum(2, [K(3, [C(["x1"], 1)])])
    verdict = stratification_verdict(1, 2, v, [one_branch])
    assert (verdict.value, verdict.proven) == (True, False)
    verdict = stratification_verdict(2, 2, v, [])
    assert (verdict.value, verdict.proven) == (False, True)  # maximal rank
