"""Compute and judge for an analysis whose domain function decides as it computes: the raw
output is the model's definition data and the transcript of its back-end calls, and judging
is the same domain function run again on the transcript, without a CAS
(:mod:`pipeline.backends.transcript`; ``docs/architecture.md``, "How an analysis is
declared").

The domain function (``flexion linkage``'s cone loop, say) stays one piece of code: live, it
asks the CAS; judged, the transcript answers, so every decision it makes -- which order comes
next, which stratum, what a time-out means -- is made again from the recorded answers, and a
recording tests all of them in milliseconds.  The raw output is self-contained:

- ``file``: the file name used in messages;
- ``definition``: the definition-file data the model was read from (the model's
  ``definition``; a model built in Python without it cannot be analysed this way, and says so);
- ``options``: the analysis's options as plain data;
- ``calls``: the transcript, the clock's readings among them (:func:`pipeline.backends.
  transcript.clock`), so that the judged result has the seconds measured live and every
  branch a time budget took.

>>> from pipeline.analyses.linkage import LINKAGE, LinkageOptions
>>> from pipeline.analyses.models import load
>>> options = LinkageOptions(timeout=60)
>>> raw = LINKAGE.compute(load("data/linkages/planar_4bar.toml"), options)
>>> sorted(raw), [c["call"] for c in raw["calls"]][:1]
(['calls', 'definition', 'file', 'options', 'raw_version'], ['clock'])
>>> LINKAGE.judge(raw).delta_loc     # the four-bar moves with one degree of freedom
1
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

from pipeline.analyses.protocol import Options, plain
from pipeline.backends.transcript import recording, replaying

#: the version of the raw outputs written here (tests/recordings/)
RAW_VERSION = 2


def replayed_compute(domain: Callable[[Any, Any], Any],
                     model_in: Callable[[Any], Any] = lambda prepared: prepared
                     ) -> Callable[[Any, Any], dict[str, Any]]:
    """The ``compute`` of an analysis run by ``domain(prepared, options)`` (module
    docstring): the domain function with its back-end calls recorded; ``model_in(prepared)``
    is the model (``prepared`` itself by default)."""
    def compute(prepared: Any, options: Options) -> dict[str, Any]:
        model = model_in(prepared)
        definition = definition_of(model)
        with recording() as calls:
            domain(prepared, options)
        return plain({"raw_version": RAW_VERSION, "file": model.file, "definition": definition,
                      "options": dataclasses.asdict(options), "calls": calls})
    return compute


def replayed_judge(domain: Callable[[Any, Any], Any], options_class: type[Options],
                   prepare: Callable[[Any, Any], Any] = lambda model, options: model
                   ) -> Callable[[dict[str, Any]], Any]:
    """The ``judge`` that runs ``domain`` again on a raw output of :func:`replayed_compute`:
    the model read from its definition data and prepared by ``prepare`` (the analysis's
    own), the back-end answers and the clock's readings from its transcript."""
    def judge(raw: dict[str, Any]) -> Any:
        from pipeline.analyses.models import from_dict

        if raw.get("raw_version") != RAW_VERSION:
            raise ValueError(f"raw_version: this version reads raw outputs of version "
                             f"{RAW_VERSION}, got {raw.get('raw_version')!r}")
        model = from_dict(raw["definition"], raw["file"])
        options = options_class(**raw["options"])
        prepared = prepare(model, options)
        with replaying(raw["calls"]):
            return domain(prepared, options)
    return judge


def definition_of(model: Any) -> dict[str, Any]:
    """The definition data of ``model``, checked to give the model back."""
    from pipeline.analyses.models import from_dict

    definition = getattr(model, "definition", None)
    if definition is None or from_dict(definition, model.file) != model:
        raise ValueError(f"model: {type(model).__name__} {model.name!r} was not read from "
                         "definition data (pipeline.load or pipeline.from_dict), so its "
                         "analysis cannot be recorded")
    return definition
