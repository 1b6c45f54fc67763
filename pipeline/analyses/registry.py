"""Every declared analysis, by the command that runs it: one line per analysis.

The modules are imported when an analysis is asked for (:func:`declared`), so that a command
imports only what it runs.

>>> declared("rpr hierarchy").name, declared("order").options.__name__
('hierarchy', 'OrderOptions')
>>> sorted(DECLARED)[:3]
['classical', 'compare', 'infinitesimal']
"""

from __future__ import annotations

import importlib
from typing import Any

#: command -> (module, name of its :class:`~pipeline.analyses.protocol.Analysis`)
DECLARED: dict[str, tuple[str, str]] = {
    "order": ("pipeline.analyses.order", "ORDER"),
    "linkage": ("pipeline.analyses.linkage", "LINKAGE"),
    "infinitesimal": ("pipeline.analyses.infinitesimal", "INFINITESIMAL"),
    "shakiness": ("pipeline.analyses.shakiness", "SHAKINESS"),
    "classical": ("pipeline.analyses.classical", "CLASSICAL"),
    "compare": ("pipeline.analyses.classical", "COMPARE"),
    "rpr hierarchy": ("pipeline.analyses.hierarchy", "HIERARCHY"),
    "sg solve": ("pipeline.analyses.sg_solve", "SG_SOLVE"),
    "sg singularity": ("pipeline.analyses.sg_singularity", "SG_SINGULARITY"),
}


def declared(command: str) -> Any:
    """The :class:`~pipeline.analyses.protocol.Analysis` run by ``command`` (a key of
    :data:`DECLARED`; anything else is a ``KeyError``)."""
    module, name = DECLARED[command]
    return getattr(importlib.import_module(module), name)
