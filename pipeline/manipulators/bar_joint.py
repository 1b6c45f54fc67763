"""The bar-joint model of a 3-RPR manipulator at a pose: a planar framework with the base
triangle M1 M2 M3 and the platform triangle m1 m2 m3 as bar triangles and the three legs
M_i m_i as bars.

Seed 001 ("3-RPR manipulator as bar-joint framework"; a talk transcript, see
docs/sources.md): a bar-plate framework has at most 6 realizations, a bar-joint framework 24,
as the platform triangle and the base triangle can each flip.  "Without loss of generality
the bar between M1 and M2 has length one": the seed's normalisation M1 = (0, 0), M2 = (1, 0)
leaves 8 distance equations in the 8 coordinates of M3, m1, m2, m3.  Here M1 and M2 stay
where the file puts them and are pinned (a similarity takes them to (0, 0) and (1, 0), which
changes no multiplicity), so the system is the same 8 equations in 8 unknowns
(``docs/background.md``, "3-RPR manipulators").
"""

from __future__ import annotations

from pipeline.algebra.poly import Poly
from pipeline.frameworks.model import Framework
from pipeline.manipulators.model import Manipulator, Point

BASE = ("M1", "M2", "M3")
PLATFORM = ("m1", "m2", "m3")
BARS = (("M1", "M3"), ("M2", "M3"), ("m1", "m2"), ("m2", "m3"), ("m1", "m3"),
        ("M1", "m1"), ("M2", "m2"), ("M3", "m3"))


def platform_in_fixed_frame(man: Manipulator) -> tuple[Point, Point, Point]:
    """The platform points at the pose, in the fixed frame: R(phi) m_i + t with
    cos phi = (q0^2 - q1^2)/n, sin phi = 2 q0 q1 / n, t = (2(q0 q3 + q1 q2), 2(q1 q3 - q0 q2))/n,
    n = q0^2 + q1^2, for any representative (q0, q1, q2, q3) of the projective pose
    (the parametrisation of :func:`pipeline.manipulators.system.pose_parameters`)."""
    if man.pose is None:
        raise ValueError("manipulator: a pose is needed for the bar-joint configuration")
    fld = man.field
    q0, q1, q2, q3 = man.pose
    inv = fld.inverse(fld.reduce(q0 * q0 + q1 * q1))
    cos = fld.reduce((q0 * q0 - q1 * q1) * inv)
    sin = fld.reduce((q0 * q1).scale(2) * inv)
    tx = fld.reduce((q0 * q3 + q1 * q2).scale(2) * inv)
    ty = fld.reduce((q1 * q3 - q0 * q2).scale(2) * inv)
    return tuple((fld.reduce(cos * a - sin * b + tx), fld.reduce(sin * a + cos * b + ty))
                 for a, b in man.platform)


def bar_joint_framework(man: Manipulator) -> Framework:
    """The manipulator at its pose as a bar-joint framework (module docstring): points
    M1, M2, M3 (base) and m1, m2, m3 (platform, in the fixed frame), the 8 bars of
    :data:`BARS`, M1 and M2 pinned; ``expect`` is the file's ``[expect_bar_joint]``."""
    points: dict[str, tuple[Poly, ...]] = dict(zip(BASE, man.base))
    points.update(zip(PLATFORM, platform_in_fixed_frame(man)))
    return Framework(man.file, f"{man.name} (bar-joint model)", 2, points, man.field, {}, BARS,
                     (), {}, ("M1", "M2"), man.expect_bar_joint, man.source, man.description)
