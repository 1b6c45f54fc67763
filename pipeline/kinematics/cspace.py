"""Local kinematic analysis of a configuration space given by constraint equations,
``V = {q | h(q) = 0}`` at q0 (seed 000 L124-L131, L1190-L1224): the same report as for a
linkage (:mod:`pipeline.kinematics.cones`), with ``J = dh/dq``.

- ``delta_diff = n - rank J(q0)``; the cones ``K^k`` of V and of the rank strata ``L_s`` by
  elimination of the higher jets (:mod:`pipeline.backends.singular_strata`).
- The complex local dimensions of V and of every ``L_s`` at q0 (``ds`` standard bases).
  They prove what tangents of curves cannot: complex local dimension 0 means q0 is an
  isolated point of V (then ``delta_loc = 0``, V is a 0-dimensional manifold there and the
  rank of J is trivially constant on ``V ∩ U = {q0}``).
- The real points of the algebraic tangent cone (the zero set of the lowest forms of the
  whole ideal): when they are only 0, no real point of V comes near q0 (the limits of the
  secant directions would lie there), so q0 is an isolated real point -- also when the
  complex local dimension is positive and C^K V = {0} could have been a cusp.
- For a plane curve over Q, the real branches from the tangent cone
  (:mod:`pipeline.kinematics.plane_curve`): smooth (one real line), isolated (none) or a
  c-space singularity (two or more), proven; with a smooth branch and ``L_(r+1)`` of complex
  local dimension 0 the rank rises off q0, so q0 is a kinematic singularity (seed 000's
  "geometry versus kinematics" example, L1209-L1224).
"""

from __future__ import annotations


from pipeline.algebra.linalg import echelon
from pipeline.algebra.poly import Poly
from pipeline.backends.runner import CasError
from pipeline.backends.singular_strata import (
    cspace_cones,
    local_dimensions,
    real_tangent_cone_dimension,
)
from pipeline.backends.transcript import clock
from pipeline.cspaces.model import ConstraintSpace
from pipeline.kinematics import DEFAULT_MAX_ORDER
from pipeline.kinematics.cones import (
    apply_stratification,
    decide_cone_verdicts,
    isolated_redundancy,
)
from pipeline.kinematics.plane_curve import real_branches
from pipeline.kinematics.results import LinkageResult, Verdict, cones_from_data
from pipeline.kinematics.strata import collect_strata


def jacobian_at_point(cs: ConstraintSpace) -> list[list[Poly]]:
    """``dh_i/dq_j`` at q0, as field elements (polynomials in ``a``, one variable)."""
    return cs.ring.jacobian_at(cs.equations, cs.point)


def cspace_analysis(cs: ConstraintSpace, max_order: int = DEFAULT_MAX_ORDER,
                    timeout: float = 120.0) -> LinkageResult:
    """The analysis of the module docstring; keys as for ``flexion linkage`` (docs/commands.md)."""
    start = clock()
    r = echelon(jacobian_at_point(cs), cs.field).rank
    max_rank = min(len(cs.equations), cs.n)
    field_text = cs.field.describe()
    res = LinkageResult(cs.file, cs.name, field_text, cs.n, [], r, cs.n - r, {})
    res.kind, res.unknowns = "constraints", list(cs.variables)
    res.constraint_singularity = r < max_rank
    eqs, pt, fld = cs.equation_texts(), cs.point_texts(), cs.field
    deadline = start + timeout
    left = lambda: max(1.0, deadline - clock())  # noqa: E731
    try:
        data, _, version = cspace_cones(cs.n, eqs, pt, fld, max_order, None, left())
        dims, _ = local_dimensions(cs.n, eqs, pt, fld, list(range(r + 1, max_rank + 1)), left())
    except CasError as e:
        return res.stopped(e, clock() - start)
    res.backend = version
    res.cones = cones_from_data(data, res.evidence)
    res.complex_local_dimension = dims.get("V")
    res.evidence.append(f"complex local dimension of V at q0: {res.complex_local_dimension} "
                        "(ds standard basis)")
    decide_cone_verdicts(res, data, max_order)
    if res.kappa is not None:
        collect_strata(res, max_rank, lambda s, limit: cspace_cones(
            cs.n, eqs, pt, fld, max_order, s, limit)[0], left())
        for st in res.rank_strata:
            st.complex_local_dimension = dims.get(str(st.below))
        apply_stratification(res, max_rank, len(cs.equations))
    _proofs(res, cs, dims, left())
    res.seconds = clock() - start
    return res


def _set_proven(res: LinkageResult, why: str, delta_loc: int, c_space: bool,
                kinematic: bool | None) -> None:
    """Record values proven by local dimensions or branches; a clash with the cone-based
    values is shown, not resolved."""
    res.proof = why
    res.evidence.append("proven: " + why)
    if res.delta_loc is not None and res.delta_loc < delta_loc:
        # K^kappa contains C^K V, so its dimension cannot be smaller
        res.disagree(f"delta_loc: the cones give {res.delta_loc}, the proof {delta_loc}")
        res.delta_loc = None
    else:
        res.delta_loc = delta_loc
    for key, value in (("c_space_singularity", c_space), ("kinematic_singularity", kinematic)):
        current = getattr(res, key)
        if current is not None and current.value is not None and value is not None \
                and current.value != value:
            setattr(res, key, Verdict.undecided(res.disagree(
                f"{key}: the cones give {current.value}, the proof {value}")))
        elif value is not None:
            setattr(res, key, Verdict.decided(value, why))
    regular = c_space is False
    res.underconstrained = Verdict.decided(res.delta_diff != res.delta_loc, why) if regular else \
        Verdict.undecided("not decided (the criterion of seed 000 needs a regular point)")


def _isolated(res: LinkageResult, cs: ConstraintSpace, why: str) -> None:
    """q0 is proven to be an isolated real point: V = {q0} near q0, a 0-dimensional
    manifold on which the rank is constant, and the rank on V is rank J(q0)."""
    _set_proven(res, why, 0, False, False)
    isolated_redundancy(res, min(len(cs.equations), cs.n), len(cs.equations))


def _proofs(res: LinkageResult, cs: ConstraintSpace, dims: dict[str, int],
            timeout: float) -> None:
    """The rigorous statements of the module docstring."""
    if dims.get("V") == 0:
        _isolated(res, cs, "the complex local dimension of V at q0 is 0: q0 is an isolated point")
        return
    if res.delta_loc == 0 or res.c_space_singularity is None \
            or res.c_space_singularity.value is None:
        # C^K V = {0} or undecided: an isolated real point or a cusp-like one?  The real
        # tangent cone decides isolation when it is {0}
        try:
            d = real_tangent_cone_dimension(cs.n, cs.equation_texts(), cs.point_texts(),
                                            cs.field, min(timeout, 60.0))
        except CasError as e:
            res.evidence.append(f"real tangent cone: not computed ({e.kind})")
            d = None
        if d is not None:
            res.evidence.append(f"real points of the algebraic tangent cone at q0: dimension {d}")
            if d <= 0:
                _isolated(res, cs, "the algebraic tangent cone of V at q0 has no real point but 0: "
                                   "no real point of V comes near q0 (their secant directions "
                                   "would lie in it), q0 is an isolated real point")
                return
    branches = real_branches(cs)
    if branches is None:
        return
    res.plane_curve = branches
    if not branches.decided:
        res.evidence.append(f"plane curve: tangent cone {branches.tangent_cone} has a repeated "
                            "real line: its branches are not decided here")
        return
    lines = branches.real_lines
    what = (f"plane curve with tangent cone {branches.tangent_cone}: {lines} simple real "
            f"line(s), so {lines} smooth real branch(es) through q0")
    if lines == 0:
        _isolated(res, cs, what + "; q0 is an isolated real point")
        return
    if lines >= 2:
        _set_proven(res, what + "; V is not a manifold at q0", 1, True, True)
        return
    l1 = dims.get("1")
    if res.rank_j >= 1:
        kinematic: bool | None = False
        why = what + "; rank J(q0) = 1 is the largest possible"
    elif l1 is not None and l1 <= 0:
        kinematic = True
        why = (what + "; L_1 = {rank J < 1} has complex local dimension 0, so the other points "
                      "of the branch have rank 1 > rank J(q0) = 0")
    else:
        kinematic, why = None, what + f"; L_1 has complex local dimension {l1}"
    _set_proven(res, why, 1, False, kinematic)
    cone = res.cones[res.kappa - 1] if res.kappa else None
    if cone is not None and cone.real_dimension == 1 and len(
            [c for c in cone.components if c.real_dimension > 0]) == 1 and not res.kappa_proven:
        # K^kappa is a line containing the branch's tangent line: C^K V = K^kappa
        comp = next(c for c in cone.components if c.real_dimension > 0)
        if comp.real_how.startswith("linear"):
            for key in ("overconstrained", "rank_deficient"):  # they rested on C^K V only
                if res.if_stable and key in res.if_stable:
                    setattr(res, key, res.if_stable[key].confirmed())
            res.kappa_proven, res.if_stable = True, None
            res.evidence.append(f"C^K V = K^{res.kappa}: the tangent line of the smooth branch")
