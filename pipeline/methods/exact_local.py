"""Exact local method: the multiplicity of X from a local standard basis at X.

The multiplicity of an isolated point X of V(I) is the vector-space dimension of the local
ring ``K[z]_{m_X} / I`` (seed 001, closing remark: multiplicity is a local property, Kirby
1995); Singular computes it as ``vdim(std(I))`` for the local ordering ``ds`` after moving X
to the origin, and ``dim`` of the same standard basis is the local dimension
(``docs/background.md``, "Local multiplicity").

A local standard basis on a positive-dimensional germ can run for minutes (docs/backends.md,
"Singular"), so Mora's algorithm first gets a quarter of the time limit; if it does not
finish, isolation is decided globally by saturation, and only an isolated X is handed to
Mora again with the rest of the time.
"""

from __future__ import annotations

import time

from pipeline.backends import singular
from pipeline.backends.runner import CasError, CasTimeout
from pipeline.methods.common import APPROXIMATE, failed, not_applicable
from pipeline.methods.results import MethodResult
from pipeline.systems.polysystem import PolySystem

METHOD = "local"


def local_method(system: PolySystem, timeout: float) -> MethodResult:
    """Flexion order of X by the local standard basis (see the module docstring)."""
    if not system.exact:
        return not_applicable(METHOD, APPROXIMATE)
    start = time.perf_counter()
    evidence: list[str] = []
    first = max(1.0, min(timeout, 0.25 * timeout))
    try:
        germ = singular.local_germ(system, first)
    except CasTimeout:
        evidence.append(f"local standard basis (ds) at X did not finish within {first:g} s")
        try:
            iso, secs, version = singular.isolated_by_saturation(
                system, max(0.1, timeout - (time.perf_counter() - start)))
        except CasError as e:
            return failed(METHOD, e, time.perf_counter() - start, evidence)
        if not iso:
            evidence.append(f"I : m_X^inf vanishes at X ({secs:.2f} s): X lies on a component "
                            "of dimension >= 1")
            return MethodResult(METHOD, version, infinite=True,
                                seconds=time.perf_counter() - start, evidence=evidence)
        evidence.append(f"I : m_X^inf does not vanish at X ({secs:.2f} s): X is isolated")
        try:
            germ = singular.local_germ(system, max(0.1, timeout - (time.perf_counter() - start)))
        except CasError as e:
            return failed(METHOD, e, time.perf_counter() - start, evidence)
    except CasError as e:
        return failed(METHOD, e, time.perf_counter() - start, evidence)

    if germ.dimension > 0:
        evidence.append(f"local standard basis (ds) at X: local dimension {germ.dimension} "
                        f"({germ.seconds:.3f} s)")
        return MethodResult(METHOD, germ.version, infinite=True, local_dimension=germ.dimension,
                            seconds=time.perf_counter() - start, evidence=evidence)
    evidence.append(f"local standard basis (ds) at X: dimension 0, vdim {germ.multiplicity} "
                    f"({germ.seconds:.3f} s)")
    return MethodResult(METHOD, germ.version, multiplicity=germ.multiplicity, local_dimension=0,
                        seconds=time.perf_counter() - start, evidence=evidence)
