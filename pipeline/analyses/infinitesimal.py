"""The analysis ``infinitesimal``: first and second order at X: the rank of the rigidity
matrix, the nontrivial infinitesimal flexes, the self-stresses, prestress stability and
second-order rigidity with their certificates, and the generic rigidity of the graph
(``docs/background.md``, "Infinitesimal and second-order rigidity").

- prepare: the framework's rigidity matrix R(X), built once;
- compute: :func:`pipeline.rigidity.analysis.infinitesimal_analysis` (exact linear algebra,
  one CAS call in the general second-order case) with the kernels of R(X) and the CAS's
  answer recorded (:mod:`pipeline.analyses.replayed`); the raw output is the file's
  definition data and that transcript;
- judge: the same function run again on the transcript (R(X) rebuilt, the kernels and the
  CAS's answer read from it): an
  :class:`~pipeline.rigidity.analysis.InfinitesimalResult`;
- outcome: ``ok`` when second-order rigidity is decided, else ``undecided``.

>>> from pipeline.analyses.models import load
>>> from pipeline.analyses.protocol import run
>>> res = run(INFINITESIMAL, load("data/frameworks/flat_triangle.toml"),
...           InfinitesimalOptions(timeout=30))
>>> res.outcome, res.rank, len(res.flexes), res.second_order.second_order_rigid
('ok', 2, 1, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pipeline.analyses.protocol import Analysis, Options, option
from pipeline.analyses.replayed import replayed_compute, replayed_judge
from pipeline.frameworks.model import Framework
from pipeline.rigidity.analysis import INFINITESIMAL_SCHEMA, InfinitesimalResult
from pipeline.texts.infinitesimal_text import infinitesimal_text


@dataclass(frozen=True)
class InfinitesimalOptions(Options):
    """The options of ``flexion infinitesimal``: the time limit only (default 60 s)."""

    timeout: float = option(60.0, "wall-clock limit per file for the CAS call of the general "
                                  "second-order case, in seconds (default 60)", metavar="S")


def prepare_infinitesimal(model: Framework, options: Options) -> tuple[Framework, Any]:
    """The framework and its rigidity matrix at X."""
    from pipeline.rigidity.matrix import rigidity_matrix

    return model, rigidity_matrix(model)


def compute_infinitesimal(prepared: tuple[Framework, Any], options: Options
                          ) -> InfinitesimalResult:
    """First and second order of the framework at X."""
    from pipeline.rigidity.analysis import infinitesimal_analysis

    model, matrix = prepared
    return infinitesimal_analysis(model, options.timeout, matrix)


INFINITESIMAL = Analysis(
    name="infinitesimal",
    help="first and second order: rigidity matrix rank, infinitesimal flexes, self-stresses, "
         "prestress stability, second-order rigidity, and the generic rigidity of the graph",
    kinds=("framework",),
    options=InfinitesimalOptions, prepare=prepare_infinitesimal,
    compute=replayed_compute(compute_infinitesimal, model_in=lambda p: p[0]),
    judge=replayed_judge(compute_infinitesimal, InfinitesimalOptions, prepare_infinitesimal),
    text=infinitesimal_text,
    schema=INFINITESIMAL_SCHEMA, file_help="framework definition file (TOML)")
