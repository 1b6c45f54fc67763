"""Running the methods on the core of a Henneberg peel and lifting their answers to the whole
framework (``docs/background.md``, "The Henneberg peel").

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

from pipeline.frameworks.peel import Peel
from pipeline.frameworks.system import framework_system
from pipeline.methods.registry import flexion_order_of_system
from pipeline.methods.results import FlexionResult, MethodResult
from pipeline.systems.polysystem import PolySystem


def lifted_answer(core: MethodResult, peel: Peel) -> MethodResult:
    """A method's answer on the core, as the answer for the whole framework."""
    evidence = [f"on the core of the Henneberg peel; multiplicity of X = {peel.factor} x the "
                "core's"] + core.evidence
    if not core.answered:
        return replace(core, evidence=evidence)
    real = core.real_branch
    if real == "real flex" and any(p.degree == 2 for p in peel.peeled):
        real = "not decided"
        evidence.append("the core has a real branch through X, but a peeled point of degree 2 "
                        "may only have complex positions along it: real branch not decided")
    mult = None if core.multiplicity is None or core.infinite else core.multiplicity * peel.factor
    if mult is not None:
        evidence.append(f"core multiplicity {core.multiplicity} x {peel.factor} = {mult}")
    return replace(core, multiplicity=mult, real_branch=real, evidence=evidence)


def peeled_flexion_order(peel: Peel, system: PolySystem, methods: tuple[str, ...],
                         timeout: float, kind: str = "framework") -> FlexionResult:
    """The methods run on ``peel.core``, their answers lifted to ``peel.framework``, whose
    system is ``system`` (for the report's sizes)."""
    fw = peel.framework
    core = flexion_order_of_system(fw.file, fw.name, framework_system(peel.core), methods,
                                   timeout, kind)
    return FlexionResult(fw.file, fw.name, system.m, len(system.equations), core.field,
                         system.trivial_motions, [lifted_answer(m, peel) for m in core.methods],
                         kind, tuple(system.unknown_labels),
                         peel={**peel.to_json(), "core_unknowns": core.unknowns,
                               "core_equations": core.equations},
                         peel_summary=peel.summary())
