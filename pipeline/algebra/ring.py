"""Polynomial rings ``K[z_1..z_m]`` over the coefficient field K = Q or Q(a).

A :class:`PolyRing` knows its field and the generated names of its variables; its elements
are :class:`~pipeline.algebra.poly.Poly` objects in ``1 + m`` variables, variable 0 being the
field generator ``a`` (unused over Q) and variable ``i`` the unknown ``z_i``.  Everything
that depends on the ring goes through it: the generators, moving field elements in and out
(:meth:`from_field`, :meth:`to_field`), reduction modulo the minimal polynomial, partial
derivatives, evaluation at a point, and printing in CAS syntax with generated names only.

>>> from pipeline.algebra.field import QQ
>>> R = PolyRing(QQ, ("x", "y"))
>>> x, y = R.gens
>>> f = x ** 2 * y - 3 * y
>>> R.format(f), R.format(R.derivative(f, 0)), R.format(R.derivative(f, 1))
('x^2*y-3*y', '2*x*y', 'x^2-3')
>>> R.evaluate(f, [R.field_element(2), R.field_element(1)]).constant_value()
Fraction(1, 1)
>>> {i: R.format(d) for i, d in R.gradient(f).items()}
{0: '2*x*y', 1: 'x^2-3'}
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Monomial, Number, Poly, exponent_of


@dataclass(frozen=True)
class PolyRing:
    """``field[names]``: the unknowns get the names ``names`` (generated names such as
    ``z1`` or ``q(1)``, never a user's text, since :meth:`format` prints them)."""

    field: Field
    names: tuple[str, ...]

    @property
    def m(self) -> int:
        """The number of unknowns."""
        return len(self.names)

    @property
    def nvars(self) -> int:
        """Variables of the underlying :class:`Poly`: the generator ``a``, then the unknowns."""
        return 1 + self.m

    @property
    def gens(self) -> tuple[Poly, ...]:
        """The unknowns as ring elements."""
        return tuple(Poly.var(self.nvars, i) for i in range(1, self.nvars))

    def const(self, c: Number) -> Poly:
        return Poly.const(self.nvars, c)

    def zero(self) -> Poly:
        return Poly(self.nvars)

    @staticmethod
    def field_element(c: Number) -> Poly:
        """A rational number as a field element (a polynomial in ``a`` alone)."""
        return Poly.const(1, c)

    def from_field(self, x: Poly) -> Poly:
        """A field element (a polynomial in ``a`` alone) as a constant of the ring."""
        return x.extended(self.nvars)

    def to_field(self, p: Poly) -> Poly:
        """A constant of the ring as a field element (error if an unknown occurs)."""
        return p.restricted(1)

    def reduce(self, p: Poly) -> Poly:
        """``p`` with the powers of ``a`` reduced modulo the minimal polynomial."""
        return self.field.reduce(p)

    def derivative(self, p: Poly, i: int) -> Poly:
        """The partial derivative of ``p`` with respect to the unknown ``i`` (0-based)."""
        k = i + 1
        terms: dict[Monomial, Fraction] = {}
        for mono, c in p.monomials.items():
            e = exponent_of(mono, k)
            if e:
                d = tuple((j, x - 1 if j == k else x) for j, x in mono if j != k or x > 1)
                terms[d] = terms.get(d, Fraction(0)) + c * e
        return Poly.from_monomials(self.nvars, terms)

    def gradient(self, p: Poly) -> dict[int, Poly]:
        """The nonzero partial derivatives of ``p`` by the unknowns (0-based) that occur in
        it, all in one pass over its terms (the slice of a framework of n points is linear in
        all 2n unknowns: one derivative at a time would cost n^2)."""
        parts: dict[int, dict[Monomial, Fraction]] = {}
        for mono, c in p.monomials.items():
            for k, e in mono:
                if k == 0:
                    continue
                d = tuple((j, x - 1 if j == k else x) for j, x in mono if j != k or x > 1)
                terms = parts.setdefault(k - 1, {})
                terms[d] = terms.get(d, Fraction(0)) + c * e
        out = {i: Poly.from_monomials(self.nvars, t) for i, t in sorted(parts.items())}
        return {i: q for i, q in out.items() if not q.is_zero()}

    def evaluate(self, p: Poly, point: Sequence[Poly]) -> Poly:
        """``p`` at the point whose coordinates are the field elements ``point``: a field
        element, reduced."""
        if len(point) != self.m:
            raise ValueError(f"point: {len(point)} coordinates for {self.m} unknowns")
        return self.to_field(self.reduce(p.substitute([None] + [self.from_field(x) for x in point])))

    def jacobian_at(self, polys: Sequence[Poly], point: Sequence[Poly]) -> list[list[Poly]]:
        """The matrix ``d f_i / d z_j`` at the point, as field elements."""
        return [[self.evaluate(self.derivative(f, j), point) for j in range(self.m)] for f in polys]

    def sparse_jacobian_at(self, polys: Sequence[Poly], point: Sequence[Poly]
                           ) -> list[dict[int, Poly]]:
        """The rows of :meth:`jacobian_at` as dicts ``column -> nonzero entry``, computing only
        the derivatives by the unknowns that occur in each polynomial (a distance equation
        has 4 or 6 of them, whatever the size of the framework)."""
        if len(point) != self.m:
            raise ValueError(f"point: {len(point)} coordinates for {self.m} unknowns")
        values = [None] + [self.from_field(x) for x in point]  # converted once, not per entry
        rows = []
        for f in polys:
            row = {}
            for j, d in self.gradient(f).items():
                v = self.to_field(self.reduce(d.substitute(values)))
                if not v.is_zero():
                    row[j] = v
            rows.append(row)
        return rows

    def format(self, p: Poly) -> str:
        """``p`` in the syntax shared by Singular and Macaulay2, reduced, with the generated
        names (``a`` for the field generator)."""
        return self.reduce(p).format(("a",) + self.names)


def determinant(rows: Sequence[Sequence[Poly]], ring: PolyRing) -> Poly:
    """The determinant of a square matrix of ring elements, by expansion along the rows
    with the minors of the columns chosen so far shared (2^n products, no division).

    >>> from pipeline.algebra.field import QQ
    >>> ring = PolyRing(QQ, ("z1", "z2"))
    >>> x, y = ring.gens
    >>> ring.format(determinant([[x, y], [y, x]], ring))
    'z1^2-z2^2'
    """
    n = len(rows)
    minors: dict[frozenset, Poly] = {frozenset(): ring.const(1)}
    for k in range(n):
        nxt: dict[frozenset, Poly] = {}
        for cols, minor in minors.items():
            if minor.is_zero():
                continue
            for j in range(n):
                if j in cols or rows[k][j].is_zero():
                    continue
                sign = -1 if sum(1 for c in cols if c > j) % 2 else 1
                key = cols | {j}
                term = ring.reduce(minor * rows[k][j] * sign)
                nxt[key] = nxt[key] + term if key in nxt else term
        minors = nxt
    return ring.reduce(minors.get(frozenset(range(n)), ring.zero()))
