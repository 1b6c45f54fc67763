"""The analyses ``classical`` and ``compare``.

``classical``: the classical power-series analysis of X: for k = 1..K the largest n of a
real (k, n)-flex, its irreducibility, the classical order, Gáspár–Tarnai's and Stachel's
sequence (``docs/background.md``, "Classical higher-order flexes").  ``compare``: the
definitions side by side (first and second order for a framework, classical, Gáspár–Tarnai,
Stachel, and the flexion order of seed 001), the system built once for all of them.

- prepare: the model's polynomial system at X (and for ``compare`` a framework's rigidity
  matrix);
- compute: :func:`pipeline.rigidity.classical.classical_analysis` (real radicals in
  Singular, k after k within the shared time limit), which decides as it computes, with
  Singular's answers recorded (:mod:`pipeline.analyses.replayed`); ``compare`` runs the
  infinitesimal analysis and the order analysis (:mod:`pipeline.analyses.order`, each
  method's answer taped: ``methods.run_method``) on the same system; the raw output is the
  file's definition data and the transcript;
- judge: the same function run again on the transcript, without a CAS;
- outcome: ``classical``: ``ok``, or ``undecided`` where it does not apply (approximate
  coordinates); ``compare``: the outcome of the flexion order.

>>> from pipeline.analyses.models import load
>>> from pipeline.analyses.protocol import run
>>> res = run(CLASSICAL, load("data/frameworks/flat_triangle.toml"),
...           ClassicalOptions(max_order=3, max_k=1, timeout=60))
>>> res.outcome, res.classical
('ok', 'flexible of order 1, rigid of order 2')
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pipeline.analyses.models import polynomial_system
from pipeline.analyses.protocol import Analysis, Options, option
from pipeline.analyses.replayed import replayed_compute, replayed_judge
from pipeline.frameworks.model import Framework
from pipeline.methods.registry import METHOD_CHOICES
from pipeline.rigidity.classical import CLASSICAL_SCHEMA, ClassicalResult
from pipeline.rigidity.compare import COMPARE_SCHEMA, Comparison
from pipeline.texts.classical_text import classical_text, comparison_text

MAX_CLASSICAL_ORDER = 30  # jets beyond this are far past what a real radical finishes


def checked_classical(max_order: int, max_k: int) -> tuple[int, int]:
    """``--max-order`` and ``--max-k`` of ``flexion classical``: 1 <= max_k <= max_order <= 30."""
    for name, v in (("max-order", max_order), ("max-k", max_k)):
        if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= MAX_CLASSICAL_ORDER:
            raise ValueError(f"{name}: must be an integer from 1 to {MAX_CLASSICAL_ORDER}, got {v!r}")
    if max_k > max_order:
        raise ValueError(f"max-k: must be at most --max-order ({max_order}), got {max_k}")
    return max_order, max_k


@dataclass(frozen=True)
class ClassicalOptions(Options):
    """The options of ``flexion classical``."""

    max_order: int = option(8, "largest n of a (k, n)-flex to look for (default 8)",
                            metavar="N")
    max_k: int = option(3, "largest leading order k (default 3)", metavar="K")
    timeout: float = option(120.0, "wall-clock limit per file and analysis in seconds "
                                   "(default 120)", metavar="S")

    def check(self) -> None:
        super().check()
        checked_classical(self.max_order, self.max_k)


@dataclass(frozen=True)
class CompareOptions(ClassicalOptions):
    """The options of ``flexion compare``: those of ``classical`` and the flexion-order
    methods."""

    method: str = option("local", "flexion-order methods for the global order (default "
                         "local)", choices=tuple(sorted(METHOD_CHOICES)))

    def check(self) -> None:
        super().check()
        if self.method not in METHOD_CHOICES:
            raise ValueError(f"method: must be one of {', '.join(sorted(METHOD_CHOICES))}, "
                             f"got {self.method!r}")


def prepare_classical(model: Any, options: ClassicalOptions) -> tuple[Any, Any]:
    """The model and its polynomial system at X."""
    return model, polynomial_system(model)


def compute_classical(prepared: tuple[Any, Any], options: ClassicalOptions) -> ClassicalResult:
    """N(k) for k = 1..max_k, each with its irreducibility."""
    from pipeline.rigidity.classical import classical_analysis

    model, system = prepared
    return classical_analysis(system, options.max_order, options.max_k, options.timeout,
                              model.file, model.name)


def compute_comparison(prepared: tuple[Any, Any], options: CompareOptions) -> Comparison:
    """The three analyses on the one system: infinitesimal (frameworks), classical, order."""
    from pipeline.analyses.order import ORDER, OrderOptions, prepare_order
    from pipeline.rigidity.analysis import infinitesimal_analysis
    from pipeline.rigidity.matrix import rigidity_matrix

    model, system = prepared
    infinitesimal = (infinitesimal_analysis(model, options.timeout,
                                            rigidity_matrix(model, system))
                     if isinstance(model, Framework) else None)
    classical = compute_classical(prepared, options)
    order_options = OrderOptions(timeout=options.timeout, method=options.method)
    order = ORDER.judge(ORDER.compute(prepare_order(model, order_options, system),
                                      order_options))
    return Comparison(model.file, model.name, infinitesimal, classical, order)


CLASSICAL = Analysis(
    name="classical",
    help="the classical power-series analysis: for k = 1..K the largest n of a real "
         "(k, n)-flex, irreducibility, the classical order, Gaspar-Tarnai's and Stachel's "
         "sequence",
    kinds=("framework", "linkage", "constraints", "manipulator"),
    options=ClassicalOptions, prepare=prepare_classical,
    compute=replayed_compute(compute_classical, model_in=lambda p: p[0]),
    judge=replayed_judge(compute_classical, ClassicalOptions, prepare_classical),
    text=classical_text, schema=CLASSICAL_SCHEMA)

COMPARE = Analysis(
    name="compare",
    help="the definitions side by side: first and second order, classical, Gaspar-Tarnai, "
         "Stachel, and the global flexion order",
    kinds=("framework", "linkage", "constraints", "manipulator"),
    options=CompareOptions, prepare=prepare_classical,
    compute=replayed_compute(compute_comparison, model_in=lambda p: p[0]),
    judge=replayed_judge(compute_comparison, CompareOptions, prepare_classical),
    text=comparison_text, schema=COMPARE_SCHEMA)
