"""The analysis ``shakiness``: the shakiness variety V_1 of a framework whose free
coordinates are symbolic, the levels V_2 ⊃ V_3 ⊃ ... of seed 001, where X lies on them, the
multiplicity seed 001's theorem predicts, and the engine's ``local`` multiplicity beside it
(seed 001, "Algebraic approach to rigidity theory"; a talk transcript, see docs/sources.md;
``docs/background.md``, "The shakiness variety of a framework").

- prepare: the framework (exact coordinates) and its system, built once;
- compute: :func:`pipeline.shakiness.framework_levels.framework_shakiness`, which decides as
  it computes (the levels stop where X is decided), with Singular's levels and the ``local``
  check recorded (:mod:`pipeline.analyses.replayed`): the raw output is the file's
  definition data and that transcript;
- judge: the same function run again on the transcript: a
  :class:`~pipeline.shakiness.framework_levels.ShakinessResult`;
- outcome: ``disagree`` when the engine's multiplicity differs from the prediction, ``ok``
  when the levels were computed as asked, ``failed`` for a back-end failure, else
  ``undecided``.

>>> from pipeline.analyses.models import load
>>> from pipeline.analyses.protocol import run
>>> res = run(SHAKINESS, load("data/frameworks/flat_triangle.toml"), ShakinessOptions(timeout=60))
>>> res.outcome, res.point_level, res.predicted_multiplicity, res.engine_multiplicity
('ok', 1, 2, 2)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pipeline.analyses.models import checked_levels, polynomial_system
from pipeline.analyses.protocol import Analysis, Options, option
from pipeline.analyses.replayed import replayed_compute, replayed_judge
from pipeline.errors import DefinitionError
from pipeline.frameworks.model import Framework
from pipeline.shakiness.framework_levels import SCHEMA, ShakinessResult
from pipeline.texts.shakiness_text import shakiness_text


@dataclass(frozen=True)
class ShakinessOptions(Options):
    """The options of ``flexion shakiness``."""

    levels: int = option(3, "compute at most V_1 .. V_N (default 3)", metavar="N")
    all_levels: bool = option(False, "compute every level up to N, also past the one where X "
                                     "is decided")
    check_multiplicity: bool = option(True, "do not run the local method for the multiplicity "
                                            "of X", flag="--no-check")
    timeout: float = option(120.0, "wall-clock limit per file for the Singular run and for the "
                                   "local method, each, in seconds (default 120)", metavar="S")

    def check(self) -> None:
        super().check()
        checked_levels(self.levels)


def shakiness_model(model: Any) -> Framework:
    """The model, if the shakiness variety applies to it (a framework with exact
    coordinates); anything else is a :class:`~pipeline.errors.DefinitionError`."""
    if not isinstance(model, Framework):
        raise DefinitionError(model.file, "points", "flexion shakiness needs a framework "
                              "file (points and bars)")
    if model.accuracy is not None:
        raise DefinitionError(model.file, "accuracy", "the shakiness variety needs exact "
                              "coordinates (leave out 'accuracy')")
    return model


def prepare_shakiness(model: Any, options: ShakinessOptions) -> tuple[Framework, Any]:
    """The framework and its polynomial system at X."""
    model = shakiness_model(model)
    return model, polynomial_system(model)


def compute_shakiness(prepared: tuple[Framework, Any], options: ShakinessOptions
                      ) -> ShakinessResult:
    """The levels, X on them, the prediction and the engine's check."""
    from pipeline.shakiness.framework_levels import framework_shakiness

    model, system = prepared
    return framework_shakiness(model, options.levels, options.timeout,
                               options.check_multiplicity, options.all_levels, system)


SHAKINESS = Analysis(
    name="shakiness",
    help="the shakiness variety V1 of the framework with symbolic coordinates, the levels "
         "V2, V3, ... of seed 001, where X lies on them, and what that predicts for its "
         "multiplicity",
    kinds=("framework",),
    options=ShakinessOptions, prepare=prepare_shakiness,
    compute=replayed_compute(compute_shakiness, model_in=lambda p: p[0]),
    judge=replayed_judge(compute_shakiness, ShakinessOptions, prepare_shakiness),
    text=shakiness_text, schema=SCHEMA,
    file_help="framework definition file (TOML)")
