"""Shared helpers: write definition files, run the command line in-process."""

from __future__ import annotations

import importlib.util
import shutil
import textwrap
from pathlib import Path

import pytest

from pipeline.cli import main

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "data" / "frameworks"

needs_singular = pytest.mark.skipif(shutil.which("Singular") is None, reason="Singular not installed")
needs_m2 = pytest.mark.skipif(shutil.which("M2") is None, reason="Macaulay2 not installed")
needs_phcpy = pytest.mark.skipif(importlib.util.find_spec("phcpy") is None,
                                 reason="phcpy (python3-phcpy) not installed")


def some_slow(values, slow, key=lambda v: v) -> list:
    """``values`` as ``pytest.param`` cases, those whose ``key`` is in ``slow`` marked slow.

    A case moves to the slow set (``./dev test-slow``) when it costs more than about ten
    seconds and what it checks is also checked live on a cheaper case of the same test, by
    the recordings (``tests/recordings/``) or by the main job; ``docs/architecture.md``,
    "What the slow set holds", lists them with the reason.
    """
    return [pytest.param(*(v if isinstance(v, tuple) else (v,)),
                         marks=[pytest.mark.slow] if key(v) in slow else [],
                         id=str(key(v)))
            for v in values]


def validate_json(obj, command: str) -> None:
    """``obj`` must be valid against the schema of ``flexion COMMAND --json`` (itself a valid
    Draft 2020-12 schema)."""
    import jsonschema

    from pipeline.reports.json_schema import json_schema

    schema = json_schema(command)
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(obj, schema, cls=jsonschema.Draft202012Validator)


@pytest.fixture
def write_toml(tmp_path):
    def write(text: str, name: str = "case.toml") -> Path:
        p = tmp_path / name
        p.write_text(textwrap.dedent(text))
        return p
    return write


@pytest.fixture
def run_cli(capsys):
    def run(*args: str) -> tuple[int, str, str]:
        code = main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err
    return run


@pytest.fixture
def forbid_cas(monkeypatch):
    """Any CAS started while the test runs fails it (readers of files must not run one)."""
    def forbidden(*args, **kwargs):
        raise AssertionError("a CAS was started while reading a file")
    monkeypatch.setattr("pipeline.backends.runner.run_script", forbidden)
    monkeypatch.setattr("pipeline.backends.runner.subprocess.Popen", forbidden)
