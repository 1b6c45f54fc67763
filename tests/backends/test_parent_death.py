"""A CAS never outlives the process that started it (issue 29, item 15): a ``kill -9`` of the
caller kills the CAS at once through the parent-death signal (``setpriv --pdeathsig KILL``,
pipeline.backends.runner.start_cas), instead of leaving it to run to its CPU limit."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from pipeline.backends.runner import PDEATHSIG_WRAPPER, CasNotFound, start_cas
from tests.conftest import REPO

CALLER = """
import sys, time
from pipeline.backends.runner import start_cas
proc = start_cas("test", ["sleep", "120"])
print(proc.pid, flush=True)
time.sleep(120)
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"   # a zombie is dead
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not PDEATHSIG_WRAPPER, reason="no setpriv (not Linux with util-linux)")
def test_a_cas_dies_with_the_process_that_started_it():
    caller = subprocess.Popen([sys.executable, "-c", CALLER], stdout=subprocess.PIPE, text=True,
                              cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)})
    pid = int(caller.stdout.readline())
    try:
        assert _alive(pid)
        os.kill(caller.pid, signal.SIGKILL)
        caller.wait(10)
        for _ in range(100):       # at most 5 s; it takes milliseconds
            if not _alive(pid):
                break
            time.sleep(0.05)
        assert not _alive(pid), "the CAS outlived its caller"
    finally:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def test_a_missing_program_is_cas_not_found():
    with pytest.raises(CasNotFound, match="no-such-cas-program is not installed"):
        start_cas("test", ["no-such-cas-program", "-q"])
