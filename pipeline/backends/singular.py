"""Singular back-end: scripts that call ``m2scripts/flexion.lib``.

Only :class:`~pipeline.systems.polysystem.PolySystem` objects come in; the script text is made of
generated names (``a``, ``z1``...) and rationals printed by :meth:`Poly.format`.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly
from pipeline.backends.runner import (
    CasOutput,
    CasScriptError,
    reads_cas_output,
    run_script,
    scripts_dir,
)
from pipeline.backends.transcript import taped
from pipeline.systems.polysystem import PolySystem

NAME = "Singular"
ERROR_MARKER = "   ? "
ARGV = ["Singular", "-q", "--no-warn", "-t"]
_keep = {"running": os.environ.get("FLEXION_SINGULAR_SESSION") == "1"}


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
    q = system.over_q()
    return (f"ring R = 0,({','.join(q.names)}),dp;\n"
            f"ideal I = {ideal_text(q.equations)};\n"
            f"ideal mX = {ideal_text(q.maximal_ideal)};\n"
            f"ideal ev = {ideal_text(q.point)};\n")


def _local_ring(system: PolySystem) -> str:
    """Ring over Q or over (0,a) with minpoly; global order (localGerm switches to ds)."""
    ring = ring_lines("R", ",".join(system.unknown_names()), system.field)
    return (ring + f"ideal I = {ideal_text(system.equation_texts())};\n"
            f"ideal pt = {ideal_text(system.point_texts())};\n")


def ideal_text(gens: list[str]) -> str:
    """Generators in CAS syntax as the body of ``ideal I = ...;`` ("0" for none)."""
    return ",\n  ".join(gens) if gens else "0"


def keep_running(enabled: bool = True) -> None:
    """From now on, run this process's Singular scripts one after another in one kept
    Singular process per thread (:mod:`pipeline.backends.singular_session`) instead of a
    fresh process each: what a batch worker does.  Also set by
    ``FLEXION_SINGULAR_SESSION=1``."""
    _keep["running"] = enabled


def run(script: str, timeout: float) -> CasOutput:
    """Run a Singular script (the sentinel and ``quit;`` are appended) with a time limit, in
    a fresh process or in the kept one (:func:`keep_running`)."""
    if _keep["running"]:  # imported here: a one-off command never needs it
        from pipeline.backends.singular_session import fits_in_a_procedure, kept_session

        if fits_in_a_procedure(script):
            return kept_session(NAME, ARGV, ERROR_MARKER).run(script, timeout)
    return run_script(NAME, ARGV, script + 'print("@@done");\nquit;\n', ".sing", timeout,
                      ERROR_MARKER)


def local_germ_script(system: PolySystem) -> str:
    return (_header("flexion_local.lib") + _local_ring(system) +
            "list answer = localGerm(I, pt);\n"
            'print("@@dim " + string(answer[1]));\n'
            'print("@@vdim " + string(answer[2]));\n')


@reads_cas_output(NAME)
def local_germ(system: PolySystem, timeout: float) -> LocalGerm:
    """Local dimension and multiplicity at X by a local standard basis (``localGerm``)."""
    out = run(local_germ_script(system), timeout)
    d, mu = out.integer("dim"), out.integer("vdim")
    return LocalGerm(d, mu if d == 0 else None, out.seconds, singular_version(out))


@reads_cas_output(NAME)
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


@reads_cas_output(NAME)
def global_multiplicity(system: PolySystem, timeout: float) -> GlobalAnswer:
    """The 3-step algorithm of seed 001 (``globalMultiplicity`` in flexion.lib)."""
    out = run(global_multiplicity_script(system), timeout)
    iso = out.one("isolated") == "1"
    mult = out.integer("mult")
    return GlobalAnswer(out.one("route"), out.integer("gdim"), iso, mult if iso else None,
                        out.integer("ncomp"), out.integer("ndeg"), out.seconds, singular_version(out))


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
    """Script for :func:`uresultant_data` (``printUResultantData`` of
    ``flexion_uresultant.lib``); ``forms`` (at least one) are the integer coefficient vectors
    of the linear forms l for the Chow form."""
    m = system.m
    if not forms or any(len(c) != m for c in forms):
        raise ValueError("the U-resultant needs linear forms with one coefficient per unknown")
    rows = ", ".join(str(int(v)) for c in forms for v in c)
    return "".join([_header("flexion_uresultant.lib"), _local_ring(system),
                    f"intmat forms[{len(forms)}][{m}] = {rows};\n",
                    "printUResultantData(I, pt, forms);\n"])


@reads_cas_output(NAME)
def uresultant_data(system: PolySystem, forms: list[list[int]], timeout: float) -> UResultantData:
    """Dimension at infinity, the component at X in its tangent space, and Chow forms."""
    out = run(uresultant_script(system, forms), timeout)
    iso = out.one("iso") == "1"
    chow = []
    for line in out.tags.get("chow", []):
        n, ex = line.split()
        chow.append((int(n), int(ex)))
    gens = tuple(g.strip() for g in out.one("gens").split(",")) if iso and out.tags.get("gens") and out.one("gens") else ()
    return UResultantData(out.integer("gdim"), out.integer("infdim"), iso,
                          out.integer("e") if iso else -1, out.integer("r") if iso else -1,
                          out.integer("k") if iso else -1, gens, out.one("chowof"),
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


def linkage_head_lines(ring: str, variables: str, screws: list[list[str]], field: Field,
                       cycles: list[list[tuple[int, int]]] | None = None,
                       ordering: str = "dp", parameters: int = 0) -> list[str]:
    """Libraries, version line, the ring (:func:`ring_lines`), the list Y of joint screws
    and, given ``cycles`` (joints 0-based), the list ``cyc`` of the fundamental cycles as
    ``list(intvec joints, intvec signs)`` (1-based, for ``allLoopConstraints``)."""
    lines = [library_line("flexion_linkage.lib"), 'LIB "primdec.lib";\n',
             'print("@@version " + string(system("version")));\n',
             ring_lines(ring, variables, field, ordering, parameters),
             "list Y = list(" + ", ".join(f"list({','.join(s)})" for s in screws) + ");\n"]
    if cycles is not None:
        lines.append(f"list cyc = list({', '.join(_cycle_text(c) for c in cycles)});\n")
    return lines


def _cycle_text(cycle: list[tuple[int, int]]) -> str:
    return (f"list(intvec({','.join(str(j + 1) for j, _ in cycle)}), "
            f"intvec({','.join(str(s) for _, s in cycle)}))")


def intvec_text(values: list[int]) -> str:
    return f"intvec({','.join(str(v) for v in values)})"


def jet_variables(n: int, max_order: int) -> str:
    """The ring variables of the jets: ``d1(1..n),...,dk(1..n)``."""
    return ",".join(f"d{i}(1..{n})" for i in range(1, max_order + 1))


def real_ring(n: int, field: Field, rates: str = "x") -> str:
    """``ring Rq = ...;`` over Q for realrad (the rates first, then a and the square roots
    that fix the real root a, block ordering) and ``ideal fixA``: the equations that fix the
    real root a: ``a = s1^2`` if it is the only positive root of the minimal polynomial,
    ``a = -s1^2`` the only negative one, else ``lo + s1^2 = a = hi - s2^2`` for rationals
    lo < a < hi isolating it (:meth:`~pipeline.algebra.field.NumberField.root_bracket`);
    ``fixA = 0`` over Q."""
    fix, more = "0", []
    if not field.is_rational:
        minpoly, bracket = field.minpoly_text(), field.root_bracket()
        if bracket[0] in "+-":
            fix, more = f"{minpoly}, a {'-' if bracket[0] == '+' else '+'} s1^2", ["a", "s1"]
        else:
            lo, hi = bracket
            fix, more = f"{minpoly}, a - ({lo}) - s1^2, ({hi}) - a - s2^2", ["a", "s1", "s2"]
    variables = ",".join([f"{rates}(1..{n})"] + more)
    order = f"(dp({n}),dp({len(more)}))" if more else "dp"
    return f"ring Rq = 0,({variables}),{order};\nideal fixA = {fix};\n"


def cone_loop_lines(n: int, field: Field, max_order: int, jets: str, cone_of_order_k: str,
                    images: str | None = None, first_order: list[str] | None = None) -> list[str]:
    """The ring Rx of the joint rates (with the first-order equations ``K1``, texts in
    ``x(1..n)``; none by default, and the images ``toRates`` of the ring ``jets`` there: by
    default t -> 0, d1(j) -> x(j), higher jets -> 0), the real ring Rq with ``fixA``, the
    procedure ``coneOfOrder(k)`` returning the expression ``cone_of_order_k`` (an ideal of
    the ring ``jets``, written with the loop variable k and the script's data), and the call
    of ``printConeOrders`` (``flexion_linkage.lib``), which loops over the orders."""
    k1 = ", ".join(first_order) if first_order else "0"
    return [ring_lines("Rx", f"x(1..{n})", field), f"ideal K1 = {k1};\n",
            f"ideal toRates = {images or f'0, x(1..{n})'};\n", real_ring(n, field),
            f"proc coneOfOrder(int k) {{ return({cone_of_order_k}); }}\n",
            f"printConeOrders({jets}, Rx, Rq, coneOfOrder, {max_order}, {n});\n"]


def kinematic_cones_script(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                           field: Field, max_order: int) -> str:
    """Script for :func:`kinematic_cones`: K^k by eliminating every higher jet of the
    series (the definition).  ``screws`` are field elements printed by :meth:`Poly.format`
    (only the name ``a`` and rationals); joints are 0-based in ``cycles``."""
    lines = linkage_head_lines("R", f"t,{jet_variables(n, max_order)}", screws, field, cycles)
    lines += cone_loop_lines(n, field, max_order, "R",
                             f"kinematicCone(allLoopConstraints(Y, cyc, k), {n}, k)")
    return "".join(lines)


@taped("singular.kinematic_cones")
@reads_cas_output(NAME)
def kinematic_cones(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                    field: Field, max_order: int,
                    timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones K^1..K^max_order of a linkage (``flexion_linkage.lib``): over C by
    elimination and ``minAssGTZ``, over R by ``realrad`` (linear components are real
    linear spaces and skip it); over Q(a) the real root a is singled out by
    :meth:`~pipeline.algebra.field.NumberField.root_bracket` (see :func:`real_ring`)."""
    out = run(kinematic_cones_script(n, screws, cycles, field, max_order), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


@dataclass(frozen=True)
class ConstantJacobian:
    """The linear term ``J12`` of the loop products at q = 0 (12 rows per cycle, one column
    per joint; entries field elements) with its exact linear algebra
    (:func:`pipeline.algebra.linalg.echelon`): the kernel ``N`` (n x delta, columns a
    basis), a basis ``W`` of the left kernel (rows), the pivot rows and columns of an
    invertible block and its inverse ``Minv``, and for ``N`` its own pivot rows ``RN`` and
    block inverse ``L`` (so that ``p = L x[RN]`` recovers the parameters of ``x = N p``)."""

    rows: list[list[Poly]]
    kernel: list[list[Poly]]
    left_kernel: list[list[Poly]]
    pivot_rows: list[int]
    pivot_cols: list[int]
    block_inverse: list[list[Poly]]
    kernel_pivot_rows: list[int]
    kernel_block_inverse: list[list[Poly]]

    @property
    def delta(self) -> int:
        return len(self.kernel[0]) if self.kernel else 0


def _matrix(name: str, entries: list[list[Poly]], nrows: int, ncols: int) -> str:
    """``matrix name[r][c] = ...;`` of field elements (at least 1 x 1: an empty matrix is a
    zero one, which the procedures treat alike)."""
    r, c = max(1, nrows), max(1, ncols)
    text = ", ".join(entries[i][j].format(["a"]) if i < len(entries) and j < len(entries[i])
                     else "0" for i in range(r) for j in range(c))
    return f"matrix {name}[{r}][{c}] = {text};\n"


def reduced_cones_script(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                         field: Field, max_order: int, jac: ConstantJacobian) -> str:
    """Script for :func:`reduced_cones`: the jets are solved for by linear algebra with the
    constant Jacobian (``reducedJets``), the cone of order k is ``reducedCone``."""
    delta, rk = jac.delta, len(jac.pivot_rows)
    nu = max(1, delta * max(0, max_order - 2))
    ufirst = 2 + n + max(delta, 1)  # the index of u(1) among t, e(1..n), p(..), u(..)
    lines = linkage_head_lines("S", f"t,e(1..{n}),p(1..{max(delta, 1)}),u(1..{nu})",
                               screws, field, cycles)
    lines += [_matrix("N", jac.kernel, n, delta),
              _matrix("W", jac.left_kernel, len(jac.left_kernel), len(jac.rows)),
              _matrix("Minv", jac.block_inverse, rk, rk),
              f"matrix D[{n}][{max_order}];\n",
              f"matrix P[{max(delta, 1)}][1] = p(1..{max(delta, 1)});\n",
              "matrix NP = N * P;\n",  # the first-order jet x = N p
              f"int j; for (j = 1; j <= {n}; j++) {{ D[j, 1] = NP[j, 1]; }}\n",
              f"list jr = reducedJets(Y, cyc, D, {max_order}, W, Minv, "
              f"{intvec_text([r + 1 for r in jac.pivot_rows] or [0])}, "
              f"{intvec_text([c + 1 for c in jac.pivot_cols] or [0])}, {rk}, N, {delta}, {ufirst});\n",
              'print("@@checks " + string(jr[3]));\n']
    pimg = []
    for m in range(delta):
        terms = [f"({jac.kernel_block_inverse[m][l].format(['a'])})*x({jac.kernel_pivot_rows[l] + 1})"
                 for l in range(delta) if not jac.kernel_block_inverse[m][l].is_zero()]
        pimg.append(" + ".join(terms) if terms else "0")
    first_order = []
    for r in jac.pivot_rows:
        terms = [f"({jac.rows[r][j].format(['a'])})*x({j + 1})" for j in range(n)
                 if not jac.rows[r][j].is_zero()]
        first_order.append(" + ".join(terms))
    lines += cone_loop_lines(n, field, max_order, "S",
                             f"reducedCone(jr[1], k, {delta}, {ufirst})",
                             ", ".join(["0"] * (1 + n) + pimg), first_order)
    return "".join(lines)


@taped("singular.reduced_cones")
@reads_cas_output(NAME)
def reduced_cones(n: int, screws: list[list[str]], cycles: list[list[tuple[int, int]]],
                  field: Field, max_order: int, jac: ConstantJacobian,
                  timeout: float) -> tuple[list[ConeData], float, str]:
    """The cones K^1..K^max_order with the jets solved for by linear algebra (see
    :func:`reduced_cones_script`); same output as :func:`kinematic_cones`."""
    out = run(reduced_cones_script(n, screws, cycles, field, max_order, jac), timeout)
    return parse_cones(out), out.seconds, singular_version(out)


def parse_cones(out: CasOutput) -> list[ConeData]:
    cones, comps = [], {}
    it = iter(out.tags.get("compgens", []))
    for line in out.tags.get("comp", []):
        k, cd, rd, lin = line.split()
        comps.setdefault(int(k), []).append((int(cd), int(rd), lin == "1", _gens(next(it))))
    for line in out.tags.get("checks", []):  # reducedJets' checks[i], from i = 2 on
        failed = [i + 1 for i, ok in enumerate(line.split(",")) if i >= 1 and ok.strip() != "1"]
        if failed:
            raise CasScriptError(NAME, f"internal check failed: the jet of order {failed[0]} does "
                                       "not solve the constraints of that order", out.stdout)
    reals = {int(l.split()[0]): l.split()[1:] for l in out.tags.get("real", [])}
    for line in out.tags.get("cone", []):
        k, d, *rest = line.split(" ", 2)
        k = int(k)
        rd, same, rlin = reals[k]
        cones.append(ConeData(k, _gens(rest[0] if rest else ""), int(d), int(rd),
                              tuple(comps.get(k, [])), same == "1", rlin == "1"))
    return cones


@taped("singular.intersection_dimensions")
@reads_cas_output(NAME)
def intersection_dimensions(n: int, field: Field,
                            components: list[tuple[list[str], bool]], forms: list[str],
                            timeout: float) -> tuple[list[int], float]:
    """Real dimension of each cone component (generators in x1..xn, linear or not) cut by
    the linear forms ``forms`` (texts in x1..xn; only generated names, rationals and a):
    ``realDimensionsCut`` of flexion_linkage.lib."""
    px = lambda g: re.sub(r"x(\d+)", r"x(\1)", g)  # noqa: E731 - our own x1.. names
    comps = ", ".join(f"list(ideal({', '.join(px(g) for g in gens) or '0'}), {int(linear)})"
                      for gens, linear in components)
    lines = [library_line("flexion_linkage.lib"), ring_lines("Rx", f"x(1..{n})", field),
             f"ideal F = {', '.join(px(f) for f in forms) if forms else '0'};\n",
             f"list G = list({comps});\n",
             real_ring(n, field),
             "intvec dims = realDimensionsCut(imap(Rx, G), imap(Rx, F), fixA);\n",
             f"for (int i = 1; i <= {len(components)}; i++) "
             '{ print("@@dim " + string(dims[i])); }\n']
    out = run("".join(lines), timeout)
    return [int(d) for d in out.tags.get("dim", [])], out.seconds
