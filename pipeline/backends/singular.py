"""Singular back-end: scripts that call ``m2scripts/flexion.lib``.

Only :class:`~pipeline.systems.polysystem.PolySystem` objects come in; the script text is made of
generated names (``a``, ``z1``...) and rationals printed by :meth:`Poly.format`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from math import factorial
from typing import Any

from pipeline.algebra.field import Field
from pipeline.backends.runner import CasOutput, CasScriptError, run_script, scripts_dir
from pipeline.systems.polysystem import PolySystem

NAME = "Singular"
ERROR_MARKER = "   ? "


@dataclass(frozen=True)
class LocalGerm:
    """Local dimension and (if 0-dimensional) multiplicity of ``V(I)`` at X."""

    dimension: int
    multiplicity: int | None
    seconds: float
    version: str


@dataclass(frozen=True)
class GlobalAnswer:
    """Result of ``globalMultiplicity`` in ``flexion.lib`` (see its header)."""

    route: str
    global_dimension: int
    isolated: bool
    multiplicity: int | None
    components: int
    conjugates: int
    seconds: float
    version: str


def singular_version(out: CasOutput) -> str:
    v = out.one("version")
    return f"Singular {v[0]}.{v[1]}.{v[2]} ({v})" if len(v) == 4 and v.isdigit() else f"Singular {v}"


def ring_lines(name: str, variables: str, field: Field, ordering: str = "dp",
               parameters: int = 0) -> str:
    """``ring name = ...;`` over Q, or over Q(a) (coefficients ``(0,a)`` with the minimal
    polynomial, which Singular accepts with global and local orderings): the one place where
    the coefficient field of a Singular ring is written.  The minimal polynomial is printed
    by :meth:`~pipeline.algebra.field.NumberField.minpoly_text` (only ``a`` and rationals).

    With ``parameters = m > 0`` the coefficients are the rational functions ``Q(p(1..m))``;
    Singular allows a minimal polynomial only with a single parameter, so a field generator
    ``a`` is then appended as the last *variable* (``ordering`` must cover it) and the caller
    adds the minimal polynomial to its ideals: ``Q(p)[x, a]/(minpoly(a)) = Q(p)(a)[x]``, the
    minimal polynomial staying irreducible over the purely transcendental ``Q(p)``.

    >>> from fractions import Fraction
    >>> from pipeline.algebra.field import QQ, NumberField
    >>> ring_lines("R", "x,y", QQ)
    'ring R = 0,(x,y),dp;\\n'
    >>> k = NumberField((Fraction(-2), Fraction(0), Fraction(1)), 1.414, "sqrt(2)")
    >>> ring_lines("L", "q(1..2)", k, "ds")
    'ring L = (0,a),(q(1..2)),ds;\\nminpoly = a^2-2;\\n'
    >>> ring_lines("P", "x(1..2)", k, "(dp(2),dp(1))", parameters=3)
    'ring P = (0,p(1..3)),(x(1..2),a),(dp(2),dp(1));\\n'
    """
    if parameters:
        more = "" if field.is_rational else ",a"
        return f"ring {name} = (0,p(1..{parameters})),({variables}{more}),{ordering};\n"
    if field.is_rational:
        return f"ring {name} = 0,({variables}),{ordering};\n"
    return f"ring {name} = (0,a),({variables}),{ordering};\nminpoly = {field.minpoly_text()};\n"


def library_line(library: str) -> str:
    """``LIB "...";`` for one of our libraries in ``m2scripts/``."""
    return f'LIB "{scripts_dir() / library}";\n'


def _header(library: str = "flexion.lib") -> str:
    return library_line(library) + 'print("@@version " + string(system("version")));\n'


def _global_ring(system: PolySystem) -> str:
    """Ring over Q with the field generator ``a`` as a variable; ideal I includes minpoly(a)."""
    names = system.unknown_names()
    if not system.field.is_rational:
        names = ["a"] + names
    gens = system.equation_texts()
    mX = system.maximal_ideal_texts()
    ev = system.point_texts()
    if not system.field.is_rational:
        gens = gens + [system.minpoly_text()]
        mX = [system.minpoly_text()] + mX
        ev = ["a"] + ev
    return (f"ring R = 0,({','.join(names)}),dp;\n"
            f"ideal I = {_ideal(gens)};\n"
            f"ideal mX = {_ideal(mX)};\n"
            f"ideal ev = {_ideal(ev)};\n")


def _local_ring(system: PolySystem) -> str:
    """Ring over Q or over (0,a) with minpoly; global order (localGerm switches to ds)."""
    ring = ring_lines("R", ",".join(system.unknown_names()), system.field)
    return (ring + f"ideal I = {_ideal(system.equation_texts())};\n"
            f"ideal pt = {_ideal(system.point_texts())};\n")


def _ideal(gens: list[str]) -> str:
    return ",\n  ".join(gens) if gens else "0"


def run(script: str, timeout: float) -> CasOutput:
    """Run a Singular script (the sentinel and ``quit;`` are appended) with a time limit."""
    return run_script(NAME, ["Singular", "-q", "--no-warn", "-t"], script + 'print("@@done");\nquit;\n',
                      ".sing", timeout, ERROR_MARKER)


def local_germ_script(system: PolySystem) -> str:
    return (_header("flexion_local.lib") + _local_ring(system) +
            "list answer = localGerm(I, pt);\n"
            'print("@@dim " + string(answer[1]));\n'
            'print("@@vdim " + string(answer[2]));\n')


def local_germ(system: PolySystem, timeout: float) -> LocalGerm:
    """Local dimension and multiplicity at X by a local standard basis (``localGerm``)."""
    out = run(local_germ_script(system), timeout)
    d, mu = int(out.one("dim")), int(out.one("vdim"))
    return LocalGerm(d, mu if d == 0 else None, out.seconds, singular_version(out))


def isolated_by_saturation(system: PolySystem, timeout: float) -> tuple[bool, float, str]:
    """Whether X is isolated in V(I), by ``I : m_X^infinity`` (``isolatedBySaturation``)."""
    script = (_header() + _global_ring(system) +
              'print("@@isolated " + string(isolatedBySaturation(I, mX)[1]));\n')
    out = run(script, timeout)
    return out.one("isolated") == "1", out.seconds, singular_version(out)


def global_multiplicity_script(system: PolySystem) -> str:
    return (_header() + _global_ring(system) +
            "list answer = globalMultiplicity(I, mX, ev);\n" +
            "".join(f'print("@@{k} " + string(answer[{i}]));\n' for i, k in
                    enumerate(["route", "gdim", "isolated", "mult", "ncomp", "ndeg"], start=1)))


def global_multiplicity(system: PolySystem, timeout: float) -> GlobalAnswer:
    """The 3-step algorithm of seed 001 (``globalMultiplicity`` in flexion.lib)."""
    out = run(global_multiplicity_script(system), timeout)
    iso = out.one("isolated") == "1"
    mult = int(out.one("mult"))
    return GlobalAnswer(out.one("route"), int(out.one("gdim")), iso, mult if iso else None,
                        int(out.one("ncomp")), int(out.one("ndeg")), out.seconds, singular_version(out))


@dataclass(frozen=True)
class UResultantData:
    """What ``flexion_uresultant.lib`` found for the U-resultant route (see its header).

    ``gens`` are the ``k`` minimal generators of the component at X reduced to its tangent
    space, in the unknowns ``y1..ye`` (X at the origin); ``chow`` holds, per linear form,
    ``(N, exponent)``: the degree of ``det(u0 Id + M_l)`` and the exponent of ``u0`` in it on the quotient named by
    ``chow_of`` (``"I"`` when I is 0-dimensional, ``"Q"`` for the component at X).
    """

    global_dimension: int
    infinity_dimension: int
    isolated: bool
    tangent_dimension: int
    eliminated: int
    min_generators: int
    gens: tuple[str, ...]
    chow_of: str
    chow: tuple[tuple[int, int], ...]
    seconds: float
    version: str


def uresultant_script(system: PolySystem, forms: list[list[int]]) -> str:
    """Script for :func:`uresultant_data`; ``forms`` are the integer coefficient vectors of
    the linear forms l for the Chow form.  X is moved to the origin first."""
    m = system.m
    shift = ", ".join(f"z{i + 1} + ({x})" for i, x in enumerate(system.point_texts()))
    lines = [_header("flexion_uresultant.lib"), _local_ring(system),
             'print("@@infdim " + string(infinityDimension(I)));\n',
             f"map toX = R, {shift};\n",
             "ideal It = toX(I);\n",
             "int gdim = dim(std(It));\n",
             'print("@@gdim " + string(gdim));\n',
             "list c = componentAtPoint(I, pt);\n",
             'print("@@iso " + string(c[1]));\n',
             "ideal A = It;\n",
             'string chowOf = "I";\n',
             "if (c[1] == 1) {\n"
             '  print("@@e " + string(c[3])); print("@@r " + string(c[4]));\n'
             '  print("@@k " + string(c[6])); print("@@gens " + c[7]);\n'
             '  if (gdim > 0) { A = c[2]; chowOf = "Q"; }\n'
             "}\n",
             'print("@@chowof " + chowOf);\n',
             "list ch;\n"]
    for c in forms:
        if len(c) != m:
            raise ValueError("a linear form needs one coefficient per unknown")
        lines.append(
            "if (c[1] == 1 || gdim == 0) {\n"
            f"  ch = chowExponent(A, intvec({','.join(str(int(v)) for v in c)}));\n"
            '  print("@@chow " + string(ch[1]) + " " + string(ch[2]));\n'
            "}\n")
    return "".join(lines)


def uresultant_data(system: PolySystem, forms: list[list[int]], timeout: float) -> UResultantData:
    """Dimension at infinity, the component at X in its tangent space, and Chow forms."""
    out = run(uresultant_script(system, forms), timeout)
    iso = out.one("iso") == "1"
    chow = []
    for line in out.tags.get("chow", []):
        n, ex = line.split()
        chow.append((int(n), int(ex)))
    gens = tuple(g.strip() for g in out.one("gens").split(",")) if iso and out.tags.get("gens") and out.one("gens") else ()
    return UResultantData(int(out.one("gdim")), int(out.one("infdim")), iso,
                          int(out.one("e")) if iso else -1, int(out.one("r")) if iso else -1,
                          int(out.one("k")) if iso else -1, gens, out.one("chowof"),
                          tuple(chow), out.seconds, singular_version(out))


@dataclass(frozen=True)
class ConeData:
    """One kinematic cone K^k from ``flexion_linkage.lib``: generators of its ideal over C,
    its prime components (complex dimension, generators), the real radical's dimension per
    component and for the whole cone, and whether its real points equal those of K^(k-1)."""

    order: int
    generators: tuple[str, ...]
    complex_dimension: int
    real_dimension: int
    components: tuple[tuple[int, int, bool, tuple[str, ...]], ...]  # (complex dim, real dim, linear, gens)
    same_as_previous: bool
    real_linear: bool = False


def _gens(text: str) -> tuple[str, ...]:
    return tuple(g for g in (s.strip() for s in text.split(",")) if g and g != "0")


def linkage_head_lines(ring: str, variables: str, screws: list[list[str]], field: Field) -> list[str]:
    """Libraries, version line, the ring (over Q or Q(a)) and the list Y of joint screws."""
    lines = [f'LIB "{scripts_dir() / "flexion_linkage.lib"}";\n', 'LIB "primdec.lib";\n',
             'print("@@version " + string(system("version")));\n',
             ring_lines(ring, variables, field)]
    lines.append("list Y = " + ", ".join(f"list({','.join(s)})" for s in screws) + ";\n")
    if len(screws) == 1:
        lines.append("Y = list(Y);\n")
    return lines


def jet_variables(n: int, max_order: int) -> str:
    """The ring variables of the jets: ``d1(1..n),...,dk(1..n)``."""
    return ",".join(f"d{i}(1..{n})" for i in range(1, max_order + 1))


def loop_constraint_lines(cycles: list[list[tuple[int, int]]], k: int) -> list[str]:
    """``H = H + loopConstraints(...)`` for every cycle (joints 0-based in ``cycles``)."""
    lines = []
    for c in cycles:
        js = ",".join(str(j + 1) for j, _ in c)
        ss = ",".join(str(sg) for _, sg in c)
        lines.append(f"H = H + loopConstraints(Y, intvec({js}), intvec({ss}), {k});\n")
    return lines


def rx_ring_lines(n: int, field: Field) -> list[str]:
    """The ring Rx of the joint rates and the ring Rq of the real radicals, with the variables
    the cone loop (:func:`order_loop_lines`) uses; ends in ring R."""
    qring, _ = real_ring(n, field)
    lines = [ring_lines("Rx", f"x(1..{n})", field)]
    lines.append("ideal K1 = 0;\nlist P;\n")
    lines.append(qring + "ideal previous = 1; ideal Pq; ideal Rr;\nsetring R;\n")
    lines.append("ideal H; int i; int same; int lin; int stop = 0;\n")
    return lines


def order_loop_lines(n: int, max_order: int, bracket_extra: str, body) -> list[str]:
    """For k = 1..max_order: ``body(k)`` builds H in ring R, then the cone of order k; stops
    after the first order whose real cone is {0} (every higher cone is {0} too)."""
    lines = []
    for k in range(1, max_order + 1):
        lines.append("if (!stop) {\nsetring R;\nH = 0;\n")
        lines.extend(body(k))
        lines.append(f"ideal Kk = kinematicCone(H, {n}, {k});\n"
                     f"setring Rx;\nmap toX = R, 0, x(1..{n});\n")
        lines.append(_cone_tail(k, n, bracket_extra))
        lines.append("kill toX;\nsetring R; kill Kk;\n}\n")
    return lines


def kinematic_cones_script(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                           field: Field,
                           max_order: int) -> str:
    """Script for :func:`kinematic_cones`: K^k by eliminating every higher jet of the
    series (the definition).  ``screws`` are field elements printed by :meth:`Poly.format`
    (only the name ``a`` and rationals); joints are 0-based in ``cycles``."""
    lines = linkage_head_lines("R", f"t,{jet_variables(n, max_order)}", screws, field)
    _, extra = real_ring(n, field)
    lines += rx_ring_lines(n, field)
    lines += order_loop_lines(n, max_order, extra, lambda k: loop_constraint_lines(cycles, k))
    return "".join(lines)


def kinematic_cones(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                    field: Field, max_order: int,
                    timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones K^1..K^max_order of a linkage (``flexion_linkage.lib``): over C by
    elimination and ``minAssGTZ``, over R by ``realrad`` (linear components are real
    linear spaces and skip it); over Q(a) the real root a is singled out by
    :meth:`~pipeline.algebra.field.NumberField.root_bracket` (see :func:`real_ring`)."""
    out = run(kinematic_cones_script(n, screws, cycles, field, max_order), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def _cone_tail(k: int, n: int, extra: str) -> str:
    """Singular text of one order after its ideal ``Kk`` and the map ``toX`` to ``Rx``
    exist: std in the joint rates, prime components over the coefficient field (Q or Q(a)), real radicals, the comparison
    with the previous order (printed as ``@@cone``, ``@@comp``, ``@@compgens``, ``@@real``)."""
    return (
        "setring Rx;\n"
        "option(redSB);\n"  # reduced bases: equal components print the same generators
        "ideal C = std(toX(Kk) + K1);\n"
        f'print("@@cone {k} " + string(dim(C)) + " " + string(C));\n'
        "P = minAssGTZ(C);\n"
        "setring Rq;\n"
        "ideal CR = 1;\n"
        "setring Rx;\n"
        "for (i = 1; i <= size(P); i++) {\n"
        "  ideal Pi = std(P[i]);\n"
        "  lin = 1;\n"
        "  for (int j = 1; j <= ncols(Pi); j++) { if (deg(Pi[j]) > 1) { lin = 0; } }\n"
        "  kill j;\n"
        "  int cd = dim(Pi);\n"
        "  setring Rq;\n"
        "  Pq = imap(Rx, Pi);\n"
        # a linear space defined over the real field: its real points are dense in it
        f"  if (lin) {{ Rr = std(Pq{extra}); }} else {{ Rr = std(realrad(Pq{extra})); }}\n"
        "  CR = intersect(CR, Rr);\n"
        f'  print("@@comp {k} " + string(cd) + " " + string(dim(Rr)) + " " + string(lin));\n'
        "  kill cd;\n"
        "  setring Rx;\n"
        '  print("@@compgens " + string(Pi));\n'
        "  kill Pi;\n"
        "}\n"
        "setring Rq;\n"
        "CR = std(CR);\n"
        "same = (size(reduce(CR, std(previous))) == 0) && (size(reduce(previous, CR)) == 0);\n"
        # the real points form a linear space iff the reduced basis (x before a, s) has only
        # elements of degree <= 1 in x
        "int rlin = 1;\n"
        "intvec wx = 1:nvars(Rq);\n"
        f"for (i = {n} + 1; i <= nvars(Rq); i++) {{ wx[i] = 0; }}\n"
        "for (i = 1; i <= ncols(CR); i++) { if (deg(CR[i], wx) > 1) { rlin = 0; } }\n"
        f'print("@@real {k} " + string(dim(CR)) + " " + string(same) + " " + string(rlin));\n'
        "kill rlin; kill wx;\n"
        "previous = CR;\n"
        "if (dim(CR) <= 0) { stop = 1; }\n"
        "kill CR;\n"
        "setring Rx;\n"
        "kill C;\n")


def real_ring(n: int, field: Field,
              rates: str = "x") -> tuple[str, str]:
    """The ring over Q for realrad (``ring Rq = ...;`` text: the joint rates first, then a
    and the square roots that fix the real root a, block ordering) and the extra generators
    that fix the real root a: ``a = s1^2`` if it is the only positive root of the minimal
    polynomial, ``a = -s1^2`` the only negative one, else ``lo + s1^2 = a = hi - s2^2`` for
    rationals lo < a < hi isolating it (:meth:`~pipeline.algebra.field.NumberField.root_bracket`)."""
    extra, more = "", []
    if not field.is_rational:
        minpoly, bracket = field.minpoly_text(), field.root_bracket()
        if bracket[0] == "+":
            extra, more = f" + ideal({minpoly}, a - s1^2)", ["a", "s1"]
        elif bracket[0] == "-":
            extra, more = f" + ideal({minpoly}, a + s1^2)", ["a", "s1"]
        else:
            lo, hi = bracket
            extra = f" + ideal({minpoly}, a - ({lo}) - s1^2, ({hi}) - a - s2^2)"
            more = ["a", "s1", "s2"]
    variables = ",".join([f"{rates}(1..{n})"] + more)
    order = f"(dp({n}),dp({len(more)}))" if more else "dp"
    return f"ring Rq = 0,({variables}),{order};\n", extra


def _jet_condition_lines(n: int, max_order: int, lin: dict[str, Any], delta: int) -> list[str]:
    """The conditions ``cond[i]`` (i = 2..max_order) on the free first-order parameters p, the
    jets d_i solved by linear algebra with the constant Jacobian, and a consistency check per
    order (see :func:`reduced_cones_script`)."""
    lines = []
    subst_e = ", ".join(f"e({j + 1}), 0" for j in range(n))
    for i in range(2, max_order + 1):
        lines.append(f"c = jetCoefficient(Y, cyc, D, {i}, {n});\n"
                     f"Q = subst(c, {subst_e});\n"
                     "ideal ci;\n")
        for r, w in enumerate(lin["W"]):
            terms = [f"({w[k]})*Q[{k + 1},1]" for k in range(len(w)) if w[k] != "0"]
            lines.append(f"ci[{r + 1}] = {' + '.join(terms) if terms else '0'};\n")
        lines.append(f"cond[{i}] = ci;\nkill ci;\n")
        if i < max_order:
            # the t^i coefficient is J12 d_i / i! + Q: d_i = y_p + N u_i with
            # y_p[C] = -i! Minv Q[R] (exact when the conditions hold)
            for j in range(n):
                parts = []
                if j in lin["C"]:
                    k = lin["C"].index(j)
                    parts += [f"-{factorial(i)}*({lin['Minv'][k][l]})*Q[{r + 1},1]"
                              for l, r in enumerate(lin["R"]) if lin["Minv"][k][l] != "0"]
                base = (i - 2) * delta
                parts += [f"({lin['N'][j][m]})*u({base + m + 1})" for m in range(delta)]
                lines.append(f"D[{j + 1},{i}] = {' + '.join(parts) if parts else '0'};\n")
            # consistency check: with d_i put in for the open jet, H^(i) vanishes modulo the
            # conditions of orders 2..i
            lines.append(f"matrix ck = jetCoefficient(Y, cyc, D, {i}, {n});\n"
                         f"ck = subst(ck, {', '.join(f'e({j + 1}), D[{j + 1},{i}]' for j in range(n))});\n"
                         "ideal allc = " + " + ".join(f"cond[{t}]" for t in range(2, i + 1)) + ";\n"
                         f'print("@@check {i} " + string(size(reduce(ideal(ck), std(allc))) == 0));\n'
                         "kill ck; kill allc;\n")
    return lines


def reduced_cones_script(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                         field: Field, max_order: int,
                         lin: dict[str, Any]) -> str:
    """Script for :func:`reduced_cones`: the jets are eliminated by linear algebra with the
    constant Jacobian (``lin``: texts of its kernel ``N``, left kernel ``W``, pivot rows and
    columns and the pivot-block inverse ``Minv``, the inverse ``L`` of the pivot rows ``RN``
    of N, and the first-order equations ``K1``)."""
    delta = len(lin["N"][0]) if lin["N"] else 0
    nu = max(1, delta * max(0, max_order - 2))
    lines = linkage_head_lines("S", f"t,e(1..{n}),p(1..{max(delta, 1)}),u(1..{nu})", screws, field)
    cyc = ", ".join(f"list(intvec({','.join(str(j + 1) for j, _ in c)}), "
                    f"intvec({','.join(str(s) for _, s in c)}))" for c in cycles)
    lines.append(f"list cyc = {cyc};\n")
    if len(cycles) == 1:
        lines.append("cyc = list(cyc);\n")
    lines.append(f"matrix D[{n}][{max_order}];\n")
    for j in range(n):
        terms = [f"({lin['N'][j][m]})*p({m + 1})" for m in range(delta)]
        lines.append(f"D[{j + 1},1] = {' + '.join(terms) if terms else '0'};\n")
    lines.append("list cond;\nmatrix c; matrix Q; int i; int same; int lin; int stop = 0;\n")
    lines += _jet_condition_lines(n, max_order, lin, delta)
    qring, extra = real_ring(n, field)
    pimg = []
    for m in range(delta):
        terms = [f"({lin['L'][m][l]})*x({lin['RN'][l] + 1})" for l in range(delta) if lin["L"][m][l] != "0"]
        pimg.append(" + ".join(terms) if terms else "0")
    lines.append(ring_lines("Rx", f"x(1..{n})", field))
    lines.append(f"ideal K1 = {', '.join(lin['K1']) if lin['K1'] else '0'};\nlist P;\n")
    lines.append(qring + "ideal previous = 1; ideal Pq; ideal Rr;\n")
    lines.append("setring S;\n")
    images = ", ".join(["0"] * (1 + n) + pimg)
    for k in range(1, max_order + 1):
        lines.append("if (!stop) {\nsetring S;\n")
        if k == 1:
            lines.append("ideal Kk = 0;\n")
        else:
            lines.append("ideal Kk = " + " + ".join(f"cond[{i}]" for i in range(2, k + 1)) + ";\n")
            if k > 2 and delta > 0:
                elim = "*".join(f"u({v})" for v in range(1, delta * (k - 2) + 1))
                lines.append(f"Kk = eliminate(Kk, {elim});\n")
        lines.append(f"setring Rx;\nmap toX = S, {images};\n")
        lines.append(_cone_tail(k, n, extra))
        lines.append("kill toX;\nsetring S; kill Kk;\n}\n")
    return "".join(lines)


def reduced_cones(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                  field: Field, max_order: int,
                  lin: dict[str, Any], timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones K^1..K^max_order with the jets solved for by linear algebra (see
    :func:`reduced_cones_script`); same output as :func:`kinematic_cones`."""
    out = run(reduced_cones_script(n, screws, cycles, field, max_order, lin), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def parse_cones(out: CasOutput) -> list[ConeData]:
    cones, comps = [], {}
    it = iter(out.tags.get("compgens", []))
    for line in out.tags.get("comp", []):
        k, cd, rd, lin = line.split()
        comps.setdefault(int(k), []).append((int(cd), int(rd), lin == "1", _gens(next(it))))
    for line in out.tags.get("check", []):
        order, ok = line.split()
        if ok != "1":
            raise CasScriptError(NAME, f"internal check failed: the jet of order {order} does not "
                                       "solve the constraints of that order", out.stdout)
    reals = {int(l.split()[0]): l.split()[1:] for l in out.tags.get("real", [])}
    for line in out.tags.get("cone", []):
        k, d, *rest = line.split(" ", 2)
        k = int(k)
        rd, same, rlin = reals[k]
        cones.append(ConeData(k, _gens(rest[0] if rest else ""), int(d), int(rd),
                              tuple(comps.get(k, [])), same == "1", rlin == "1"))
    return cones


def intersection_dimensions(n: int, field: Field,
                            components: list[tuple[list[str], bool]], forms: list[str],
                            timeout: float) -> tuple[list[int], float]:
    """Real dimension of each cone component (generators in x1..xn, linear or not) cut by
    the linear forms ``forms`` (texts in x1..xn; only generated names, rationals and a)."""
    qring, extra = real_ring(n, field)
    px = lambda g: re.sub(r"x(\d+)", r"x(\1)", g)  # noqa: E731 - our own x1.. names
    lines = ['LIB "realrad.lib";\n', ring_lines("Rx", f"x(1..{n})", field)]
    lines.append(f"ideal F = {', '.join(px(f) for f in forms) if forms else '0'};\n")
    lines.append(qring + "ideal Fq = imap(Rx, F);\n")
    for gens, linear in components:
        body = ", ".join(px(g) for g in gens) if gens else "0"
        lines.append("setring Rx;\n"
                     f"ideal G = {body};\n"
                     "setring Rq;\n"
                     "ideal Gq = imap(Rx, G) + Fq;\n"
                     + (f"Gq = std(Gq{extra});\n" if linear else f"Gq = std(realrad(Gq{extra}));\n")
                     + 'print("@@dim " + string(dim(Gq)));\n'
                     "kill Gq; setring Rx; kill G;\n")
    out = run("".join(lines), timeout)
    return [int(d) for d in out.tags.get("dim", [])], out.seconds
