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
