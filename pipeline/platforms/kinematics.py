"""The direct kinematics of a Stewart–Gough platform: its realizations for given leg lengths,
counted over C and over R exactly (msolve's rational parametrization and real root isolation
over Q), each real pose with its rotation, translation and leg residuals
(``docs/background.md``, "Stewart–Gough platforms").

The judge of ``flexion sg solve`` (:func:`pipeline.analyses.sg_solve.direct_kinematics`)
reads msolve's answer into a :class:`DirectKinematics`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

SOLVE_SCHEMA = "flexion-sg-solve/1"  # pipeline/reports/schemas/flexion-sg-solve.schema.json


@dataclass(frozen=True)
class RealPose:
    """One real realization: Study parameters (the box midpoints, scaled so that |e| = 1),
    the rotation matrix and translation, the width of msolve's isolating box (the largest
    over the unknowns, an upper bound of the error of each coordinate) and the largest leg
    residual ``| |R p + t - b| - L |`` at the midpoint (in double precision)."""

    study: tuple[float, ...]
    rotation: tuple[tuple[float, float, float], ...]
    translation: tuple[float, float, float]
    box_width: float
    leg_residual: float

    def to_json(self) -> dict[str, Any]:
        return {"study": list(self.study), "rotation": [list(r) for r in self.rotation],
                "translation": list(self.translation), "box_width": self.box_width,
                "leg_residual": self.leg_residual}


@dataclass
class DirectKinematics:
    """The answer of ``flexion sg solve`` for one design.  ``status``: ``ok`` (finitely many
    realizations, counted), ``positive-dimensional`` (a self-motion or a degenerate design:
    infinitely many), ``no-solution``, or a back-end error kind (``timeout``, ...)."""

    file: str
    name: str
    status: str
    complex_count: int | None = None
    real_count: int | None = None
    poses: list[RealPose] = field(default_factory=list)
    chart: tuple[int, ...] = ()
    backend: str = ""
    seconds: float = 0.0
    message: str = ""
    evidence: list[str] = field(default_factory=list)
    #: the numerical cross-check by homotopy continuation (phcpy): distinct solutions found,
    #: real ones, failed paths, and whether its counts agree with msolve's (None: not run,
    #: or incomplete because paths failed)
    numeric_count: int | None = None
    numeric_real: int | None = None
    numeric_failed: int | None = None
    agree: bool | None = None
    #: every realization has multiplicity 1 (True), one has more (False), or not decided;
    #: from msolve over Q (its count with multiplicity against the distinct count) and the
    #: count (40 distinct: the generic number), with msolve over F_p and the paths of phcpy
    #: per solution beside them
    all_simple: bool | None = None
    with_multiplicity: int | None = None
    #: no realization lies on the chart's hyperplane (True, proven), one does (False: the
    #: counts are those off it), or not decided
    chart_complete: bool | None = None
    modular_dimensions: list[int | None] = field(default_factory=list)
    paths_per_solution: int | None = None

    #: two of the multiplicity tests contradict each other (shown in the evidence)
    simple_disagreement: bool = False

    @property
    def outcome(self) -> str:
        """``ok`` when counted (and the cross-check, if complete, agrees); ``disagree`` when
        the numerical count contradicts the exact one; ``undecided`` for a time-out or an
        infinite solution set; ``failed`` for a back-end failure."""
        if self.agree is False or self.simple_disagreement:
            return "disagree"
        if self.status in ("ok", "no-solution"):
            return "ok"
        return ("undecided" if self.status in ("timeout", "positive-dimensional", "incomplete")
                else "failed")

    def to_json(self) -> dict[str, Any]:
        return {"schema": SOLVE_SCHEMA, "file": self.file, "name": self.name,
                "status": self.status, "outcome": self.outcome,
                "complex_count": self.complex_count, "real_count": self.real_count,
                "poses": [p.to_json() for p in self.poses], "chart": list(self.chart),
                "backend": self.backend, "seconds": self.seconds, "message": self.message,
                "evidence": list(self.evidence), "numeric_count": self.numeric_count,
                "numeric_real": self.numeric_real, "numeric_failed": self.numeric_failed,
                "agree": self.agree, "all_simple": self.all_simple,
                "with_multiplicity": self.with_multiplicity,
                "chart_complete": self.chart_complete,
                "modular_dimensions": list(self.modular_dimensions),
                "paths_per_solution": self.paths_per_solution}


def _float(pair: Any) -> float:
    return float(Fraction(int(pair[0]), int(pair[1])))


def real_pose(box: Any, base: list, platform: list, legs2: list) -> RealPose:
    """The pose at the midpoint of an isolating box (intervals of e0..g3 and s)."""
    mid = [(_float(lo) + _float(hi)) / 2 for lo, hi in box[:8]]
    width = max(float(Fraction(int(hi[0]), int(hi[1])) - Fraction(int(lo[0]), int(lo[1])))
                for lo, hi in box[:8])
    e, g = np.array(mid[:4]), np.array(mid[4:])
    scale = float(np.linalg.norm(e))
    e, g = e / scale, g / scale
    e0, e1, e2, e3 = e
    R = np.array([[e0*e0 + e1*e1 - e2*e2 - e3*e3, 2*(e1*e2 - e0*e3), 2*(e1*e3 + e0*e2)],
                  [2*(e1*e2 + e0*e3), e0*e0 - e1*e1 + e2*e2 - e3*e3, 2*(e2*e3 - e0*e1)],
                  [2*(e1*e3 - e0*e2), 2*(e2*e3 + e0*e1), e0*e0 - e1*e1 - e2*e2 + e3*e3]])
    # t = 2 vec(G conj(E)) with |E| = 1
    t = 2 * np.array([-g[0]*e1 + g[1]*e0 - g[2]*e3 + g[3]*e2,
                      -g[0]*e2 + g[1]*e3 + g[2]*e0 - g[3]*e1,
                      -g[0]*e3 - g[1]*e2 + g[2]*e1 + g[3]*e0])
    residual = max(abs(float(np.linalg.norm(R @ np.array(p) + t - np.array(b))) - math.sqrt(L))
                   for b, p, L in zip(base, platform, legs2))
    return RealPose(tuple(float(x) for x in np.concatenate([e, g])),
                    tuple(tuple(float(x) for x in row) for row in R),
                    tuple(float(x) for x in t), width * max(1.0, 1 / scale), residual)
