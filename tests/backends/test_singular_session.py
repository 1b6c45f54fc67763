"""A kept Singular process gives what a fresh one gives: the same output for the same
script, and nothing a script did (an error, a time-out, an option, a global setting, an
exported name, its own death) reaches the next one.  The expected values are those of a fresh
process running the same script (``singular.run`` without the session), or the
intersection multiplicities computed by hand below."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from pipeline.backends import singular
from pipeline.backends.runner import CasCrash, CasScriptError, CasTimeout
from pipeline.backends.singular_session import SingularSession, fits_in_a_procedure, kept_session
from tests.conftest import needs_singular


@pytest.fixture
def session():
    s = SingularSession(singular.NAME, singular.ARGV, singular.ERROR_MARKER)
    yield s
    s.close()


def fresh(script: str):
    """The script's output from a fresh Singular process, whatever the mode of this one."""
    saved = singular._keep["running"]
    singular._keep["running"] = False
    try:
        return singular.run(script, 30)
    finally:
        singular._keep["running"] = saved


def multiplicity_script(a: int, b: int) -> str:
    """The intersection multiplicity at 0 of x^2 = y^3 (x = t^3, y = t^2) with x^a + y^b:
    the order in t of t^(3a) + t^(2b), i.e. min(3a, 2b) when 3a != 2b."""
    return (f'ring r = 0, (x, y), ds;\nideal i = x2 - y3, x^{a} + y^{b};\n'
            'print("@@vdim " + string(vdim(std(i))));\n')


MULTIPLICITY = multiplicity_script(3, 7)   # min(9, 14) = 9
LOCAL_GERM = (singular.library_line("flexion_local.lib") + "ring R = 0, (x, y, z), dp;\n"
              "ideal I = x2 + y2 - z2, x*y, z3;\nideal pt = x, y, z;\n"
              "list answer = localGerm(I, pt);\n"
              'print("@@dim " + string(answer[1]));\nprint("@@vdim " + string(answer[2]));\n')
SHOW = ('print("@@options " + string(option(get)) + " " + string(printlevel));\n'
        'print("@@defined " + string(defined(leaked)) + string(defined(leakedRing)) '
        '+ string(defined(leakedProc)));\nring s = 0, x, dp;\n'
        'print("@@bounds " + string(degBound) + " " + string(multBound));\n')


@needs_singular
def test_same_tags_as_a_fresh_process(session):
    expected = fresh(LOCAL_GERM).tags
    assert session.run(LOCAL_GERM, 30).tags == expected
    assert session.run(LOCAL_GERM, 30).tags == expected   # the library is loaded only once now
    assert session.processes_started == 1 and session.scripts_run == 2


@needs_singular
def test_an_error_fails_that_script_only(session):
    with pytest.raises(CasScriptError, match="not defined"):
        session.run('int k = undefinedThing + 1;\n', 30)
    with pytest.raises(CasScriptError, match="`nothing`"):
        session.run('int i;\nfor (i = 1; i < 3; i++) { if (i == 2) { int k = nothing; } }\n', 30)
    assert session.run(MULTIPLICITY, 30).tags == fresh(MULTIPLICITY).tags
    assert session.run(MULTIPLICITY, 30).one("vdim") == "9"
    assert session.processes_started == 1


@needs_singular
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


@needs_singular
def test_options_settings_and_exported_names_do_not_leak(session):
    before = session.run(SHOW, 30).tags
    session.run("option(redSB); option(prot); printlevel = 3;\nring q = 0, x, dp;\n"
                "degBound = 5; multBound = 7;\nint leaked = 5; export leaked;\n"
                "ring leakedRing = 0, y, dp; export leakedRing;\n"
                "proc leakedProc() { return(1); }\nexport leakedProc;\n", 30)
    after = session.run(SHOW, 30).tags
    # an exported procedure stays (library procedures are top-level names too): "001"
    assert after == dict(fresh(SHOW).tags, defined=["001"])
    assert before == fresh(SHOW).tags and before["defined"] == ["000"]


@needs_singular
def test_a_library_of_the_same_name_from_another_file_gets_a_new_process(session, tmp_path):
    # a copy of flexion_local.lib whose localGerm answers 99: the kept process must not keep
    # the copy's procedures for the scripts that load the real library, nor the real ones
    # for the copy's
    real = singular.library_line("flexion_local.lib")
    text = (singular.scripts_dir() / "flexion_local.lib").read_text()
    copy = tmp_path / "flexion_local.lib"
    copy.write_text(text.replace("proc localGerm(", "proc localGermOriginal(", 1) +
                    "\nproc localGerm(ideal I, ideal pt)\n{\n  return(list(0, 99));\n}\n")
    with_copy = LOCAL_GERM.replace(real, f'LIB "{copy}";\n')
    assert session.run(LOCAL_GERM, 30).tags == fresh(LOCAL_GERM).tags
    assert session.run(with_copy, 30).one("vdim") == "99" == fresh(with_copy).one("vdim")
    assert session.run(LOCAL_GERM, 30).tags == fresh(LOCAL_GERM).tags
    assert session.processes_started == 3


@needs_singular
def test_a_killed_process_is_a_crash_and_is_replaced_with_its_libraries(session):
    assert session.run(LOCAL_GERM, 30).tags == fresh(LOCAL_GERM).tags
    os.kill(session.pid, signal.SIGKILL)
    time.sleep(0.2)
    # the death is noticed before the next script: it goes, with its libraries, to a new one
    assert session.run(LOCAL_GERM, 30).tags == fresh(LOCAL_GERM).tags
    assert session.processes_started == 2
    pid = session.pid
    with pytest.raises(CasCrash):
        session.run('system("sh", "kill -9 " + string(system("pid")));\nsleep(5);\n', 30)
    assert session.pid is None and pid is not None
    assert session.run(LOCAL_GERM, 30).tags == fresh(LOCAL_GERM).tags


@needs_singular
def test_missing_sentinel_is_a_crash(session):
    # a script that returns early never reaches the sentinel, as a fresh script that quits
    with pytest.raises(CasCrash, match="no sentinel"):
        session.run('print("@@vdim 1");\nreturn();\n', 30)


@needs_singular
def test_a_process_holding_too_much_memory_is_not_kept(session, monkeypatch):
    from pipeline.backends import singular_session

    session.run(MULTIPLICITY, 30)
    first = session.pid
    monkeypatch.setattr(singular_session, "MAX_KEPT_MEMORY", 1)   # every process is too big
    assert session.run(MULTIPLICITY, 30).one("vdim") == "9"
    assert session.pid is None
    with pytest.raises(ProcessLookupError):
        os.kill(first, 0)


def test_which_scripts_fit_in_a_procedure():
    assert fits_in_a_procedure(LOCAL_GERM) and fits_in_a_procedure(SHOW)
    assert fits_in_a_procedure('print("} and { in a string");\n')
    assert fits_in_a_procedure('print("a \\" quote");\n')
    assert not fits_in_a_procedure("int i; // a } in a comment\n")
    assert not fits_in_a_procedure("/* { */ int i;\n")
    assert not fits_in_a_procedure("int i; }\n")
    assert not fits_in_a_procedure("if (1) {\n")
    assert not fits_in_a_procedure('print("open);\n')


@needs_singular
def test_singular_run_uses_a_kept_process_per_thread(monkeypatch):
    monkeypatch.setitem(singular._keep, "running", True)
    mine = kept_session(singular.NAME, singular.ARGV, singular.ERROR_MARKER)
    ran = mine.scripts_run
    assert singular.run(MULTIPLICITY, 30).one("vdim") == "9"
    assert mine.scripts_run == ran + 1
    # a script with a comment does not fit in a procedure: it runs in a fresh process
    assert singular.run("// a comment\n" + MULTIPLICITY, 30).one("vdim") == "9"
    assert mine.scripts_run == ran + 1
    # two threads at once, each with its own script and its own kept process
    answers: dict[int, list[str]] = {7: [], 4: []}

    def work(b: int) -> None:
        for _ in range(8):
            answers[b].append(singular.run(multiplicity_script(4, b), 30).one("vdim"))

    threads = [threading.Thread(target=work, args=(b,)) for b in answers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert answers == {7: ["12"] * 8, 4: ["8"] * 8}   # min(12, 14), min(12, 8)


@needs_singular
def test_a_session_whose_starting_thread_ended_is_started_again(session):
    # the CAS dies with the thread that started it (setpriv --pdeathsig, runner.start_cas):
    # a kept session started in a thread that has ended is found dead and replaced
    expected = fresh(MULTIPLICITY).tags
    worker = threading.Thread(target=lambda: session.run(MULTIPLICITY, 30))
    worker.start()
    worker.join()
    for _ in range(100):
        if session.pid is None:
            break
        time.sleep(0.05)
    assert session.run(MULTIPLICITY, 30).tags == expected
    assert session.processes_started == 2
