"""Joint screws from geometry, and body-fixed screws made spatial (seed 000, "rigid-body
motions, screw coordinates"; ``docs/background.md``, "Linkages").

- A revolute or helical joint with axis direction e through the point p, pitch h, has the
  screw ``Y = (e; p x e + h e)`` (angular part first; seed 000 L741); a prismatic joint along
  e has ``Y = (0; e)``.
- Along a serial chain listed from the ground, joint j given in the frame of its body with
  the reference configuration ``B_j = (R_j, r_j)`` of that frame relative to the previous
  body's frame has the spatial screw ``Y_j = Ad_(A_j) ^jX_j`` with ``A_j = B_1 ... B_j``
  (seed 000 L864-L898), where ``Ad_(R, r) (w; v) = (R w; r x R w + R v)``.

Entries are field elements (:class:`~pipeline.algebra.poly.Poly` in ``a`` and the
parameters) reduced in the coefficient field (:meth:`~pipeline.algebra.field.NumberField.reduce`).
"""

from __future__ import annotations

from typing import Sequence

from pipeline.algebra.field import Field
from pipeline.algebra.linalg import cross
from pipeline.algebra.poly import Poly

Vector = list[Poly]
Matrix = list[list[Poly]]


def joint_screw(axis: Vector, point: Vector | None, pitch: Poly | None,
                field: Field) -> Vector:
    """The screw of a joint: ``(0; e)`` for a prismatic joint (``point`` None), else
    ``(e; p x e + h e)`` (``pitch`` None means h = 0, a revolute joint)."""
    if point is None:
        y = [Poly(axis[0].nvars)] * 3 + list(axis)
    else:
        v = cross(point, axis)
        y = list(axis) + [v[i] + pitch * axis[i] if pitch is not None else v[i] for i in range(3)]
    return [field.reduce(c) for c in y]


def _matmul(a: Matrix, b: Matrix, field: Field) -> Matrix:
    nv = a[0][0].nvars
    return [[field.reduce(sum((a[i][k] * b[k][j] for k in range(3)), Poly(nv)))
             for j in range(3)] for i in range(3)]


def _apply(m: Matrix, v: Sequence[Poly], field: Field) -> Vector:
    nv = m[0][0].nvars
    return [field.reduce(sum((m[i][k] * v[k] for k in range(3)), Poly(nv)))
            for i in range(3)]


def is_rotation(r: Matrix, field: Field) -> bool:
    """``R^T R = I`` and ``det R = 1``, exactly."""
    nv = r[0][0].nvars
    identity = [[Poly.const(nv, 1) if i == j else Poly(nv) for j in range(3)] for i in range(3)]
    rt = [[r[j][i] for j in range(3)] for i in range(3)]
    det = (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
           - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
           + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]))
    return _matmul(rt, r, field) == identity and \
        field.reduce(det) == Poly.const(nv, 1)


def spatial_screws(frames: Sequence[tuple[Matrix, Vector]], body_screws: Sequence[Sequence[Poly]],
                   field: Field) -> list[tuple[Poly, ...]]:
    """``Y_j = Ad_(A_j) ^jX_j`` with ``A_j = B_1 ... B_j`` for ``frames[j] = B_j = (R_j, r_j)``
    (rotations checked by the caller with :func:`is_rotation`)."""
    nv = body_screws[0][0].nvars
    rot = [[Poly.const(nv, 1) if i == j else Poly(nv) for j in range(3)] for i in range(3)]
    pos = [Poly(nv)] * 3
    out = []
    for (r, offset), x in zip(frames, body_screws):
        pos = [field.reduce(p + q)
               for p, q in zip(pos, _apply(rot, offset, field))]  # A_j = A_(j-1) B_j
        rot = _matmul(rot, r, field)
        rw = _apply(rot, x[:3], field)
        moment = [field.reduce(a + b)
                  for a, b in zip(cross(pos, rw), _apply(rot, x[3:], field))]
        out.append(tuple(rw + moment))
    return out
