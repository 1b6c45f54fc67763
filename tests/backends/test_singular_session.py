"""A kept Singular process gives what a fresh one gives: the same output for the same
script, and nothing a script did (an error, a time-out, an option, a variable, its own
death) reaches the next one.  The expected values are those of a fresh process running the
same script (``singular.run`` without the session) or Singular's documented defaults."""

from __future__ import annotations

import os
import signal
import time

import pytest

from pipeline.backends import singular
from pipeline.backends.runner import CasCrash, CasScriptError, CasTimeout
from pipeline.backends.singular_session import SingularSession
from tests.conftest import needs_singular

pytestmark = needs_singular


@pytest.fixture
def session():
    s = SingularSession(singular.NAME, singular.ARGV, singular.ERROR_MARKER)
    yield s
    s.close()


def fresh(script: str):
    singular.keep_running(False)
    return singular.run(script, 30)


# the intersection multiplicity of the cusp x^2 = y^3 (parametrised by x = t^3, y = t^2) with
# x^3 = 0 at the origin: the order of t^9, that is 9
MULTIPLICITY = ('ring r = 0, (x, y), ds;\nideal i = x2 - y3, x3;\n'
                'print("@@vdim " + string(vdim(std(i))));\n')


def test_same_tags_as_a_fresh_process(session):
    script = (singular.library_line("flexion_local.lib") + "ring R = 0, (x, y, z), dp;\n"
              "ideal I = x2 + y2 - z2, x*y, z3;\nideal pt = x, y, z;\n"
              "list answer = localGerm(I, pt);\n"
              'print("@@dim " + string(answer[1]));\nprint("@@vdim " + string(answer[2]));\n')
    expected = fresh(script).tags
    assert session.run(script, 30).tags == expected
    assert session.run(script, 30).tags == expected   # the library is loaded only once now
    assert session.processes_started == 1 and session.scripts_run == 2


def test_an_error_fails_that_script_only(session):
    with pytest.raises(CasScriptError, match="not defined"):
        session.run('int k = undefinedThing + 1;\n', 30)
    assert session.run(MULTIPLICITY, 30).tags == fresh(MULTIPLICITY).tags
    assert session.processes_started == 1


def test_a_time_out_stops_the_process_and_the_next_script_gets_a_new_one(session):
    session.run(MULTIPLICITY, 30)
    first = session.pid
    started = time.monotonic()
    with pytest.raises(CasTimeout):
        session.run("int i = 0;\nwhile (1) { i = i + 1; }\n", 1.0)
    assert time.monotonic() - started < 5
    with pytest.raises(ProcessLookupError):
        os.kill(first, 0)
    assert session.run(MULTIPLICITY, 30).one("vdim") == "9"
    assert session.processes_started == 2


def test_options_and_variables_do_not_leak(session):
    show = 'print("@@options " + string(option(get)));\nprint("@@defined " + string(defined(leftover)));\n'
    before = session.run(show, 30).tags
    session.run("option(redSB); option(prot); int leftover = 5;\nring s = 0, x, dp;\n"
                'print("@@inside " + string(defined(leftover)));\n', 30)
    assert session.run(show, 30).tags == before == fresh(show).tags
    assert before["defined"] == ["0"]


def test_a_killed_process_is_a_crash_and_is_replaced(session):
    session.run(MULTIPLICITY, 30)
    os.kill(session.pid, signal.SIGKILL)
    time.sleep(0.2)
    # the death is noticed when the next script is sent: it runs in a new process
    assert session.run(MULTIPLICITY, 30).one("vdim") == "9"
    pid = session.pid
    with pytest.raises(CasCrash):
        session.run('system("sh", "kill -9 " + string(system("pid")));\nsleep(5);\n', 30)
    assert session.pid is None and pid is not None
    assert session.run(MULTIPLICITY, 30).one("vdim") == "9"


def test_missing_sentinel_is_a_crash(session):
    # a script that returns early never reaches the sentinel, as a fresh script that quits
    with pytest.raises(CasCrash, match="no sentinel"):
        session.run('print("@@vdim 1");\nreturn();\n', 30)


def test_singular_run_uses_the_kept_process_when_asked():
    try:
        singular.keep_running(True)
        a = singular.run(MULTIPLICITY, 30)
        b = singular.run(MULTIPLICITY, 30)
    finally:
        singular.keep_running(False)
    assert a.tags == b.tags == fresh(MULTIPLICITY).tags


def test_a_process_holding_too_much_memory_is_not_kept(session, monkeypatch):
    from pipeline.backends import singular_session

    session.run(MULTIPLICITY, 30)
    first = session.pid
    monkeypatch.setattr(singular_session, "MAX_KEPT_MEMORY", 1)   # every process is too big
    assert session.run(MULTIPLICITY, 30).one("vdim") == "9"
    assert session.pid is None
    with pytest.raises(ProcessLookupError):
        os.kill(first, 0)
