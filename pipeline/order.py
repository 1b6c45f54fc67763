"""The flexion order of a framework configuration, method by method.

``flexion_order`` runs the chosen methods independently on the same PolySystem and collects
their answers in a FlexionResult, which says whether they agree.  Linkage files are accepted
too, in the polynomial form of :mod:`pipeline.linkage_system`.
"""

from __future__ import annotations

from pathlib import Path

from .analysis.exact_global import global_method
from .analysis.exact_local import local_method
from .analysis.numeric import dual_method, numeric_method
from .analysis.uresultant import uresultant_method
from .builders import framework_system
from .poly import Poly
from .polysystem import PolySystem
from .results import FlexionResult, MethodResult
from .errors import DefinitionError
from .linkage_spec import linkage_from_dict
from .cspace_spec import ConstraintSpace, cspace_from_dict, is_cspace_data
from .linkage_system import NotAlgebraic, linkage_system
from .spec import Framework, framework_from_dict, read_toml

METHODS = ("local", "global", "global-m2", "uresultant", "numeric", "dual")
EXACT_METHODS = METHODS[:4]
METHOD_CHOICES = {m: (m,) for m in METHODS}
METHOD_CHOICES["all"] = METHODS
METHOD_CHOICES["exact"] = EXACT_METHODS


def run_method(method: str, system: PolySystem, timeout: float) -> MethodResult:
    if method == "local":
        return local_method(system, timeout)
    if method == "uresultant":
        return uresultant_method(system, timeout)
    if method == "numeric":
        return numeric_method(system, timeout)
    if method == "dual":
        return dual_method(system, timeout)
    return global_method(system, timeout, method)


def flexion_order(fw: Framework, methods: tuple[str, ...] = METHODS, timeout: float = 120.0) -> FlexionResult:
    """Run ``methods`` on the constraint system of ``fw`` at X."""
    return flexion_order_of_system(fw.file, fw.name, framework_system(fw), methods, timeout)


def flexion_order_of_system(file: str, name: str, system: PolySystem,
                            methods: tuple[str, ...] = METHODS, timeout: float = 120.0) -> FlexionResult:
    """Run ``methods`` on ``system`` at its point X."""
    results = [run_method(m, system, timeout) for m in methods]
    field = "Q" if system.field is None else f"Q(a), a = {system.field.generator}"
    return FlexionResult(file, name, system.m, len(system.equations), field,
                         system.trivial_motions, results)


def cspace_system(cs: ConstraintSpace) -> PolySystem:
    """A constraint-equation file as a :class:`PolySystem` (its unknowns are intrinsic
    coordinates: there are no trivial motions to slice away)."""
    nv = cs.n + 1
    point = tuple(Poly(nv, {(e[0],) + (0,) * cs.n: c for e, c in p.terms.items()}) for p in cs.point)
    return PolySystem(cs.equations, point, cs.field, cs.variables,
                      tuple(f"equations[{k}]" for k in range(len(cs.equations))),
                      "none: the unknowns are intrinsic coordinates")


def flexion_order_of_file(path: str | Path, methods: tuple[str, ...] = METHODS,
                          timeout: float = 120.0) -> FlexionResult:
    """A framework file, or a linkage file (``[[joints]]``) in its polynomial form at q = 0
    (:mod:`pipeline.linkage_system`)."""
    data = read_toml(path)
    if is_cspace_data(data):
        cs = cspace_from_dict(data, str(path))
        return flexion_order_of_system(cs.file, cs.name, cspace_system(cs), methods, timeout)
    if "joints" not in data:
        return flexion_order(framework_from_dict(data, str(path)), methods, timeout)
    lk = linkage_from_dict(data, str(path))
    try:
        system = linkage_system(lk)
    except NotAlgebraic as e:
        raise DefinitionError(str(path), "joints", f"flexion order needs a polynomial form: {e}") from None
    return flexion_order_of_system(lk.file, lk.name, system, methods, timeout)
