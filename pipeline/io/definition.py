"""Any definition file: which kind it is, and its model.

A file with ``variables`` is a constraint-equation file, one with ``[[joints]]`` a linkage
file, one with ``base`` and ``platform`` a 3-RPR manipulator file, and any other a framework
file (README, "Definition files").
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Union

from pipeline.cspaces.model import ConstraintSpace
from pipeline.frameworks.model import Framework
from pipeline.io.cspace_file import cspace_from_dict, is_cspace_data
from pipeline.io.framework_file import framework_from_dict
from pipeline.io.linkage_file import linkage_from_dict
from pipeline.io.manipulator_file import is_manipulator_data, manipulator_from_dict
from pipeline.io.values import read_toml
from pipeline.linkages.model import Linkage
from pipeline.manipulators.model import Manipulator

Model = Union[Framework, Linkage, ConstraintSpace, Manipulator]


def model_from_dict(data: dict[str, Any], file: str = "<input>") -> Model:
    """The model of parsed definition-file data (the dict a TOML file parses to)."""
    if is_cspace_data(data):
        return cspace_from_dict(data, file)
    if "joints" in data:
        return linkage_from_dict(data, file)
    if is_manipulator_data(data):
        return manipulator_from_dict(data, file)
    return framework_from_dict(data, file)


def load_definition(path: str | Path) -> Model:
    """Read and validate a definition file of any kind; a problem is a DefinitionError
    naming the file, the field and the problem."""
    return model_from_dict(read_toml(path), str(path))
