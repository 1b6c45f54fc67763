"""Floating-point images of a PolySystem, for the numerical methods.

A :class:`FloatSystem` is plain data: each polynomial is a dict from exponent tuples over
``z_1..z_m`` to complex coefficients (the field generator ``a`` is replaced by its real
value), ``point`` is X as a complex vector, and ``accuracy`` bounds the error of the
coefficients and of X relative to their size: about ``1e-16`` for exact input (rounding only),
the file's stated accuracy for approximate coordinates.

>>> from pipeline.algebra.poly import Poly
>>> from pipeline.systems.polysystem import PolySystem
>>> z = Poly.var(2, 1)
>>> from pipeline.algebra.field import QQ
>>> fs = float_system(PolySystem((z * z - 1,), (Poly.const(2, 1),), QQ, ("x",), ("f",)))
>>> fs.polys[0] == {(2,): 1 + 0j, (0,): -1 + 0j}, fs.point.tolist(), fs.perturbable
(True, [(1+0j)], (True,))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.algebra.poly import Poly
from pipeline.systems.polysystem import PolySystem

FloatPoly = dict[tuple[int, ...], complex]

#: relative accuracy of an exact input after rounding to double precision
ROUNDING = 1e-15


@dataclass(frozen=True)
class FloatSystem:
    """Polynomials ``f_1..f_l`` in ``m`` unknowns with complex coefficients, and the point X.

    ``perturbable[j]`` is true for a physical constraint (bar or extra equation) and false
    for the slice that removes the trivial motions.
    """

    polys: tuple[FloatPoly, ...]
    point: np.ndarray
    perturbable: tuple[bool, ...]
    accuracy: float

    @property
    def m(self) -> int:
        return len(self.point)


def _float_poly(p: Poly, system: PolySystem) -> FloatPoly:
    """Coefficients of ``p`` in ``z_1..z_m`` with ``a`` evaluated (see :class:`FloatSystem`)."""
    out: FloatPoly = {}
    a = system.field.approx
    for e, c in p.terms.items():
        key = e[1:]
        out[key] = out.get(key, 0j) + complex(float(c) * a ** e[0])
    return {k: v for k, v in out.items() if v != 0}


def float_system(system: PolySystem) -> FloatSystem:
    """The floating-point image of ``system`` (see :class:`FloatSystem`)."""
    polys = tuple(_float_poly(f, system) for f in system.equations)
    point = np.array([complex(system.field.approx_value(_field_part(x))) for x in system.point])
    perturbable = tuple(j < system.constraint_count for j in range(len(polys)))
    accuracy = ROUNDING if system.accuracy is None else max(ROUNDING, float(system.accuracy))
    return FloatSystem(polys, point, perturbable, accuracy)


def _field_part(x: Poly) -> Poly:
    """A constant of the ``m + 1``-variable ring as a polynomial in ``a`` alone."""
    return x.restricted(1)


def evaluate(poly: FloatPoly, z: np.ndarray) -> complex:
    """``poly(z)`` for a complex vector ``z``."""
    return complex(sum(c * np.prod(z ** np.array(e)) for e, c in poly.items()))
