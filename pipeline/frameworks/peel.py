"""The Henneberg peel: points attached by d bars, whose contribution to the multiplicity of X
is a factor 1 or 2, removed so that the methods run on a smaller framework, the *core*
(``docs/background.md``, "The Henneberg peel", which states and proves the theorem).

A point v of a framework in dimension d is *peelable* when

- v is a free joint (not pinned) that no derived point and no extra equation uses;
- exactly d bars end at v, at d anchors a_1 … a_d (joints or derived points);
- the anchors are affinely independent at X in the exact sense the proof needs: the Gram
  determinant of a_2 − a_1, …, a_d − a_1 is not zero (in 2-D: ‖a_2 − a_1‖² ≠ 0);
- some other free joint remains (the core keeps an unknown).

Then the local ring of X is free over the local ring of the core at X of rank

- 1 when the d × d Jacobian of v's bars in v's coordinates, with rows x_v − a_i, is
  invertible at X (v off the affine hull of its anchors: a Henneberg type I vertex in
  general position);
- 2 when it is singular (v on the line through its two anchors in 2-D, on the plane of its
  three anchors in 3-D),

so the multiplicity of X is the product of these degrees times that of the core, and X is
isolated exactly when the core's X is.  :func:`henneberg_peel` peels such points one after
another (a point whose bars drop to d when its neighbours are peeled is peeled too).

>>> from pipeline import framework
>>> chain = framework([(0, 1), (1, 2), (0, 2), (2, 3), (1, 3)],
...                   {0: [0, 0], 1: [1, 0], 2: [2, 0], 3: [3, 0]})
>>> peel = henneberg_peel(chain)
>>> [(p.name, p.anchors, p.degree) for p in peel.peeled], peel.factor
([('v3', ('v2', 'v1'), 2), ('v2', ('v1', 'v0'), 2)], 4)
>>> sorted(peel.core.points), peel.core.bars
(['v0', 'v1'], (('v0', 'v1'),))
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Sequence

from pipeline.algebra.expr import names_in
from pipeline.algebra.poly import Poly
from pipeline.frameworks.model import Framework


@dataclass(frozen=True)
class PeeledPoint:
    """One peeled point: its anchors (the other ends of its d bars) and the degree (1 or 2)
    of its fibre over the core at X."""

    name: str
    anchors: tuple[str, ...]
    degree: int

    def describe(self, dimension: int) -> str:
        hull = "line" if dimension == 2 else "plane"
        where = "off" if self.degree == 1 else "on"
        return (f"{self.name} (bars to {', '.join(self.anchors)}; {where} the {hull} of its "
                f"anchors: degree {self.degree})")

    def to_json(self) -> dict[str, Any]:
        return {"point": self.name, "anchors": list(self.anchors), "degree": self.degree}


@dataclass(frozen=True)
class Peel:
    """The result of :func:`henneberg_peel`: the core framework and the peeled points in the
    order they were removed.  ``factor`` is the product of their degrees: the multiplicity of
    X is ``factor`` times that of the core's X."""

    framework: Framework
    core: Framework
    peeled: tuple[PeeledPoint, ...]

    @property
    def factor(self) -> int:
        return math.prod(p.degree for p in self.peeled)

    def summary(self) -> str:
        """One line for people: what was peeled and what the methods ran on."""
        d, n = self.framework.dimension, len(self.peeled)
        on_hull = sum(p.degree == 2 for p in self.peeled)
        listed = ("; ".join(p.describe(d) for p in self.peeled) if n <= 4 else
                  f"{on_hull} of them on the {'line' if d == 2 else 'plane'} of their anchors "
                  "(degree 2)")
        return (f"Henneberg peel: {_count(n, 'point')} attached by {d} bars removed: {listed}; "
                f"the methods ran on the core ({_count(len(self.core.points), 'point')}, "
                f"{_count(len(self.core.bars), 'bar')}): multiplicity of X = {self.factor} x "
                "the core's (docs/background.md, \"The Henneberg peel\")")

    def to_json(self) -> dict[str, Any]:
        return {"factor": self.factor, "core_points": len(self.core.points),
                "core_bars": len(self.core.bars),
                "peeled": [p.to_json() for p in self.peeled]}


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _det(rows: Sequence[Sequence[Poly]]) -> Poly:
    """Determinant of a 1 x 1, 2 x 2 or 3 x 3 matrix of field elements (unreduced)."""
    if len(rows) == 1:
        return rows[0][0]
    if len(rows) == 2:
        return rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0]
    (a, b, c), (d, e, f), (g, h, i) = rows
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def _dot(u: Sequence[Poly], v: Sequence[Poly]) -> Poly:
    return sum((a * b for a, b in zip(u, v)), Poly(1))


def fibre_degree(fw: Framework, point: str, anchors: Sequence[str]) -> int | None:
    """The degree (1 or 2) of the fibre of ``point`` over its ``anchors`` at X, or None when
    the anchors are not affinely independent in the exact sense of the theorem (the Gram
    determinant of ``a_i - a_1`` is zero); see the module docstring."""
    if len(anchors) != fw.dimension or len(set(anchors)) != len(anchors):
        return None
    a = [fw.coordinates(name) for name in anchors]
    diffs = [[x - y for x, y in zip(ai, a[0])] for ai in a[1:]]
    gram = _det([[_dot(u, v) for v in diffs] for u in diffs]) if diffs else Poly.const(1, 1)
    if fw.field.is_zero(fw.field.reduce(gram)):
        return None
    x = fw.coordinates(point)
    jacobian = _det([[xk - ak for xk, ak in zip(x, ai)] for ai in a])
    return 2 if fw.field.is_zero(fw.field.reduce(jacobian)) else 1


def _blocked(fw: Framework) -> set[str]:
    """Joints that may not be peeled: pinned, used by a derived point or by an equation."""
    blocked = set(fw.pinned or ())
    for weights in fw.derived.values():
        blocked.update(weights)
    for _, tree in fw.equations:  # a derived point's joints are blocked already (above)
        blocked.update(name.partition("_")[2] for name in names_in(tree))
    return blocked


def henneberg_peel(fw: Framework) -> Peel:
    """Peel peelable points (module docstring) one after another, the last joint of the file
    first, until none is left; a framework with approximate coordinates (``accuracy``) is not
    peeled, since the degree depends on exact incidences.  The multiplicity (factor times the
    core's) does not depend on the order of peeling, since the theorem holds at each step;
    which points are peeled, and so the core, can."""
    if fw.accuracy is not None:
        return Peel(fw, fw, ())
    blocked = _blocked(fw)
    bars_at: dict[str, list[tuple[str, str]]] = {p: [] for p in list(fw.points) + list(fw.derived)}
    for bar in fw.bars:
        for end in bar:
            bars_at[end].append(bar)
    alive = set(fw.points)
    free_left = sum(p not in (fw.pinned or ()) for p in fw.points)
    peeled: list[PeeledPoint] = []
    todo = [p for p in reversed(list(fw.points)) if p not in blocked]
    while todo:
        v = todo.pop(0)
        if v not in alive or len(bars_at[v]) != fw.dimension or free_left <= 1:
            continue
        anchors = tuple(q if p == v else p for p, q in bars_at[v])
        degree = fibre_degree(fw, v, anchors)
        if degree is None:
            continue
        peeled.append(PeeledPoint(v, anchors, degree))
        alive.discard(v)
        free_left -= 1
        for bar in bars_at[v]:
            for end in bar:
                if end != v:
                    bars_at[end].remove(bar)
        bars_at[v] = []
        todo[:0] = [q for q in anchors if q in alive and q not in blocked]
    if not peeled:
        return Peel(fw, fw, ())
    gone = {p.name for p in peeled}
    core = replace(fw, name=f"{fw.name} (core)",
                   points={p: c for p, c in fw.points.items() if p not in gone},
                   bars=tuple(b for b in fw.bars if not gone & set(b)),
                   expect=None, expect_rigidity=None, expect_classical=None)
    return Peel(fw, core, tuple(peeled))
