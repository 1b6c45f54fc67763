"""Exact global method: the 3-step algorithm of seed 001 ("3-step algorithm for computing
the flexion order").

1. primary decomposition of I;
2. if X lies on a component of dimension >= 1, the flexion order is infinity;
3. else the multiplicity of X is the sum, over the 0-dimensional primary components Q
   through X, of ``deg Q / deg P`` (P the prime of Q; for a point X over Q or Q(a), P is its
   maximal ideal); the flexion order is that sum minus 1.

Step 2 never waits for the decomposition of a positive-dimensional ideal (docs/backends.md,
"Measured cases": primdecGTZ ran 8 minutes unfinished on the unguided double Watt): when ``dim I > 0``, isolation is decided by the
saturation ``I : m_X^inf`` and only the component through X is decomposed.  Singular
decomposes a 0-dimensional I whole with ``primdecGTZ``; Macaulay2 always localizes first
(its ``primaryDecomposition`` of the whole guided double-Watt ideal did not finish in 5
minutes).  See ``m2scripts/flexion.lib`` and ``m2scripts/Flexion.m2``.
"""

from __future__ import annotations

import time

from pipeline.backends import macaulay2, singular
from pipeline.backends.runner import CasError
from pipeline.methods.common import APPROXIMATE, failed, not_applicable
from pipeline.methods.results import MethodResult
from pipeline.systems.polysystem import PolySystem

BACKENDS = {"global": singular, "global-m2": macaulay2}


def global_method(system: PolySystem, timeout: float, method: str = "global") -> MethodResult:
    """Flexion order of X by primary decomposition (``method``: ``global`` for Singular's
    primdecGTZ, ``global-m2`` for Macaulay2's primaryDecomposition)."""
    if not system.exact:
        return not_applicable(method, APPROXIMATE)
    backend = BACKENDS[method]
    start = time.perf_counter()
    try:
        ans = backend.global_multiplicity(system, timeout)
    except CasError as e:
        return failed(method, e, time.perf_counter() - start)
    seconds = time.perf_counter() - start
    evidence = [f"dim I = {ans.global_dimension}"]
    if ans.route == "saturation":
        evidence.append("I : m_X^inf " + ("does not vanish" if ans.isolated else "vanishes")
                        + " at X")
    if not ans.isolated:
        evidence.append("X lies on a component of dimension >= 1")
        return MethodResult(method, ans.version, infinite=True, seconds=seconds, evidence=evidence)
    what = "I" if ans.route == "primdec" else "the component of I at X"
    evidence.append(f"primary decomposition of {what}: {ans.components} component(s); "
                    f"X has {ans.conjugates} conjugate(s); multiplicity {ans.multiplicity}")
    return MethodResult(method, ans.version, multiplicity=ans.multiplicity, local_dimension=0,
                        seconds=seconds, evidence=evidence)
