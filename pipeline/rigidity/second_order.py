"""Prestress stability and second-order rigidity from the stress energies on the flexes
(``docs/background.md``, "Infinitesimal and second-order rigidity").

Let v_1..v_k be a basis of the nontrivial infinitesimal flexes and omega_1..omega_s of the
self-stresses.  The stress energy of omega is the quadratic form
``Q_omega(v) = sum_e omega_e v^T K_e v`` (for bars ``sum omega_pq ||v_p - v_q||^2``), written
on the flex basis as the k x k matrices M_i.  Definitions (Connelly and Whiteley, "Second-order
rigidity and prestress stability for tensegrity frameworks", SIAM J. Discrete Math. 9 (1996)):

- **second-order rigid**: every second-order flex (v, w) has v trivial.  A flex v extends iff
  ``Q_omega(v) = 0`` for every stress (the Fredholm alternative on ``R w = -(v^T K_e v)_e/2``),
  so: the forms M_1..M_s have no common real zero but 0.
- **prestress stable**: some stress omega has Q_omega positive definite on the flexes, i.e. a
  combination ``sum c_i M_i`` is positive definite.  Prestress stable implies second-order
  rigid; the converse fails (Connelly and Whiteley's example, two flexes and two stresses).

Decided exactly (each verdict names its criterion):

- no flex: both hold (infinitesimally rigid); no stress: neither (every flex extends);
- the energies on the flexes all vanish: neither (every flex extends);
- one flex: both iff some energy is nonzero;
- the energies span one form M: both iff M is definite, else neither (a real isotropic or
  kernel vector of M extends);
- two flexes: binary forms.  Span of dimension 3 contains the identity: both.  Dimension 2:
  prestress stable iff the binary form ``det(alpha A + beta B)`` takes a positive value (then
  ``alpha A + beta B`` or its negative is definite); second-order rigid iff A and B have no
  common root in P^1, decided by whether the kernel of their 2 x 3 coefficient matrix is of
  the form (x^2, xy, y^2);
- otherwise (k >= 3): a definite combination found numerically (concave maximisation of the
  least eigenvalue) and checked exactly proves both.  Else a positive definite Y with
  ``trace(M_i Y) = 0`` for all i (found the same way in the orthogonal complement, checked
  exactly) proves that no combination is definite (trace(M Y) > 0 for M, Y definite): not
  prestress stable.  Second-order rigidity then needs the common zeros: none but 0 over C
  (Singular, a Groebner basis) proves it; a component of the common zeros that is a linear
  subspace over the field (real, since the field is) disproves it; with two independent energies and no definite
  combination, Calabi's theorem (Proc. AMS 15, 1964: for k >= 3, two forms without a common
  nontrivial real zero have a definite combination) gives a real common zero, hence second-
  order flexible.  Anything else is ``None`` (not decided), and the criterion says why.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field
from fractions import Fraction

from pipeline.algebra.field import Field
from pipeline.algebra.linalg import independent_rows, rank_kernel
from pipeline.algebra.poly import Poly
from pipeline.rigidity.definite import definiteness
from pipeline.rigidity.matrix import RigidityMatrix, Vector

FormMatrix = list[list[Poly]]


@dataclass(frozen=True)
class SecondOrderVerdict:
    """``prestress_stable`` and ``second_order_rigid``: True, False or None (not decided);
    ``criterion``: the sentence saying what decided; ``stress_combination``: coefficients c of
    a stress ``sum c_i omega_i`` whose energy is definite (a certificate of prestress
    stability), if found; ``dual_certificate``: a positive definite Y on the flexes with
    ``trace(M_i Y) = 0`` for every energy (a certificate that no combination is definite),
    if found; ``forms``: the energies M_i on the flex basis."""

    prestress_stable: bool | None
    second_order_rigid: bool | None
    criterion: str
    stress_combination: list[Poly] | None = None
    forms: list[FormMatrix] = dataclass_field(default_factory=list)
    dual_certificate: FormMatrix | None = None


def energy_forms(matrix: RigidityMatrix, flexes: list[Vector], stresses: list[Vector]
                 ) -> list[FormMatrix]:
    """The stress energies on the flex basis: ``M_i[a][b] = sum_e omega_i[e] v_a^T K_e v_b``."""
    f, k = matrix.field, len(flexes)
    per_row = [[[matrix.form(e, flexes[a], flexes[b]) if b >= a else None for b in range(k)]
                for a in range(k)] for e in range(len(matrix.rows))]
    forms = []
    for omega in stresses:
        m = [[Poly(1) for _ in range(k)] for _ in range(k)]
        for a in range(k):
            for b in range(a, k):
                total = Poly(1)
                for e, w in enumerate(omega):
                    if not w.is_zero():
                        total = total + w * per_row[e][a][b]
                m[a][b] = m[b][a] = f.reduce(total)
        forms.append(m)
    return forms


def second_order_verdict(forms: list[FormMatrix], k: int, field: Field, timeout: float = 60.0
                         ) -> SecondOrderVerdict:
    """Prestress stability and second-order rigidity from the energies ``forms`` on ``k``
    flexes (module docstring for the criteria)."""
    if k == 0:
        return SecondOrderVerdict(True, True, "infinitesimally rigid: no nontrivial flex")
    if not forms:
        return SecondOrderVerdict(False, False, "no self-stress: the rigidity matrix is onto, "
                                  "so every infinitesimal flex extends to a second-order flex",
                                  forms=forms)
    flat = [[m[a][b] for a in range(k) for b in range(a, k)] for m in forms]
    span = independent_rows(flat, field)
    basis = [forms[i] for i in span]
    if not basis:
        return SecondOrderVerdict(False, False, "every stress energy vanishes on the flexes: "
                                  "every infinitesimal flex extends", forms=forms)
    if k == 1:
        c = _unit(span[0], len(forms), field.sign(basis[0][0][0]))
        return SecondOrderVerdict(True, True, "one flex v, and a stress with nonzero energy "
                                  "on v", c, forms)
    if len(basis) == 1:
        kind = definiteness(basis[0], field)
        if kind in ("positive", "negative"):
            c = _unit(span[0], len(forms), 1 if kind == "positive" else -1)
            return SecondOrderVerdict(True, True, f"the stress energies span one form, {kind} "
                                      "definite on the flexes", c, forms)
        return SecondOrderVerdict(False, False, f"the stress energies span one form, {kind} on "
                                  "the flexes: a real flex with zero energy extends", forms=forms)
    if k == 2:
        return _binary(basis, span, len(forms), field, forms)
    return _general(basis, span, k, len(forms), field, forms, timeout)


def _general(basis: list[FormMatrix], span: list[int], k: int, s: int, field: Field,
             forms: list[FormMatrix], timeout: float) -> SecondOrderVerdict:
    """k >= 3 flexes and at least two independent energies: certificates both ways."""
    found = _numerical_combination(basis, field)
    if found is not None:
        c = [Poly(1)] * s
        for i, x in zip(span, found):
            c[i] = x
        return SecondOrderVerdict(True, True, f"a stress combination found numerically has "
                                  f"energy positive definite on the {k} flexes (checked "
                                  "exactly)", c, forms)
    orthogonal = _orthogonal_forms(basis, k, field)
    coefficients = _numerical_combination(orthogonal, field)
    dual = None if coefficients is None else [
        [field.reduce(sum((c * y[i][j] for c, y in zip(coefficients, orthogonal)), Poly(1)))
         for j in range(k)] for i in range(k)]
    pss = False if dual is not None else None
    why_pss = ("a positive definite Y with trace(M_i Y) = 0 for every stress energy M_i "
               "(found numerically, checked exactly) rules out a definite combination, so "
               "not prestress stable" if dual is not None else
               "no definite stress combination and no dual certificate found, so prestress "
               "stability is not decided")
    rigid, why_rigid = _common_zeros(basis, k, field, timeout)
    if rigid is False and pss is None:
        pss, why_pss = False, "not prestress stable (that would imply second-order rigid)"
    if rigid is None and pss is False and len(basis) == 2:
        rigid, why_rigid = False, ("two independent energies on k >= 3 flexes with no definite "
                                   "combination have a common real zero (Calabi 1964), so that "
                                   "flex extends")
    return SecondOrderVerdict(pss, rigid, f"{k} flexes, {len(basis)} independent stress "
                              f"energies: {why_pss}; {why_rigid}", forms=forms,
                              dual_certificate=dual)


def _orthogonal_forms(basis: list[FormMatrix], k: int, field: Field) -> list[FormMatrix]:
    """A basis of the symmetric matrices Y with trace(B Y) = 0 for every B in ``basis``."""
    pairs = [(a, b) for a in range(k) for b in range(a, k)]
    rows = [[m[a][b] if a == b else field.reduce(m[a][b] * 2) for a, b in pairs] for m in basis]
    _, kernel = rank_kernel(rows, len(pairs), field)
    out = []
    for v in kernel:
        y = [[Poly(1)] * k for _ in range(k)]
        for (a, b), x in zip(pairs, v):
            y[a][b] = y[b][a] = x
        out.append(y)
    return out


def _common_zeros(basis: list[FormMatrix], k: int, field: Field, timeout: float
                  ) -> tuple[bool | None, str]:
    """Second-order rigid if the energies have no common zero but 0 even over C (Singular,
    ``commonZeroDimension``); flexible if a component of their common zeros is a linear
    subspace over the field (``linearCommonZeros``); otherwise not decided, with the reason."""
    from pipeline.backends.runner import CasError
    from pipeline.backends.singular_forms import common_zeros

    try:
        dim, linear = common_zeros(basis, k, field, timeout)
    except CasError as e:
        return None, (f"the common-zero test did not answer ({e}), so second-order rigidity is "
                      "not decided")
    if dim == 0:
        return True, ("the energies have no common zero but 0 even over C (Singular: the "
                      "ideal of the forms has dimension 0), so second-order rigid")
    if linear:
        return False, (f"the energies vanish together on the linear subspace {linear[0]} of the "
                       "flex coordinates x(1..k), defined over the field and so containing real "
                       "flexes other than 0 (Singular, minAssGTZ): such a flex extends")
    return None, (f"the energies have common complex zeros (a cone of dimension {dim}), none on "
                  "a linear component over the field; whether a real one is among them is not "
                  "decided")


def _unit(i: int, n: int, sign: int) -> list[Poly]:
    return [Poly.const(1, sign if j == i else 0) for j in range(n)]


def _binary(basis: list[FormMatrix], span: list[int], s: int, field: Field,
            forms: list[FormMatrix]) -> SecondOrderVerdict:
    """Two flexes: the binary-form criteria of the module docstring."""
    if len(basis) == 3:
        # the span is every symmetric 2 x 2 matrix: solve sum c_i B_i = identity
        rows = [[b[0][0] for b in basis], [b[0][1] for b in basis], [b[1][1] for b in basis]]
        c = _solve3(rows, [Poly.const(1, 1), Poly(1), Poly.const(1, 1)], field)
        full = [Poly(1)] * s
        for i, x in zip(span, c):
            full[i] = x
        return SecondOrderVerdict(True, True, "two flexes, and the stress energies span every "
                                  "quadratic form on them (the identity among them)", full, forms)
    a, b = basis
    det = lambda m: field.reduce(m[0][0] * m[1][1] - m[0][1] * m[0][1])  # noqa: E731
    p, r = det(a), det(b)
    q = field.reduce(a[0][0] * b[1][1] + a[1][1] * b[0][0] - a[0][1] * b[0][1] * 2)
    # det(alpha A + beta B) = p alpha^2 + q alpha beta + r beta^2
    disc = field.reduce(q * q - p * r * 4)
    alpha_beta = None
    if field.sign(p) > 0:
        alpha_beta = (Poly.const(1, 1), Poly(1))
    elif field.sign(r) > 0:
        alpha_beta = (Poly(1), Poly.const(1, 1))
    elif field.sign(disc) > 0:
        if r.is_zero():
            alpha_beta = (Poly.const(1, 1), field.reduce((Poly.const(1, 1) - p) * field.inverse(q)))
        else:
            alpha_beta = (Poly.const(1, 1), field.reduce(-q * field.inverse(r * 2)))
    common = _common_root(a, b, field)
    rigid = common is None
    why_rigid = ("A and B have no common zero in P^1" if rigid else
                 "A and B have a common real zero: that flex extends")
    if alpha_beta is None:
        return SecondOrderVerdict(False, rigid, "two flexes, stress energies A, B: det(alpha A + "
                                  "beta B) takes no positive value, so no combination is "
                                  f"definite (not prestress stable); {why_rigid}", forms=forms)
    al, be = alpha_beta
    m = [[field.reduce(al * a[i][j] + be * b[i][j]) for j in range(2)] for i in range(2)]
    sign = 1 if field.sign(m[0][0]) > 0 else -1
    full = [Poly(1)] * s
    full[span[0]], full[span[1]] = al.scale(sign), be.scale(sign)
    return SecondOrderVerdict(True, True, "two flexes, stress energies A, B: a combination with "
                              "positive determinant is definite", full, forms)


def _common_root(a: FormMatrix, b: FormMatrix, field: Field) -> tuple[Poly, Poly] | None:
    """A common zero [x : y] of two independent binary quadratic forms, or None.  The forms
    are the rows (A11, 2 A12, A22) acting on (x^2, xy, y^2); the kernel of this 2 x 3 matrix is
    one line, and a common zero exists iff it is spanned by (x^2, xy, y^2), i.e. iff its
    vector (k1, k2, k3) has k2^2 = k1 k3."""
    rows = [[m[0][0], field.reduce(m[0][1] * 2), m[1][1]] for m in (a, b)]
    _, kernel = rank_kernel(rows, 3, field)
    k1, k2, k3 = kernel[0]
    if not field.is_zero(k2 * k2 - k1 * k3):
        return None
    return (k1, k2) if not k1.is_zero() else (Poly(1), Poly.const(1, 1))


def _solve3(rows: list[list[Poly]], rhs: list[Poly], field: Field) -> list[Poly]:
    """The solution of a 3 x 3 nonsingular system (Gauss-Jordan)."""
    m = [list(r) + [x] for r, x in zip(rows, rhs)]
    for c in range(3):
        piv = next(i for i in range(c, 3) if not m[i][c].is_zero())
        m[c], m[piv] = m[piv], m[c]
        inv = field.inverse(m[c][c])
        m[c] = [field.reduce(x * inv) for x in m[c]]
        for i in range(3):
            if i != c and not m[i][c].is_zero():
                f = m[i][c]
                m[i] = [field.reduce(x - f * y) for x, y in zip(m[i], m[c])]
    return [m[i][3] for i in range(3)]


def _numerical_combination(basis: list[FormMatrix], field: Field, restarts: int = 12,
                           steps: int = 300) -> list[Poly] | None:
    """Coefficients c (rationals) with ``sum c_i B_i`` positive definite, or None.  The least
    eigenvalue of ``sum c_i B_i`` is concave in c; projected supergradient ascent on the unit
    sphere from several starts, then each candidate is rounded to rationals and checked by
    :func:`definiteness` (so a returned c is proven, never trusted from floats)."""
    import numpy as np

    if not basis:
        return None
    mats = np.array([[[field.approx_value(x) for x in row] for row in m] for m in basis])
    scale = max(np.abs(mats).max(), 1e-300)
    mats = mats / scale
    rng = np.random.default_rng(0)
    s = len(basis)
    starts = [np.eye(s)[i] * sign for i in range(s) for sign in (1, -1)]
    starts += [rng.standard_normal(s) for _ in range(restarts)]
    for c in starts:
        c = c / np.linalg.norm(c)
        for t in range(steps):
            w, vecs = np.linalg.eigh(np.tensordot(c, mats, 1))
            if w[0] > 1e-9:
                break
            grad = np.array([vecs[:, 0] @ m @ vecs[:, 0] for m in mats])
            step = c + grad / np.sqrt(t + 1)
            if np.linalg.norm(step) < 1e-12:  # the supergradient undid the point: restart
                break
            c = step / np.linalg.norm(step)
        if w[0] <= 1e-9:
            continue
        for den in (10 ** 3, 10 ** 6, 10 ** 12):
            exact = [Poly.const(1, Fraction(float(x)).limit_denominator(den)) for x in c]
            combo = [[field.reduce(sum((e * m[i][j] for e, m in zip(exact, basis)), Poly(1)))
                      for j in range(len(basis[0]))] for i in range(len(basis[0]))]
            if definiteness(combo, field) == "positive":
                return exact
    return None
