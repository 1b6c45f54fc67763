"""Real branches of a plane curve germ ``h(x, y) = 0`` at q0, from its tangent cone.

Let ``h_m`` be the lowest-degree form of ``h(q0 + u)``.  Over C the germ is a union of
branches, and the tangent cone is the product of the branches' tangent lines, each to the
power of the branch's multiplicity (C. T. C. Wall, *Singular Points of Plane Curves*,
Cambridge University Press 2004).  Hence a *simple* real linear factor ``l`` of ``h_m``
belongs to exactly one branch, of multiplicity 1 (smooth); it is invariant under complex
conjugation (its conjugate is tangent to the same real line), so its real points form a
smooth real curve through q0.  A branch tangent to a non-real line is not invariant, and
its only real point is q0.  So when every real linear factor of ``h_m`` is simple, the real
germ is the union of ``r`` smooth curves with distinct tangents, ``r`` the number of real
lines of ``h_m``:

- ``r = 0``: q0 is an isolated real point (a 0-dimensional manifold);
- ``r = 1``: V is a smooth curve near q0 (not a c-space singularity), ``C^K V`` = the line;
- ``r >= 2``: V is not a manifold at q0 (a c-space singularity).

A repeated real factor (a cusp, a tacnode, or a smooth branch of higher tangency) is not
decided here.  Seed 000 L1209-L1224: ``y^3 + y x^2 - x^4`` has ``h_3 = y (x^2 + y^2)``,
one simple real line, so V is smooth at 0 although rank J(0) = 0.

>>> from pipeline.io.cspace_file import cspace_from_dict
>>> cs = cspace_from_dict({"name": "c", "variables": ["x", "y"],
...                        "equations": ["y^3 + y*x^2 - x^4"]})
>>> b = real_branches(cs)
>>> b.real_lines, b.decided, b.tangent_cone
(1, True, 'y*(x**2 + y**2)')
"""

from __future__ import annotations

from dataclasses import dataclass

MAX_TANGENT_DEGREE = 12


@dataclass(frozen=True)
class PlaneCurveBranches:
    """``tangent_cone``: the lowest form, factored, in the variables' names at the origin and
    in the displacements ``d<name>`` elsewhere (display only); ``real_lines``: the
    number of distinct real lines in it; ``decided``: every real line is a simple factor."""

    tangent_cone: str
    degree: int
    real_lines: int
    decided: bool

    def to_json(self) -> dict:
        return {"tangent_cone": self.tangent_cone, "multiplicity": self.degree,
                "real_lines": self.real_lines, "decided": self.decided}


def real_branches(cs) -> PlaneCurveBranches | None:
    """The branch count above for a :class:`~pipeline.io.cspace_file.ConstraintSpace` with two
    variables and one equation over Q; ``None`` for anything else."""
    if cs.n != 2 or len(cs.equations) != 1 or not cs.field.is_rational:
        return None
    import sympy

    u = sympy.symbols("u1 u2")
    shift = [sympy.Rational(p.constant_value()) + ui for p, ui in zip(cs.point, u)]
    h = sympy.Integer(0)
    for e, c in cs.equations[0].terms.items():
        h += sympy.Rational(c.numerator, c.denominator) * shift[0] ** e[1] * shift[1] ** e[2]
    poly = sympy.Poly(sympy.expand(h), *u)
    m = int(min(sum(mon) for mon in poly.monoms()))
    if m > MAX_TANGENT_DEGREE:  # factoring has no time limit: keep it small
        return PlaneCurveBranches(f"not factored (degree {m} > {MAX_TANGENT_DEGREE})", m, 0, False)
    form = sum((c * u[0] ** i * u[1] ** j for (i, j), c in poly.terms() if i + j == m),
               sympy.Integer(0))
    _, factors = sympy.factor_list(form, *u)
    t = sympy.Symbol("t")
    lines, decided = 0, True
    for g, mult in factors:
        gp = sympy.Poly(g, *u)
        if gp.total_degree() == 1:
            real = 1
        else:
            dehom = sympy.Poly(g.subs({u[0]: t, u[1]: 1}), t)
            real = int(dehom.count_roots())  # g is irreducible: its roots are simple
        lines += real
        if real and mult > 1:
            decided = False
    at_origin = all(p.is_zero() for p in cs.point)
    shown = list(cs.variables) if at_origin else [f"d{v}" for v in cs.variables]
    text = str(sympy.factor(form).subs(dict(zip(u, sympy.symbols(shown)))))
    if not at_origin:  # in the displacements d<name> = <name> - q0
        text += " in " + ", ".join(f"d{v} = {v} - ({sympy.Rational(p.constant_value())})"
                                   for v, p in zip(cs.variables, cs.point))
    return PlaneCurveBranches(text, m, lines, decided)
