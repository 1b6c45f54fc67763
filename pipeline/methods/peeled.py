"""Lifting the methods' answers on the core of a Henneberg peel to the whole framework
(``docs/background.md``, "The Henneberg peel"; the ``order`` analysis runs the methods on the
core: :mod:`pipeline.analyses.order`).

By the peel theorem the local ring of X is free of rank ``peel.factor`` over the core's, so

- an isolated core point of multiplicity μ lifts to multiplicity ``factor · μ``;
- a core point on a component of complex dimension k lifts to one of dimension k;
- a real branch through the core's X lifts to a real branch when every peeled point has
  degree 1 (implicit function theorem); with a point of degree 2 it may lift to complex
  points only, so "real flex" becomes "not decided" (while "complex only" stays: a real branch
  of the whole would project onto one of the core).
"""

from __future__ import annotations

from dataclasses import replace

from pipeline.methods.results import MethodResult


def lifted(core: MethodResult, factor: int, degree_two: bool) -> MethodResult:
    """A method's answer on the core of a peel with multiplicity ``factor``, as the answer for
    the whole framework; ``degree_two``: some peeled point has degree 2 (module docstring)."""
    evidence = [f"on the core of the Henneberg peel; multiplicity of X = {factor} x the "
                "core's"] + core.evidence
    if not core.answered:
        return replace(core, evidence=evidence)
    real = core.real_branch
    if real == "real flex" and degree_two:
        real = "not decided"
        evidence.append("the core has a real branch through X, but a peeled point of degree 2 "
                        "may only have complex positions along it: real branch not decided")
    mult = None if core.multiplicity is None or core.infinite else core.multiplicity * factor
    if mult is not None:
        evidence.append(f"core multiplicity {core.multiplicity} x {factor} = {mult}")
    return replace(core, multiplicity=mult, real_branch=real, evidence=evidence)
