"""The flexion-order methods by name, and running several of them on one system.

Each method is a function ``(system, timeout) -> MethodResult`` that answers or says why it
could not; the methods are independent, so their agreement is a cross-check
(``docs/architecture.md``, "How a method is registered").  The method modules are imported on
first use: the exact methods never import numpy.
"""

from __future__ import annotations

from typing import Sequence

from pipeline.backends.transcript import taped
from pipeline.methods.results import FlexionResult, MethodResult
from pipeline.systems.polysystem import PolySystem

METHODS = ("local", "global", "global-m2", "uresultant", "modular", "numeric", "dual")
EXACT_METHODS = METHODS[:4]
SHORTCUTS = ("first-order",)   # by name only: not a cross-check, so not in "all" or "exact"
METHOD_CHOICES = {m: (m,) for m in METHODS + SHORTCUTS}
METHOD_CHOICES["all"] = METHODS
METHOD_CHOICES["exact"] = EXACT_METHODS


@taped("methods.run_method")
def run_method(method: str, system: PolySystem, timeout: float) -> MethodResult:
    """The answer of the method named ``method`` (one of :data:`METHODS`) on ``system``."""
    if method == "local":
        from pipeline.methods.exact_local import local_method
        return local_method(system, timeout)
    if method in ("global", "global-m2"):
        from pipeline.methods.exact_global import global_method
        return global_method(system, timeout, method)
    if method == "uresultant":
        from pipeline.methods.uresultant import uresultant_method
        return uresultant_method(system, timeout)
    if method == "modular":
        from pipeline.methods.modular import modular_method
        return modular_method(system, timeout)
    if method == "numeric":
        from pipeline.methods.numeric import numeric_method
        return numeric_method(system, timeout)
    if method == "dual":
        from pipeline.methods.numeric import dual_method
        return dual_method(system, timeout)
    if method == "first-order":
        from pipeline.methods.first_order import first_order_method
        return first_order_method(system, timeout)
    raise ValueError(f"method: unknown method {method!r} (one of "
                     f"{', '.join(METHODS + SHORTCUTS)})")


def methods_named(methods: str | Sequence[str]) -> tuple[str, ...]:
    """``"local"``, ``"all"``, ``"exact"`` or a sequence of method names, as a tuple of names.

    >>> methods_named("exact")
    ('local', 'global', 'global-m2', 'uresultant')
    >>> methods_named(["dual", "local"])
    ('dual', 'local')
    """
    names = METHOD_CHOICES.get(methods) if isinstance(methods, str) else tuple(methods)
    if names is None:
        raise ValueError(f"methods: unknown method {methods!r} (one of "
                         f"{', '.join(sorted(METHOD_CHOICES))})")
    bad = [m for m in names if m not in METHODS + SHORTCUTS]
    if bad or not names:
        raise ValueError(f"methods: unknown method {bad[0] if bad else '(none given)'!r} "
                         f"(one of {', '.join(METHODS + SHORTCUTS)})")
    return names


@taped("methods.flexion_order_of_system")
def flexion_order_of_system(file: str, name: str, system: PolySystem,
                            methods: tuple[str, ...] = METHODS,
                            timeout: float = 120.0, kind: str = "framework") -> FlexionResult:
    """Run ``methods`` independently on ``system`` at its point X and gather their answers
    (``file``, ``name`` and ``kind`` say where the system came from, for the report)."""
    results = [run_method(m, system, timeout) for m in methods]
    field = system.field.describe()
    return FlexionResult(file, name, system.m, len(system.equations), field,
                         system.trivial_motions, results, kind, tuple(system.unknown_labels))
