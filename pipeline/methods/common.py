"""Analyses: independent methods, each turning a PolySystem into a MethodResult."""

from __future__ import annotations

from pipeline.backends.runner import CasError
from pipeline.methods.results import MethodResult

#: why an exact method does not run on a file with ``accuracy``
APPROXIMATE = ("the coordinates are approximate (the file sets accuracy): an exact method would "
               "answer for the rounded configuration, not for the one meant; use --method numeric")


def failed(method: str, error: CasError, seconds: float, evidence: list[str] | None = None) -> MethodResult:
    """The result of a method whose back-end could not answer (time-out, CAS error...)."""
    return MethodResult(method, backend=error.backend, status=error.kind, seconds=seconds,
                        evidence=list(evidence or []), message=str(error))


def not_applicable(method: str, reason: str, seconds: float = 0.0,
                   evidence: list[str] | None = None, backend: str = "") -> MethodResult:
    """The result of a method that does not apply to this input (it is not an answer)."""
    return MethodResult(method, backend=backend, status="not-applicable", seconds=seconds,
                        evidence=list(evidence or []), message=reason)
