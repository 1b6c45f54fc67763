"""Sparse multivariate polynomials with rational coefficients.

A :class:`Poly` lives in ``Q[v_0, ..., v_{n-1}]``.  The pipeline uses ``v_0 = a`` for the
generator of the number field (unused when the field is Q) and ``v_1 .. v_m`` for the
unknowns, so an element of ``Q(a)[z_1..z_m]`` is a ``Poly`` whose exponents of ``a`` are
reduced modulo the minimal polynomial (:func:`reduce_mod_minpoly`).

This small class exists so that building a system needs no computer algebra import on the
hot path (importing sympy alone costs about 0.5 s); it implements only ring operations,
substitution and printing.

>>> x, y = Poly.var(2, 0), Poly.var(2, 1)
>>> p = (x - y) ** 2 - 2
>>> p.format(["x", "y"])
'x^2-2*x*y+y^2-2'
>>> p.substitute([Poly.const(2, 1), Poly.const(2, -1)]).constant_value()
Fraction(2, 1)
"""

from __future__ import annotations

import sys
from fractions import Fraction
from typing import Iterable, Sequence, Union

Number = Union[int, Fraction]


class Poly:
    """A polynomial in ``nvars`` variables: a map exponent tuple -> nonzero Fraction."""

    __slots__ = ("nvars", "terms")

    def __init__(self, nvars: int, terms: dict[tuple[int, ...], Fraction] | None = None) -> None:
        self.nvars = nvars
        self.terms = {e: c for e, c in (terms or {}).items() if c != 0}

    # constructors -------------------------------------------------------------------
    @classmethod
    def const(cls, nvars: int, c: Number) -> "Poly":
        return cls(nvars, {(0,) * nvars: Fraction(c)})

    @classmethod
    def var(cls, nvars: int, i: int) -> "Poly":
        e = [0] * nvars
        e[i] = 1
        return cls(nvars, {tuple(e): Fraction(1)})

    # arithmetic ---------------------------------------------------------------------
    def _coerce(self, other: "Poly | Number") -> "Poly":
        if isinstance(other, Poly):
            if other.nvars != self.nvars:
                raise ValueError("polynomials in different numbers of variables")
            return other
        return Poly.const(self.nvars, other)

    def __add__(self, other: "Poly | Number") -> "Poly":
        o = self._coerce(other)
        t = dict(self.terms)
        for e, c in o.terms.items():
            t[e] = t.get(e, 0) + c
        return Poly(self.nvars, t)

    __radd__ = __add__

    def __neg__(self) -> "Poly":
        return Poly(self.nvars, {e: -c for e, c in self.terms.items()})

    def __sub__(self, other: "Poly | Number") -> "Poly":
        return self + (-self._coerce(other))

    def __rsub__(self, other: Number) -> "Poly":
        return self._coerce(other) - self

    def __mul__(self, other: "Poly | Number") -> "Poly":
        o = self._coerce(other)
        t: dict[tuple[int, ...], Fraction] = {}
        for e1, c1 in self.terms.items():
            for e2, c2 in o.terms.items():
                e = tuple(a + b for a, b in zip(e1, e2))
                t[e] = t.get(e, 0) + c1 * c2
        return Poly(self.nvars, t)

    __rmul__ = __mul__

    def __pow__(self, k: int) -> "Poly":
        if not isinstance(k, int) or k < 0:
            raise ValueError("exponent must be a non-negative integer")
        if k == 0:
            return Poly.const(self.nvars, 1)
        result: Poly | None = None
        base = self
        while True:  # square-and-multiply without the final squaring or a product with 1
            if k & 1:
                result = base if result is None else result * base
            k >>= 1
            if not k:
                return result
            base = base * base

    def scale(self, c: Number) -> "Poly":
        return Poly(self.nvars, {e: c * v for e, v in self.terms.items()})

    # queries ------------------------------------------------------------------------
    def is_zero(self) -> bool:
        return not self.terms

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (int, Fraction)):
            other = Poly.const(self.nvars, other)
        return isinstance(other, Poly) and self.nvars == other.nvars and self.terms == other.terms

    def __hash__(self) -> int:
        return hash((self.nvars, frozenset(self.terms.items())))

    def is_constant(self) -> bool:
        return all(not any(e) for e in self.terms)

    def constant_value(self) -> Fraction:
        """The value of a constant polynomial (error if it is not constant)."""
        if not self.is_constant():
            raise ValueError("polynomial is not constant")
        return self.terms.get((0,) * self.nvars, Fraction(0))

    def uses_only(self, indices: Iterable[int]) -> bool:
        """True if no variable outside ``indices`` occurs."""
        allowed = set(indices)
        return all(k in allowed for e in self.terms for k, x in enumerate(e) if x)

    def extended(self, nvars: int) -> "Poly":
        """The same polynomial in a ring with ``nvars >= self.nvars`` variables, the first ones
        being this ring's (a field element in ``a`` becomes a constant of ``Q(a)[z]``).

        >>> Poly.var(1, 0).extended(3).format(["a", "x", "y"])
        'a'
        """
        if nvars < self.nvars:
            raise ValueError(f"nvars: {nvars} is fewer than the {self.nvars} variables of the polynomial")
        pad = (0,) * (nvars - self.nvars)
        return Poly(nvars, {e + pad: c for e, c in self.terms.items()})

    def restricted(self, nvars: int) -> "Poly":
        """The same polynomial in the ring of the first ``nvars`` variables; it must not use
        the others (an element of ``Q(a)[z]`` without ``z`` is a field element).

        >>> (Poly.var(3, 0) * 2).restricted(1).format(["a"])
        '2*a'
        """
        if not self.uses_only(range(nvars)):
            raise ValueError(f"nvars: the polynomial uses variables beyond the first {nvars}")
        return Poly(nvars, {e[:nvars]: c for e, c in self.terms.items()})

    def total_degree(self) -> int:
        return max((sum(e) for e in self.terms), default=0)

    def substitute(self, values: Sequence["Poly | None"]) -> "Poly":
        """Replace variable i by ``values[i]`` (kept when ``None``)."""
        result = Poly(self.nvars)
        powers: dict[tuple[int, int], Poly] = {}
        for e, c in self.terms.items():
            term = Poly.const(self.nvars, c)
            keep = [0] * self.nvars
            for i, k in enumerate(e):
                if not k:
                    continue
                if values[i] is None:
                    keep[i] = k
                else:
                    if (i, k) not in powers:
                        powers[(i, k)] = values[i] ** k
                    term = term * powers[(i, k)]
            if any(keep):
                term = term * Poly(self.nvars, {tuple(keep): Fraction(1)})
            result = result + term
        return result

    # printing -----------------------------------------------------------------------
    def format(self, names: Sequence[str]) -> str:
        """Print in the syntax shared by Singular and Macaulay2 (``3/7*a^2*z1``).

        Only generated variable names and rational numbers appear, never user text.
        Terms are in decreasing degree, then lexicographic order, so output is stable.
        """
        if not self.terms:
            return "0"
        out = []
        for e in sorted(self.terms, key=lambda e: (-sum(e), tuple(-x for x in e))):
            c = self.terms[e]
            mono = "*".join(
                names[i] if k == 1 else f"{names[i]}^{k}" for i, k in enumerate(e) if k
            )
            sign = "-" if c < 0 else "+"
            a = abs(c)
            num = _int_text(a.numerator) if a.denominator == 1 else \
                f"{_int_text(a.numerator)}/{_int_text(a.denominator)}"
            if mono and a == 1:
                body = mono
            elif mono:
                body = f"{num}*{mono}"
            else:
                body = num
            out.append(sign + body)
        s = "".join(out)
        return s[1:] if s.startswith("+") else s

    def __repr__(self) -> str:
        return f"Poly({self.format([f'v{i}' for i in range(self.nvars)])})"


def _int_text(n: int) -> str:
    """Decimal digits of ``n``, also beyond Python's 4300-digit limit for ``str(int)`` (the
    inputs are bounded by :data:`pipeline.algebra.expr.MAX_DIGITS`, but a polynomial built
    from them may have longer coefficients)."""
    try:
        return str(n)
    except ValueError:
        limit = sys.get_int_max_str_digits()
        sys.set_int_max_str_digits(0)
        try:
            return str(n)
        finally:
            sys.set_int_max_str_digits(limit)


def reduce_mod_minpoly(p: Poly, minpoly: Sequence[Fraction] | None, var: int = 0) -> Poly:
    """Reduce the exponents of variable ``var`` of ``p`` modulo ``minpoly``.

    ``minpoly`` lists the coefficients of the minimal polynomial from degree 0 upwards; it
    need not be monic.  ``None`` means the field is Q (nothing to reduce).

    >>> a = Poly.var(1, 0)
    >>> reduce_mod_minpoly(a ** 3, [Fraction(-2), 0, Fraction(1)]).format(["a"])
    '2*a'
    """
    if minpoly is None:
        return p
    d = len(minpoly) - 1
    lead = Fraction(minpoly[-1])
    # rewrite a^d = -(m_0 + ... + m_{d-1} a^{d-1}) / lead, repeatedly from the top
    terms = dict(p.terms)
    while True:
        high = [e for e in terms if e[var] >= d]
        if not high:
            return Poly(p.nvars, terms)
        e = max(high, key=lambda e: e[var])
        c = terms.pop(e)
        for j in range(d):
            if minpoly[j] == 0:
                continue
            f = list(e)
            f[var] = e[var] - d + j
            f = tuple(f)
            terms[f] = terms.get(f, 0) - c * Fraction(minpoly[j]) / lead
            if terms[f] == 0:
                del terms[f]
