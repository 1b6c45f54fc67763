"""Guidance equations and the trivial motions: a rigid motion is trivial only if it leaves
every guidance equation invariant.  Each case has an explicit real motion (or its absence)
worked out in the test, an independent argument."""

from __future__ import annotations

from pipeline.api import flexion_order, framework, infinitesimal_rigidity, polynomial_system


def test_a_point_guided_on_a_parabola_moves():
    # v0 on y = x^2, v1 and v2 on the x-axis at distance 1 from v0: the real motion
    # v0 = (s, s^2), v1/v2 = (s +- sqrt(1 - s^4), 0) changes |v1 - v2|, so it is not rigid;
    # the x-translation is tangent to it at X but does not keep y = x^2
    fw = framework([(0, 1), (0, 2)], {0: [0, 0], 1: [1, 0], 2: [-1, 0]},
                   equations=["y_v0 - x_v0^2", "y_v1", "y_v2"])
    res = infinitesimal_rigidity(fw)
    assert res.trivial_flexes == 0 and len(res.flexes) == 1 and not res.infinitesimally_rigid
    assert "no rigid motion leaves" in polynomial_system(fw).trivial_motions
    assert flexion_order(fw, ["local"]).flexion_order == "inf"


def test_the_trammel_has_no_slice():
    # v0 on x = 0, v1 on y = 0, |v0 v1| = 1: the trammel of Archimedes, a one-parameter
    # mechanism (v0, v1) = ((0, cos s), (sin s, 0)); no rigid motion keeps both lines
    fw = framework([(0, 1)], {0: [0, 1], 1: [1, 0]}, equations=["x_v0", "y_v1"])
    system = polynomial_system(fw)
    assert len(system.equations) == 3  # the bar and the two guidances, no slice
    assert flexion_order(fw, ["local", "dual"]).flexion_order == "inf"


def test_rotation_about_the_guiding_circle_is_trivial(write_toml):
    # a rigid triangle with A on the unit circle: the rotations about the origin keep the
    # circle (trivial), the translations do not; the triangle still swings about A (one
    # nontrivial flex).  The exact and the numerical paths agree.
    text = """
        name = "triangle with a vertex on the unit circle"
        dimension = 2
        {accuracy}
        bars = [["A", "B"], ["B", "C"], ["C", "A"]]
        equations = ["x_A^2 + y_A^2 - 1"]
        [points]
        A = [1, 0]
        B = [2, 0]
        C = [1, 1]
        """
    for accuracy in ("", 'accuracy = "1e-12"'):
        res = infinitesimal_rigidity(write_toml(text.format(accuracy=accuracy)))
        assert (res.trivial_flexes, len(res.flexes)) == (1, 1), accuracy
