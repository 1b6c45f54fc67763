"""Local kinematic analysis of a linkage at q = 0 (seed 000): the cones K^1 ⊃ K^2 ⊃ ...,
δ_diff, δ_loc, shakiness and what can be said about singularities.

Definitions (seed 000; ``docs/background.md``, "Linkages"):

- ``K^k = {x | exists y, z, ...: H^(1) = ... = H^(k) = 0}``, the joint rates of curves that
  satisfy the loop constraints to order k (L1556); computed exactly by elimination of the
  higher jets in Singular (``m2scripts/flexion_linkage.lib``).  Joint rates are real: the real
  points of each cone come from the real radical (``realrad``), and the real dimension is what
  decides; the complex dimension is shown beside it (a definite quadratic form has complex
  zeros but only the real point 0, as in the seed's pathological spherical 4-bar).
- ``kappa``: the first order with ``K^kappa = {0}`` (then ``C^K_q V = {0}``, proven), or else
  the first order from which the computed cones stay the same up to ``--order``; the seed takes
  such a repetition as ``C^K_q V`` (L1607), but a repetition proves nothing (the seed's shaky
  Assur linkage has ``K^1 = K^2 = K^3`` and ``K^4 = {0}``), so the statements that depend on it
  are given separately (``if_stable``).  ``delta_loc = dim C^K_q V`` (real).  The real
  dimensions are exact up to order 3 (the free jets enter linearly) and upper bounds from
  order 4 on.
- ``delta_diff = n - rank J(0)`` (L1142); shaky of order ``kappa - 1`` when ``kappa > 1``
  (L1742).
- q is a c-space singularity when ``C^K_q V`` is not a linear space (``T_0 V = span C_q V !=
  C_q V``, L1615); a c-space singularity is a kinematic singularity (L422).  At a regular
  point: not a kinematic singularity when ``delta_diff = delta_loc`` (then rank J is constant
  nearby); otherwise the rank strata decide (:mod:`pipeline.kinematics.strata`).
  Underconstrained: ``delta_diff != delta_loc`` at a regular point (L1684).
- ``delta_loc`` is ``dim C^K_q V`` as the seed computes it in its examples; it is a lower
  bound of ``dim_q V`` (L1586).  When ``K^1`` or ``K^2`` is {0} over R, q is an isolated
  point of V, proven by the second-order argument (:func:`_isolated_by_second_order`; the
  seed's spherical 4-bar).  When only a later cone is {0}, q may be isolated or a cusp of a
  curve (the seed's double Watt, L1936), and the singularity statements are "not decided".
"""

from __future__ import annotations


from pipeline.algebra.linalg import echelon
from pipeline.algebra.poly import Poly
from pipeline.backends import singular
from pipeline.backends.runner import CasError
from pipeline.backends.transcript import clock
from pipeline.kinematics import DEFAULT_MAX_ORDER
from pipeline.kinematics.results import Cone, ConeComponent, LinkageResult, Verdict, cones_from_data
from pipeline.linkages.model import Linkage
from pipeline.linkages.screws import fundamental_cycles, jacobian_at_zero, mobility_counts, rank


def hat_entries(y: tuple[Poly, ...]) -> list[Poly]:
    """The 12 entries of the 3x4 top block of the se(3) matrix of the screw y, row by row
    (as ``screwMatrix`` in flexion_linkage.lib)."""
    w1, w2, w3, v1, v2, v3 = y
    z = Poly(1)
    return [z, -w3, w2, v1, w3, z, -w1, v2, -w2, w1, z, v3]


def constant_jacobian(lk: Linkage, cycles) -> singular.ConstantJacobian:
    """The linear term ``J12`` of the loop products (one 12-row block per cycle, rows as
    :func:`hat_entries`) with its kernel, left kernel and pivots, for ``reduced_cones``."""
    rows = []
    for cycle in cycles:
        sign = {j: s for j, s in cycle}
        cols = [[e.scale(sign[j]) for e in hat_entries(lk.screws[j])] if j in sign
                else [Poly(1)] * 12 for j in range(lk.n)]
        rows += [[cols[j][r] for j in range(lk.n)] for r in range(12)]
    ech = echelon(rows, lk.field)
    n_mat = [[v[j] for v in ech.kernel] for j in range(lk.n)] if ech.kernel else []
    en = echelon(n_mat, lk.field) if ech.kernel else None
    return singular.ConstantJacobian(
        rows, n_mat, ech.left_kernel, ech.pivot_rows, ech.pivot_cols, ech.block_inverse,
        en.pivot_rows if en else [], en.block_inverse if en else [])


def linkage_analysis(lk: Linkage, max_order: int = DEFAULT_MAX_ORDER,
                     timeout: float = 120.0, method: str = "reduced") -> LinkageResult:
    """The local kinematic analysis of ``lk`` at q = 0 (see the module docstring).

    ``method``: ``reduced`` (default) solves for the higher jets by linear algebra with the
    constant Jacobian and eliminates only the free parameters; ``direct`` eliminates all
    higher jets of the series (the definition itself; slow beyond a few joints).  Both give
    the same cones; the tests compare them."""
    start = clock()
    cycles = fundamental_cycles(lk)
    rows = jacobian_at_zero(lk, cycles)
    r = rank(rows, lk)
    res = LinkageResult(lk.file, lk.name, lk.field_text(), lk.n,
                        [[("" if s > 0 else "-") + lk.joint_names[j] for j, s in c] for c in cycles],
                        r, lk.n - r, mobility_counts(lk))
    res.unknowns = list(lk.joint_names)
    res.constraint_singularity = r < min(6 * len(cycles), lk.n)
    res.parameters = list(lk.parameters)
    if not cycles:
        # a serial chain: V is the whole joint space, C^K V = R^n, J has no rows
        res.kappa, res.kappa_proven, res.delta_loc, res.shaky_order = 1, True, lk.n, 0
        serial = Verdict.decided(False, "serial chain: V is the whole joint space")
        res.c_space_singularity = res.kinematic_singularity = res.underconstrained = serial
        res.overconstrained = res.rank_deficient = Verdict.decided(False, "no constraints at all")
        res.cones = [Cone(1, [], lk.n, lk.n, [ConeComponent([], lk.n, lk.n, "linear over the reals")])]
        res.evidence.append("serial chain (no closed loop): V is the whole joint space")
        if lk.parameters:
            _serial_io_by_rank(res, lk)
        else:
            _input_output(res, lk, timeout)
        res.seconds = clock() - start
        return res
    if lk.parameters:
        _parametric(res, lk, cycles, max_order, timeout)
        res.seconds = clock() - start
        return res
    screws = [[c.format(["a"]) for c in y] for y in lk.screws]
    try:
        if method == "direct":
            data, secs, version = singular.kinematic_cones(
                lk.n, screws, cycles, lk.field, max_order, timeout)
        else:
            data, secs, version = singular.reduced_cones(
                lk.n, screws, cycles, lk.field, max_order,
                constant_jacobian(lk, cycles), timeout)
    except CasError as e:
        return res.stopped(e, clock() - start)
    res.backend = version
    res.cones = cones_from_data(data, res.evidence)
    decide_cone_verdicts(res, data, max_order)
    if res.kappa is not None:
        _input_output(res, lk, max(1.0, timeout - (clock() - start)))
        _strata(res, lk, cycles, max_order, max(1.0, timeout - (clock() - start)))
    res.seconds = clock() - start
    return res


def _parametric(res: LinkageResult, lk: Linkage, cycles, max_order: int, timeout: float) -> None:
    """The cones over Q(p1..pm) for generic parameter values
    (:mod:`pipeline.backends.singular_params`); orders finished before a time-out are kept.
    The rank strata and input/output singularities are not computed with parameters."""
    from pipeline.backends.singular_params import parametric_cones

    screws = [[c.format(lk.cas_names()) for c in y] for y in lk.screws]
    try:
        data, res.backend, why = parametric_cones(lk.n, len(lk.parameters), screws, cycles,
                                                  lk.field, max_order, timeout)
    except CasError as e:
        res.status, res.message = e.kind, str(e)
        return
    res.evidence.append(f"symbolic parameters {', '.join(lk.parameters)}: the cones hold for "
                        "generic values (computed over the field of rational functions)")
    res.cones = cones_from_data(data, res.evidence, lk=lk)
    if not data:
        res.status, res.message = "timeout", why
        return
    decide_cone_verdicts(res, data, len(data) if why else max_order)
    if why:
        res.evidence.append(why)
        if res.status != "ok":
            res.status, res.message = "timeout", f"{why}; the cones up to K^{len(data)} are shown"
    res.evidence.append("rank strata and input/output singularities: not computed with symbolic "
                        "parameters")


def _strata(res: LinkageResult, lk: Linkage, cycles, max_order: int, timeout: float) -> None:
    """The rank strata L_s, s = rank J(0) + 1 .. the largest possible rank, each by
    :func:`pipeline.backends.singular_strata.stratum_cones`, and what they say about the
    kinematic singularity (:mod:`pipeline.kinematics.strata`)."""
    from pipeline.backends.singular_strata import stratum_cones
    from pipeline.kinematics.strata import collect_strata
    from pipeline.linkages.screws import motion_rows

    rows = [motion_rows(lk, c) for c in cycles]
    max_rank = min(sum(len(r) for r in rows), lk.n)
    screws = [[c.format(["a"]) for c in y] for y in lk.screws]

    def compute(s: int, limit: float) -> list:
        return stratum_cones(lk.n, screws, cycles, rows, lk.field, max_order, s, limit)[0]

    collect_strata(res, max_rank, compute, timeout)
    apply_stratification(res, max_rank, 6 * len(cycles))


def apply_stratification(res: LinkageResult, max_rank: int, rows: int) -> None:
    """Merge the strata's verdicts into ``res`` (:mod:`pipeline.kinematics.strata`): the
    kinematic singularity where the cone criteria left it open (a contradiction is shown, not
    resolved), and whether the linkage is overconstrained / rank deficient on V near q.
    At the largest possible rank, the constant rank theorem settles everything."""
    from pipeline.kinematics.strata import redundancy_verdict, stratification_verdict

    cone = res.cones[res.kappa - 1] if res.kappa else None
    strata = stratification_verdict(res.rank_j, max_rank, cone, res.rank_strata)
    res.evidence.append("rank stratification: " + strata.reason)
    if strata.proven:
        _regular_by_rank(res)
    elif res.if_stable is not None:
        current = res.if_stable.get("kinematic_singularity")
        if current is None or current.value is None:
            if strata.value is not None:
                res.if_stable["kinematic_singularity"] = strata.assumed()
        elif strata.value is not None and current.value != strata.value:
            res.if_stable["kinematic_singularity"] = Verdict.undecided(res.disagree(
                f"kinematic_singularity: cone criteria {current.value}, rank strata {strata.value}"))
    if res.isolated:
        isolated_redundancy(res, max_rank, rows)
        return
    over, deficient = redundancy_verdict(res.rank_j, max_rank, rows, cone, res.rank_strata)
    for key, v in (("overconstrained", over), ("rank_deficient", deficient)):
        res.evidence.append(f"{key.replace('_', ' ')}: {v.reason}")
        if v.proven:
            setattr(res, key, v)
        else:
            setattr(res, key, Verdict.undecided("not decided: see if_stable"
                                                if res.if_stable is not None
                                                else f"not decided: {v.reason}"))
            if res.if_stable is not None:
                res.if_stable[key] = v if v.value is not None else \
                    Verdict.undecided(f"not decided: {v.reason}")


def isolated_redundancy(res: LinkageResult, max_rank: int, rows: int) -> None:
    """q is proven isolated, V = {q} near q: the rank on V is rank J(q), so V is
    overconstrained iff rank J(q) < rows and rank deficient iff rank J(q) < max_rank."""
    why = f"V = {{q}} near q, where rank J = {res.rank_j}"
    res.overconstrained = Verdict.decided(res.rank_j < rows, why)
    res.rank_deficient = Verdict.decided(res.rank_j < max_rank, why)
    res.evidence.append(f"{why}: overconstrained {res.overconstrained.value}, rank deficient "
                        f"{res.rank_deficient.value}")


def _regular_by_rank(res: LinkageResult) -> None:
    """rank J(q) is the largest possible: by the constant rank theorem V is a manifold of
    dimension n - rank near q (the constraint map is a submersion onto the motion spaces when
    the rank is the number of their dimensions, an immersion -- q isolated -- when it is n),
    so K^1 = ker J(q) = C^K V, delta_loc = delta_diff, and q is regular with constant rank.
    A cone computation that says otherwise is shown as a disagreement."""
    expected = res.joints - res.rank_j
    keys = ("c_space_singularity", "kinematic_singularity", "underconstrained")
    if res.delta_loc is not None and res.delta_loc != expected:
        line = res.disagree(f"the constant rank theorem gives a manifold of dimension "
                            f"{expected}, the cones {res.delta_loc}")
        for key in keys:
            setattr(res, key, Verdict.undecided(line))
        return
    res.evidence.append(f"constant rank theorem: V is a manifold of dimension {expected} near q")
    for key in keys:
        setattr(res, key, Verdict.decided(False, f"constant rank theorem: V is a manifold of "
                                                 f"dimension {expected} near q"))
    for key in ("input_singularity", "output_singularity"):  # decided on C^K V = K^1
        if res.if_stable and key in res.if_stable:
            setattr(res, key, res.if_stable[key].confirmed())
    res.kappa_proven, res.if_stable = True, None


def _serial_io_by_rank(res: LinkageResult, lk: Linkage) -> None:
    """Input and output singularities of a serial chain with symbolic parameters, for
    generic values: on V = R^n the output map's kernel has dimension n - rank F, F the
    matrix of the output twist (the signed screws of the joints on the path to the output
    body), so the criterion of :func:`_input_output` reads rank F < min(n, d), d the motion
    space dimension; the input map of r input joints is never singular on R^n."""
    from pipeline.algebra.linalg import generic_rank

    if lk.inputs:
        res.input_singularity = Verdict.decided(False, "the input map of joints of V = R^n")
    if lk.output is None:
        return
    cols = output_path_joints(lk)
    rows = [[lk.screws[j][r].scale(sigma) for j, sigma in cols] for r in range(6)]
    rank_f = generic_rank(rows, lk.field)
    d = res.mobility["motion_space_dimension"]
    res.output_singularity = Verdict.decided(
        rank_f < min(lk.n, d), f"generic rank of the forward-kinematics Jacobian {rank_f} "
                               f"(largest possible {min(lk.n, d)})")
    res.evidence.append(f"output body {lk.output}: the forward-kinematics Jacobian has generic "
                        f"rank {rank_f} (largest possible {min(lk.n, d)})")


def output_path_joints(lk: Linkage) -> list[tuple[int, int]]:
    """The joints (index, sign) on a shortest path of bodies from the ground to the output
    body, the sign +1 when the joint's orientation agrees with the path."""
    import networkx as nx

    g = nx.MultiGraph()
    for j, (a, b) in enumerate(lk.between):
        g.add_edge(a, b, key=j)
    ground = lk.ground or lk.between[0][0]
    path = nx.shortest_path(g, ground, lk.output)
    out = []
    for u, v in zip(path, path[1:]):
        j = min(g[u][v])  # the first joint between the two bodies
        out.append((j, 1 if lk.between[j] == (u, v) else -1))
    return out


def output_twist_forms(lk: Linkage) -> list[str]:
    """First-order twist of the output body relative to the ground along a path of joints:
    ``sum sigma_j Y_j x_j`` (6 linear forms in x1..xn, zero ones left out)."""
    terms: list[list[str]] = [[] for _ in range(6)]
    for j, sigma in output_path_joints(lk):
        for r in range(6):
            c = lk.screws[j][r].scale(sigma)
            if not c.is_zero():
                terms[r].append(f"({c.format(['a'])})*x{j + 1}")
    return [" + ".join(t) for t in terms if t]


def _input_output(res: LinkageResult, lk: Linkage, timeout: float) -> None:
    """Input and output singularities on C^K V = K^kappa (docs/commands.md, "Linkages"): the input map
    f_I (the input joint rates) or the output map f_O (the output body's twist) loses rank on
    a component L of dimension l when dim(L cut by its kernel) > max(0, l - r), r the number
    of inputs or the dimension of the motion space."""
    if not lk.inputs and lk.output is None:
        return
    cone = res.cones[res.kappa - 1]
    comps = [(c.equations, c.real_how.startswith("linear"), c.real_dimension)
             for c in cone.components if c.real_dimension > 0]
    checks = []
    if lk.inputs:
        checks.append(("input_singularity", [f"x{j + 1}" for j in lk.inputs], len(lk.inputs),
                       "input joints " + ", ".join(lk.joint_names[j] for j in lk.inputs)))
    if lk.output is not None:
        checks.append(("output_singularity", output_twist_forms(lk),
                       res.mobility["motion_space_dimension"], f"output body {lk.output}"))
    for key, forms, r, what in checks:
        if not comps:
            value = Verdict.decided(False, "C^K V = {0}: nothing moves")
        else:
            try:
                dims, _ = singular.intersection_dimensions(
                    lk.n, lk.field, [(c[0], c[1]) for c in comps], forms, timeout)
            except CasError as e:
                setattr(res, key, Verdict.undecided(f"not decided: {e}"))
                continue
            line = (f"{what}: on the components of C^K V (dimensions {[c[2] for c in comps]}) "
                    f"the kernel has dimensions {dims}")
            value = Verdict.decided(any(d > max(0, c[2] - r) for d, c in zip(dims, comps)), line)
            res.evidence.append(line)
        if res.kappa_proven:
            setattr(res, key, value)
        else:
            setattr(res, key, Verdict.undecided("not decided: see if_stable"))
            res.if_stable[key] = value.assumed()


def decide_cone_verdicts(res: LinkageResult, data: list, max_order: int) -> None:
    """kappa, delta_loc, shakiness and the singularity statements (module docstring)."""
    cones = res.cones
    zero = next((c for c in cones if c.real_dimension <= 0), None)
    if zero is not None:
        kappa, proven = zero.order, True  # every higher cone lies in {0}
    else:
        last = len(cones)
        kappa = last
        while kappa > 1 and data[kappa - 1].same_as_previous:
            kappa -= 1
        proven = False
        if kappa == last:
            res.status = "not-stabilised"
            res.message = (f"K^{last} differs from K^{last - 1}: the cones may shrink further (use "
                           f"--order to go beyond {max_order}); delta_loc <= {cones[-1].real_dimension}")
            return
    res.kappa, res.kappa_proven = kappa, proven
    cone = cones[kappa - 1]
    res.delta_loc = cone.real_dimension
    res.shaky_order = kappa - 1
    if proven:
        res.evidence.append(f"K^{kappa} = {{0}}: C^K V = {{0}}, delta_loc = 0 (every higher cone is "
                            "{0} too)")
    else:
        res.evidence.append(f"the cones are unchanged from order {kappa} to {len(cones)}: seed 000 "
                            f"takes C^K V = K^{kappa} (L1607), which is not proven here; the "
                            "statements below hold under that assumption")
    # with parameters the real dimensions are exact when every component is linear
    exact = all(lin for _, _, lin, _ in data[kappa - 1].components) if res.parameters else kappa <= 3
    statements = singularity_statements(res, data[kappa - 1].real_linear, exact_real=exact)
    if proven and kappa <= 2:
        _isolated_by_second_order(res, kappa)
    elif proven:
        res.c_space_singularity, res.kinematic_singularity, res.underconstrained = statements
    else:
        why = (f"not decided: C^K V is only known to lie in K^{len(cones)} (= K^{kappa}); see "
               "if_stable")
        res.c_space_singularity = Verdict.undecided("")
        res.kinematic_singularity = res.underconstrained = Verdict.undecided(why)
        res.if_stable = {"kappa": kappa, "delta_loc": res.delta_loc, "shaky_order": res.shaky_order,
                         "c_space_singularity": statements[0].assumed(),
                         "kinematic_singularity": statements[1].assumed(),
                         "underconstrained": statements[2].assumed()}


def _isolated_by_second_order(res: LinkageResult, kappa: int) -> None:
    """``K^1 = {0}`` or ``K^2 = {0}`` over R: q is an isolated point of V (proven).

    For real points p_k -> q of V = f^(-1)(0), f analytic with df = J, write p_k - q =
    t_k v_k with |v_k| = 1 and v_k -> v.  Then J v_k = O(t_k), so v lies in ker J, and the
    component of ``t J v_k + t^2/2 d^2f(v_k, v_k) + O(t^3) = 0`` modulo im J gives
    ``d^2f(v, v)`` in im J: v would be a real nonzero point of K^2 = {x in ker J | d^2f(x, x)
    in im J} (the same set as the seed's jets x t + y t^2/2 give; real, because a real linear
    system solvable over C is solvable over R).  The "second-order rigidity implies rigidity"
    argument of frameworks (Connelly and Whiteley 1996).  It stops at order 2: the double
    Watt has K^3 = {0} and is a cusp (seed 000 L1936).  So V = {q} near q: a 0-dimensional
    manifold (not a c-space singularity), the rank of J is trivially constant on it (not a
    kinematic singularity), delta_loc = dim_q V = 0, and the linkage is underconstrained
    there when delta_diff != 0 (L1684)."""
    res.isolated = True
    why = "q is an isolated point of V (second-order argument)"
    res.c_space_singularity = res.kinematic_singularity = Verdict.decided(False, why)
    res.underconstrained = Verdict.decided(res.delta_diff != 0, why)
    res.evidence.append(f"K^{kappa} = {{0}} over R at order {kappa} <= 2: q is an isolated point "
                        "of V (second-order argument, docs/background.md), so V = {q} near q")


def singularity_statements(res: LinkageResult, real_linear: bool, exact_real: bool
                           ) -> tuple[Verdict, Verdict, Verdict]:
    """(c-space singularity, kinematic singularity, underconstrained) for C^K V = K^kappa.

    Safe statements only: a cone that is not a linear space means V is not smooth at q (a
    c-space singularity, hence a kinematic one, L422); ``delta_loc = delta_diff`` with a linear
    cone means V is a manifold of dimension n - rank J(0) near q with constant rank (regular,
    not a kinematic singularity, not underconstrained).  Everything else is "not decided": a
    linear cone of smaller dimension, or C^K V = {0}, also arises at a cusp (seed 000 L1936:
    the double Watt, dim C^K V = 0 != delta_loc = 1)."""
    if not exact_real:
        why = ("not decided: from order 4 on the real cones are upper bounds (the free jets "
               "enter non-linearly)")
        return Verdict.undecided(""), Verdict.undecided(why), Verdict.undecided(why)
    if res.delta_loc == 0:
        why = ("not decided: C^K V = {0}, so q is an isolated point of V (regular) or V has a "
               "cusp-like point at q; tangents of smooth curves cannot tell these apart")
        return Verdict.undecided(""), Verdict.undecided(why), Verdict.undecided(why)
    if not real_linear:
        cone = "C^K V is not a linear space: V is not smooth at q (seed 000 L422)"
        return (Verdict.decided(True, cone), Verdict.decided(True, cone),
                Verdict.undecided("not decided (the criterion of seed 000 needs a regular point)"))
    if res.delta_loc == res.delta_diff:
        regular = "C^K V is a linear space of dimension delta_diff: V is smooth with constant rank"
        return (Verdict.decided(False, regular), Verdict.decided(False, regular),
                Verdict.decided(False, regular))
    why = ("not decided: C^K V is a linear space of dimension delta_loc < delta_diff; this "
           "happens at a regular underconstrained point and also where V is singular (a cusp "
           "times a line)")
    return Verdict.undecided(""), Verdict.undecided(why), Verdict.undecided(why)
