"""The model of a planar 3-RPR manipulator: three base points ``M_i = (A_i, B_i)`` in the fixed
frame, three platform points ``m_i = (a_i, b_i)`` in the moving frame, exact coordinates in Q
or a number field (``docs/background.md``, "3-RPR manipulators").  Leg i joins M_i and m_i;
its length r_i is the prismatic joint's value."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.frameworks.model import Expectation

Point = tuple[Poly, Poly]  # two field elements


@dataclass(frozen=True)
class Manipulator:
    """``base[i] = M_i``, ``platform[i] = m_i`` (i = 0, 1, 2), field elements in ``field``;
    ``pose`` the Blaschke–Grünwald parameters (q0, q1, q2, q3) of a configuration with
    q0^2 + q1^2 != 0 (or None), ``legs2`` the squared leg lengths r_i^2 there; ``expect`` the
    published flexion order of the pose in the bar-plate model (``[expect]``) and
    ``expect_bar_joint`` in the bar-joint model (``[expect_bar_joint]``), for the regression
    suite.  With ``parameters`` the coordinates are polynomials in them (a design for generic
    parameter values, without a pose)."""

    file: str
    name: str
    base: tuple[Point, Point, Point]
    platform: tuple[Point, Point, Point]
    field: Field
    pose: tuple[Poly, Poly, Poly, Poly] | None = None
    legs2: tuple[Poly, Poly, Poly] | None = None
    source: str = ""
    description: str = ""
    expect: Expectation | None = None
    expect_bar_joint: Expectation | None = None
    parameters: tuple[str, ...] = ()   # symbolic parameters: variables 1..m of the field elements
    #: the definition-file data it was read from (plain JSON types), kept so that an
    #: analysis's raw output can name the model (:mod:`pipeline.analyses.replayed`)
    definition: dict | None = dataclass_field(default=None, compare=False, repr=False)
