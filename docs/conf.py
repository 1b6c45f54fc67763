"""Sphinx configuration of the manual (docs/): Markdown pages read by MyST.

Built by the test suite (tests/test_docs.py) with warnings as errors:
``python -m sphinx -W -b html docs docs/_build/html``; the directives of ``_ext/flexion_reference.py`` write the options and JSON keys of every command from the parser and the schemas.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

project = "flexion"
author = "the flexion pipeline developers"
extensions = ["myst_parser", "flexion_reference"]
source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_ext", "studies", "measured"]  # measured/: included by other pages
myst_heading_anchors = 3
html_theme = "alabaster"
html_static_path: list[str] = []
