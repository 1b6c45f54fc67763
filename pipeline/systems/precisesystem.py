"""High-precision images of a PolySystem, for the quad-double continuation of the
perturbation count (:mod:`pipeline.methods.precise_count`).

A :class:`PreciseSystem` is a :class:`~pipeline.systems.floatsystem.FloatSystem` with
coefficients and X as ``mpmath.mpc`` numbers (of the private context :data:`MP`) with :data:`DIGITS` significant decimal digits,
correctly rounded from the exact field elements, so that a perturbation of relative size
``1e-36`` is not drowned by the rounding of the coefficients (in double precision it would be,
from about ``1e-13`` on: :data:`pipeline.systems.floatsystem.ROUNDING`).  It exists only for
exact input: over Q always; over Q(a) when the field carries a rational approximation of
``a`` (``approx_fraction``, 60 digits from the definition files), which bounds the accuracy
by ``1e-58`` relative.

>>> from pipeline.algebra.poly import Poly
>>> from pipeline.algebra.field import QQ
>>> from pipeline.systems.polysystem import PolySystem
>>> from fractions import Fraction
>>> z = Poly.var(2, 1)
>>> ps = precise_system(PolySystem((z * z - Poly.const(2, Fraction(1, 3)),),
...                                (Poly.const(2, 1),), QQ, ("x",), ("f",)))
>>> MP.nstr(ps.polys[0][(0,)].real, 20), ps.accuracy
('-0.33333333333333333333', 1e-78)
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import mpmath

from pipeline.algebra.poly import Poly
from pipeline.systems.polysystem import PolySystem

#: significant decimal digits of the coefficients and of X (quad double carries about 62)
DIGITS = 80

#: the mpmath context of every high-precision number here: a private one, so that the
#: working precision of ``mpmath.mp`` (which sympy shares) is never changed
MP = mpmath.MPContext()
MP.dps = DIGITS

PrecisePoly = dict[tuple[int, ...], mpmath.mpc]


class NoPreciseImage(ValueError):
    """The system has no high-precision image: its input is approximate, or its number field
    has no rational approximation of the generator."""


@dataclass(frozen=True)
class PreciseSystem:
    """Polynomials ``f_1..f_l`` in ``m`` unknowns with ``mpmath.mpc`` coefficients, X, which
    equations are perturbable (as in :class:`~pipeline.systems.floatsystem.FloatSystem`) and
    the relative accuracy of the coefficients and of X."""

    polys: tuple[PrecisePoly, ...]
    point: tuple[mpmath.mpc, ...]
    perturbable: tuple[bool, ...]
    accuracy: float

    @property
    def m(self) -> int:
        return len(self.point)


def _value(element: Poly, system: PolySystem) -> mpmath.mpc:
    """A field element (a polynomial in ``a`` alone) as a number: over Q its rational value,
    over Q(a) the sum ``c_k a^k`` in rational arithmetic at the approximation of ``a``."""
    a = getattr(system.field, "approx_fraction", None)
    total = Fraction(0)
    for e, c in element.terms.items():
        if e[0] and a is None:
            raise NoPreciseImage("the number field has no rational approximation of its "
                                 "generator (approx_fraction)")
        total += Fraction(c) * (Fraction(a) ** e[0] if e[0] else 1)
    return MP.mpc(MP.mpf(total.numerator) / total.denominator)


def _precise_poly(p: Poly, system: PolySystem) -> PrecisePoly:
    parts: dict[tuple[int, ...], dict[tuple[int, ...], object]] = {}
    for e, c in p.terms.items():
        parts.setdefault(e[1:], {})[(e[0],)] = c
    out = {key: _value(Poly(1, terms), system) for key, terms in parts.items()}
    return {k: v for k, v in out.items() if v != 0}


def precise_system(system: PolySystem) -> PreciseSystem:
    """The image of ``system`` with :data:`DIGITS` digits (see :class:`PreciseSystem`);
    raises :class:`NoPreciseImage` for approximate input or a field without an approximation
    of its generator."""
    if not system.exact:
        raise NoPreciseImage("the input is approximate (accuracy "
                             f"{float(system.accuracy):.2g}): more digits would be noise")
    polys = tuple(_precise_poly(f, system) for f in system.equations)
    point = tuple(_value(x.restricted(1), system) for x in system.point)
    has_a = getattr(system.field, "approx_fraction", None) is not None
    accuracy = 1e-58 if has_a else 10.0 ** (2 - DIGITS)
    perturbable = tuple(j < system.constraint_count for j in range(len(polys)))
    return PreciseSystem(polys, point, perturbable, accuracy)
