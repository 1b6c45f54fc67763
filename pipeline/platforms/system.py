"""The constraint system of a Stewart–Gough platform at its pose, in Study parameters
(``docs/background.md``, "Stewart–Gough platforms").

Unknowns ``e0, e1, e2, e3, g0, g1, g2, g3``; equations: the six leg forms
(:func:`pipeline.platforms.study.leg_form`), the Study quadric, and the affine chart
``c · e = 1`` with ``c = e_X / Δ_X`` (``e_X`` the pose's e and ``Δ_X = e_X · e_X``, so the chart
passes through the pose X, and ``c · e = 0`` is a hyperplane of P^7 away from it: the exceptional generator
``e = 0`` of the Study quadric, on which every leg form reduces to ``4 G Ḡ``, lies outside
the chart).  The realizations near X are the solutions of these 8 equations in 8 unknowns
near X, so the local multiplicity at X is that of the pose in P^7.

>>> from pipeline.io.platform_file import platform_from_dict
>>> sg = platform_from_dict({"name": "octahedral", "base": [[0, 0, 0], [0, 0, 0], [4, 0, 0],
...     [4, 0, 0], [0, 4, 0], [0, 4, 0]], "platform": [[0, 0, 0], [1, 0, 0], [1, 0, 0],
...     [0, 1, 0], [0, 1, 0], [0, 0, 0]], "quaternion": [1, 0, 0, 0],
...     "translation": [1, 1, 2]})
>>> system = platform_system(sg)
>>> system.m, len(system.equations), system.unknown_labels[:2]
(8, 8, ('e0', 'e1'))
>>> all(system.ring.evaluate(f, list(system.point)).is_zero() for f in system.equations)
True
"""

from __future__ import annotations

from pipeline.algebra.ring import PolyRing
from pipeline.platforms.model import LEGS, StewartGough
from pipeline.platforms.study import leg_form, norm2, study_quadric
from pipeline.systems.polysystem import PolySystem, unknown_names

UNKNOWNS = ("e0", "e1", "e2", "e3", "g0", "g1", "g2", "g3")


def leg_and_study_equations(sg: StewartGough, ring: PolyRing) -> list:
    """The six leg forms (squared lengths ``sg.legs2``) and the Study quadric in the first
    eight generators of ``ring`` (e0..e3, g0..g3), reduced: what the system of a pose and the
    direct kinematics share."""
    study = ring.gens[:8]
    constants = lambda xs: [ring.from_field(x) for x in xs]  # noqa: E731
    equations = [ring.reduce(leg_form(study, constants(sg.base[i]), constants(sg.platform[i]),
                                      ring.from_field(sg.legs2[i]))) for i in range(LEGS)]
    return equations + [ring.reduce(study_quadric(study))]


def platform_system(sg: StewartGough) -> PolySystem:
    """The system of the module docstring at the pose ``sg.study`` (a ``ValueError`` without
    a pose)."""
    if sg.study is None:
        raise ValueError("the platform has no pose: its system is that of a pose")
    field = sg.field
    ring = PolyRing(field, unknown_names(len(UNKNOWNS)))
    gens = ring.gens
    equations = leg_and_study_equations(sg, ring)
    labels = [f"leg {i + 1}" for i in range(LEGS)] + ["Study quadric"]
    e_pose = sg.study[:4]
    inv = field.inverse(field.reduce(norm2(e_pose)))
    chart = sum((ring.from_field(field.reduce(e * inv)) * z for e, z in zip(e_pose, gens[:4])),
                ring.const(-1))
    equations.append(ring.reduce(chart))
    labels.append("chart c.e = 1 through the pose")
    point = tuple(ring.from_field(field.reduce(x)) for x in sg.study)
    return PolySystem(tuple(equations), point, field, UNKNOWNS, tuple(labels),
                      "none: the Study parameters of the platform's pose (the base is fixed)", 0)


#: the unknowns of the direct kinematics: the Study parameters and s with s Δ = 1
DESIGN_UNKNOWNS = UNKNOWNS + ("s",)

#: the chart of the direct kinematics: c . e = 1 with these coefficients (fixed, so that a run
#: can be repeated; a realization on c . e = 0 is not seen by it, and
#: :func:`hyperplane_equations` is how ``flexion sg solve`` certifies that there is none)
DESIGN_CHART = (3, 5, 7, 11)


def design_equations(sg: StewartGough, chart: tuple[int, ...] = DESIGN_CHART) -> list:
    """The direct kinematics of the design ``sg`` (its leg lengths, any pose ignored): the six
    leg forms and the Study quadric in e0..g3, the chart ``chart . e = 1``, and ``s Δ = 1``,
    which removes the solutions with Δ = 0 (no motion; module docstring): 9 equations in the
    9 unknowns :data:`DESIGN_UNKNOWNS`, whose solutions are the realizations off the chart's
    hyperplane at infinity."""
    field = sg.field
    ring = PolyRing(field, unknown_names(len(DESIGN_UNKNOWNS)))
    gens = ring.gens
    study, s = gens[:8], gens[8]
    equations = leg_and_study_equations(sg, ring)
    equations.append(sum((c * e for c, e in zip(chart, study[:4])), ring.const(-1)))
    equations.append(s * norm2(study[:4]) - 1)
    return equations


def hyperplane_equations(sg: StewartGough, k: int, chart: tuple[int, ...] = DESIGN_CHART
                         ) -> list:
    """The realizations the chart of :func:`design_equations` cannot see, part ``k`` (0, 1
    or 2): those with ``chart . e = 0``, ``e_j = 0`` for j < k and ``e_k = 1`` (the leg forms,
    the Study quadric and ``s Δ = 1`` as there).  Every realization on the hyperplane
    ``chart . e = 0`` is in one part up to scale: e != 0 (Δ != 0), and a first nonzero
    coordinate e_k with k = 3 would leave ``chart . e = 11 e3 != 0``.  When none of the three
    systems has a solution over C, the design's count misses nothing."""
    if k not in (0, 1, 2):
        raise ValueError(f"k: the parts are 0, 1 and 2, got {k!r}")
    field = sg.field
    ring = PolyRing(field, unknown_names(len(DESIGN_UNKNOWNS)))
    gens = ring.gens
    study, s = gens[:8], gens[8]
    equations = leg_and_study_equations(sg, ring)
    equations.append(sum((c * e for c, e in zip(chart, study[:4])), ring.zero()))
    equations += [study[j] for j in range(k)] + [study[k] - 1]
    equations.append(s * norm2(study[:4]) - 1)
    return equations
