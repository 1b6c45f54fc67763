"""The JSON Schema of each command's ``--json`` output (files in ``schemas/`` beside this
module, installed with the package).  Each object carries its schema's name and version in
the key ``schema`` (``flexion-order/1``, ``flexion-linkage/1``, ``flexion-regress/1``,
``flexion-rpr-hierarchy/1``, ``flexion-rpr-bar-joint/1``, ``flexion-infinitesimal/1``,
``flexion-classical/1``, ``flexion-compare/1``, ``flexion-shakiness/1``, ``flexion-batch/1``,
``flexion-draw/1``, ``flexion-report/1``, ``flexion-sg-solve/1``,
``flexion-sg-singularity/1``); a change of a key's meaning gets a new version.

>>> sorted(json_schema("order")["required"])[:3]
['agree', 'field', 'file']
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

#: the commands with a schema: one file ``schemas/flexion-COMMAND.schema.json`` each (a new
#: analysis adds its file and nothing here)
COMMANDS = tuple(sorted(p.name[len("flexion-"):-len(".schema.json")] for p in
                        (Path(__file__).resolve().parent / "schemas").glob("flexion-*.schema.json")))


def schema_path(command: str) -> Path:
    """The schema file of ``flexion COMMAND --json`` (one of :data:`COMMANDS`)."""
    if command not in COMMANDS:
        raise ValueError(f"command: {command!r} has no JSON output (one of {', '.join(COMMANDS)})")
    return Path(__file__).resolve().parent / "schemas" / f"flexion-{command}.schema.json"


def json_schema(command: str) -> dict[str, Any]:
    """The parsed JSON Schema of ``flexion COMMAND --json``."""
    return json.loads(schema_path(command).read_text())
