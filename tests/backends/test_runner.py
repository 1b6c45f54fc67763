"""The runner turns every kind of back-end failure into its own typed error."""

from __future__ import annotations

import time

import pytest

from pipeline.backends.runner import (
    CasCrash,
    CasNotFound,
    CasScriptError,
    CasTimeout,
    parse_tags,
    run_script,
)
from tests.conftest import needs_m2, needs_singular

SING = ["Singular", "-q", "--no-warn", "-t"]


def test_missing_program():
    with pytest.raises(CasNotFound, match="not installed"):
        run_script("Nothing", ["no-such-cas-program-xyz"], "", ".txt", 5)


@needs_singular
def test_singular_error_is_detected_despite_exit_code_0():
    with pytest.raises(CasScriptError, match="reported an error"):
        run_script("Singular", SING, 'ring r = 0,(x),dp; poly p = y;\nprint("@@done");\nquit;\n',
                   ".sing", 30, "   ? ")


@needs_singular
def test_timeout_kills_and_says_so():
    start = time.perf_counter()
    with pytest.raises(CasTimeout, match="time limit of 1 s"):
        run_script("Singular", SING, "int i; while (1) { i++; }\nquit;\n", ".sing", 1, "   ? ")
    assert time.perf_counter() - start < 10


@needs_singular
def test_missing_sentinel_is_a_crash():
    with pytest.raises(CasCrash, match="no sentinel"):
        run_script("Singular", SING, 'print("@@x 1");\nquit;\n', ".sing", 30, "   ? ")


@needs_m2
def test_macaulay2_error_exit_status():
    with pytest.raises(CasScriptError, match="exit status"):
        run_script("Macaulay2", ["M2", "--script"], 'error "boom";\n', ".m2", 60)


def test_tags():
    assert parse_tags("noise\n@@mult 6\n@@mult 7\n@@route primdec\n") == {
        "mult": ["6", "7"], "route": ["primdec"]}


def _fake_program(folder, name: str, body: str):
    """An executable shell script ``name`` in ``folder`` (a fake CAS on PATH)."""
    folder.mkdir(exist_ok=True)
    path = folder / name
    path.write_text("#!/bin/sh\n" + body)
    path.chmod(0o755)
    return path


def test_a_program_that_cannot_be_run(tmp_path):
    path = tmp_path / "Singular"
    path.write_text("not a program\n")
    path.chmod(0o644)  # not executable
    with pytest.raises(CasNotFound, match="cannot be run"):
        run_script("Singular", [str(path)], "", ".sing", 5)


def test_an_unusable_temporary_folder_is_a_cas_error(tmp_path, monkeypatch):
    import tempfile

    not_a_folder = tmp_path / "file"
    not_a_folder.write_text("")
    monkeypatch.setattr(tempfile, "tempdir", str(not_a_folder))
    with pytest.raises(CasScriptError, match="cannot create a temporary folder"):
        run_script("Singular", ["true"], "", ".sing", 5)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr("pathlib.Path.write_text", full)
    with pytest.raises(CasScriptError, match="No space left on device"):
        run_script("Singular", ["true"], "", ".sing", 5)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("flexion-")]


def test_the_wait_after_a_kill_is_bounded(tmp_path):
    # the fake CAS leaves a grandchild in another session holding the output pipe
    fake = _fake_program(tmp_path, "cas", "setsid sleep 37.25 &\nwhile true; do sleep 1; done\n")
    start = time.perf_counter()
    try:
        with pytest.raises(CasTimeout):
            run_script("Fake", [str(fake)], "", ".txt", 1)
        assert time.perf_counter() - start < 10
    finally:
        import subprocess
        subprocess.run(["pkill", "-f", "sleep 37.25"])


def test_an_end_marker_without_results_is_a_cas_error(tmp_path, monkeypatch, run_cli):
    # fake Singular and M2 that print only the end marker: each method says cas-error
    # (fresh processes: to a kept Singular session a program that quits is a crash)
    import json

    from pipeline.backends import singular
    from tests.conftest import DATA, REPO
    monkeypatch.setitem(singular._keep, "running", False)
    _fake_program(tmp_path / "bin", "Singular", "echo @@done\n")
    _fake_program(tmp_path / "bin", "M2", "echo @@done\n")
    monkeypatch.setenv("PATH", f"{tmp_path / 'bin'}:{__import__('os').environ['PATH']}")
    code, out, err = run_cli("order", DATA / "triangle.toml", "--method", "exact",
                             "--json")
    methods = json.loads(out)["methods"]
    assert code == 3 and err == ""
    assert {m: methods[m]["status"] for m in methods} == {
        "local": "cas-error", "global": "cas-error", "global-m2": "cas-error",
        "uresultant": "cas-error"}
    assert all("\n" not in methods[m]["message"] for m in methods)
    code, out, err = run_cli("linkage", REPO / "data" / "linkages" / "planar_4bar.toml", "--json")
    assert code == 3 and json.loads(out)["status"] == "cas-error"


def test_cas_has_a_cpu_limit_that_outlives_its_parent():
    # the limit an orphaned CAS would die by: wall-clock limit x cores + 10 s (runner.limit_cpu)
    import os
    import sys

    from pipeline.backends.runner import run_script

    script = ("import resource\nprint('@@cpu', *resource.getrlimit(resource.RLIMIT_CPU))\n"
              "print('@@done')\n")
    out = run_script("python", [sys.executable], script, ".py", 3.0)
    soft, hard = (int(x) for x in out.one("cpu").split())
    assert soft == int(3.0 * (os.cpu_count() or 1)) + 10 and hard == soft + 5
