"""Running a computer algebra system as a subprocess: script -> run with a wall-clock
limit -> tagged output -> typed result or typed error.

Scripts print result lines ``@@key value`` and, as their last statement, the sentinel
``@@done``.  A run without the sentinel failed, whatever the exit code says (Singular keeps
exit code 0 after an error; docs/backends.md, "Singular").
"""

from __future__ import annotations

import functools
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SENTINEL = "@@done"


class CasError(Exception):
    """A back-end could not answer.  ``kind`` is one of the subclasses' short names."""

    kind = "error"

    def __init__(self, backend: str, message: str, output: str = "") -> None:
        self.backend = backend
        self.output = output
        super().__init__(f"{backend}: {message}")


class CasNotFound(CasError):
    """The program is not installed (run ``scripts/setup.sh``)."""

    kind = "not-installed"


class CasTimeout(CasError):
    """The wall-clock limit was reached; the process group was killed."""

    kind = "timeout"


class CasCrash(CasError):
    """The program died (signal, non-zero exit without an error message of its own)."""

    kind = "crash"


class CasScriptError(CasError):
    """The program reported an error in the computation (or printed no sentinel)."""

    kind = "cas-error"


@dataclass(frozen=True)
class CasOutput:
    """What a successful run printed: ``tags[key]`` lists the values of ``@@key`` lines."""

    tags: dict[str, list[str]]
    stdout: str
    seconds: float
    backend: str = "CAS"

    def one(self, key: str) -> str:
        """The last ``@@key`` value; a run that printed its end marker without it is a
        :class:`CasScriptError`."""
        values = self.tags.get(key)
        if not values:
            raise CasScriptError(self.backend, f"printed no result line @@{key} (an incomplete "
                                               "or unexpected output)", self.stdout)
        return values[-1]

    def integer(self, key: str) -> int:
        """:meth:`one` as an integer (else a :class:`CasScriptError`)."""
        text = self.one(key)
        try:
            return int(text)
        except ValueError:
            raise CasScriptError(self.backend, f"printed @@{key} {text[:40]!r}, not an integer",
                                 self.stdout) from None


def reads_cas_output(backend: str):
    """Decorator for a back-end function that runs a script and reads its output: a
    ``KeyError``, ``ValueError`` or ``IndexError`` while reading (output of an unexpected
    shape) becomes a :class:`CasScriptError` of ``backend`` instead of a traceback."""
    def wrap(function):
        @functools.wraps(function)
        def checked(*args, **kwargs):
            try:
                return function(*args, **kwargs)
            except (KeyError, ValueError, IndexError, StopIteration) as e:
                raise CasScriptError(backend, f"unexpected output ({type(e).__name__}: {e})") \
                    from None
        return checked
    return wrap


class Interrupted(BaseException):
    """The run was ended by a signal (SIGTERM, SIGHUP); like ``KeyboardInterrupt`` for SIGINT
    it passes through every ``except Exception``, and :func:`run_script` stops its CAS on the
    way out."""

    def __init__(self, signum: int) -> None:
        self.signum = signum
        super().__init__(signal.Signals(signum).name)


def raise_interrupted(signum: int, frame) -> None:
    """A signal handler that raises :class:`Interrupted`."""
    raise Interrupted(signum)


def scripts_dir() -> Path:
    """The folder of the Singular libraries and the Macaulay2 file: ``$FLEXION_M2SCRIPTS`` if
    set, else the copy installed with the package (``pipeline/m2scripts`` in a wheel), else
    the repository's ``m2scripts/`` (a source checkout or an editable install)."""
    env = os.environ.get("FLEXION_M2SCRIPTS")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parents[1]
    installed = here / "m2scripts"
    return installed if (installed / "flexion.lib").is_file() else here.parent / "m2scripts"


def parse_tags(stdout: str) -> dict[str, list[str]]:
    tags: dict[str, list[str]] = {}
    for line in stdout.splitlines():
        line = line.strip()
        if line.startswith("@@"):
            key, _, value = line[2:].partition(" ")
            tags.setdefault(key, []).append(value.strip())
    return tags


#: the command that runs a CAS with the parent-death signal SIGKILL (:func:`start_cas`)
PDEATHSIG_WRAPPER: tuple[str, ...] = (
    (shutil.which("setpriv") or "", "--pdeathsig", "KILL", "--")
    if sys.platform.startswith("linux") and shutil.which("setpriv") else ())

_GROUPS: set[int] = set()   # the process groups of the CAS runs this process has under way


def register_group(pid: int) -> None:
    """Note a CAS started in its own session (its process group is ``pid``) for
    :func:`kill_running_cas`."""
    _GROUPS.add(pid)


def forget_group(pid: int) -> None:
    _GROUPS.discard(pid)


def kill_running_cas() -> int:
    """Kill every CAS process group this process has under way (fresh runs and kept
    sessions) and return how many: what a batch worker does when it is closed or restarted,
    so that no CAS outlives the worker that waited for it."""
    groups = list(_GROUPS)
    for pid in groups:
        kill_group(pid)
    return len(groups)


def kill_group(pid: int) -> None:
    """Kill the process group ``pid`` (a CAS started in its own session) and forget it."""
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    _GROUPS.discard(pid)


def start_cas(backend: str, argv: list[str], **popen: Any) -> subprocess.Popen:
    """``subprocess.Popen(argv, **popen)`` in a session of its own, noted for
    :func:`kill_running_cas`; a missing or unrunnable program is a :class:`CasNotFound`.

    The CAS never outlives the thread that started it: it runs under util-linux's ``setpriv
    --pdeathsig KILL`` (``prctl(PR_SET_PDEATHSIG)`` set before the CAS is exec'd, same
    process), so that a ``kill -9`` of ``flexion``, of pytest or of an API caller kills its
    CAS at once instead of leaving it to its CPU limit (:func:`limit_cpu`).  Linux sends the
    signal when the *thread* that started the CAS ends: a run waits in that thread, and a kept
    Singular session whose starting thread has ended is found dead and started again at its
    next use (:class:`~pipeline.backends.singular_session.SingularSession`).  Without
    ``setpriv`` (not Linux) the CPU limit stays the only defence."""
    program = shutil.which(argv[0])
    if program is None and os.sep in argv[0] and os.path.exists(argv[0]):
        raise CasNotFound(backend, f"{argv[0]} cannot be run (not an executable file); check "
                                   "PATH")
    if program is None:
        raise CasNotFound(backend, f"{argv[0]} is not installed (run scripts/setup.sh)")
    if PDEATHSIG_WRAPPER and not _is_program(program):
        raise CasNotFound(backend, f"{argv[0]} cannot be run (not a program: neither ELF nor "
                                   "a #! script); check PATH")
    if PDEATHSIG_WRAPPER:
        argv = [*PDEATHSIG_WRAPPER, program, *argv[1:]]
    try:
        proc = subprocess.Popen(argv, start_new_session=True, **popen)
    except FileNotFoundError:
        raise CasNotFound(backend, f"{argv[0]} is not installed (run scripts/setup.sh)") from None
    except OSError as e:  # not executable, not a program, ...
        raise CasNotFound(backend, f"{argv[0]} cannot be run ({e.strerror or e}); check PATH") \
            from None
    register_group(proc.pid)
    return proc


def _is_program(path: str) -> bool:
    """Whether ``path`` starts like something the kernel runs (ELF or ``#!``): under the
    ``setpriv`` wrapper a file that is not would fail inside ``setpriv``, not in Popen."""
    try:
        with open(path, "rb") as f:
            head = f.read(4)
    except OSError:
        return False
    return head == b"\x7fELF" or head.startswith(b"#!")


def check_error_lines(backend: str, out: str, error_marker: str | None, extra: str = "") -> None:
    """Raise :class:`CasScriptError` if ``out`` has a line starting with ``error_marker``
    (``extra``: more output for the exception)."""
    if error_marker is not None:
        errors = [ln for ln in out.splitlines() if ln.startswith(error_marker)]
        if errors:
            raise CasScriptError(backend, "reported an error: " + " | ".join(
                e.strip() for e in errors[:3]), out + extra)


def check_sentinel(backend: str, out: str, extra: str = "") -> None:
    """Raise :class:`CasCrash` if ``out`` lacks the sentinel :data:`SENTINEL`."""
    if SENTINEL not in out.split():
        raise CasCrash(backend, "stopped before the end of the script (no sentinel)",
                       out + extra)


POST_KILL_WAIT = 2.0  # seconds to collect the output of a killed CAS (a grandchild that left
                     # its process group may hold the pipes open)


def run_script(backend: str, argv: list[str], script: str, suffix: str, timeout: float,
               error_marker: str | None = None) -> CasOutput:
    """Write ``script`` to a temporary folder, run ``argv + [file]`` with a wall-clock limit.

    The CAS runs in its own session; on a time-out, and on any exception or signal while it
    runs (``KeyboardInterrupt``, :class:`Interrupted`), its whole process group is killed and
    the temporary folder removed before the exception goes on.  ``error_marker``: a line
    prefix by which the program reports errors on stdout.  Raises a :class:`CasError`
    subclass on every failure of the CAS or of the temporary folder (no space, not writable).
    """
    tmp = _temporary_folder(backend)
    try:
        path = Path(tmp) / f"job{suffix}"
        _write(backend, path, script, tmp, "the script")
        out, err, returncode, seconds = _run(backend, argv + [str(path)], tmp, timeout)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    check_error_lines(backend, out, error_marker, err)
    _check_exit(backend, returncode, out, err, err)
    check_sentinel(backend, out, err)
    return CasOutput(parse_tags(out), out, seconds, backend)


def run_with_files(backend: str, argv: list[str], input_text: str, timeout: float
                   ) -> tuple[str, str, float]:
    """Run a program that reads an input file and writes an output file (msolve): ``argv``
    with the placeholders ``{input}`` and ``{output}`` replaced by paths in a temporary
    folder, with the same wall-clock limit, process-group handling and clean-up as
    :func:`run_script`.  Returns the output file's text (empty if the program wrote none),
    the program's stdout and stderr together, and the wall time."""
    tmp = _temporary_folder(backend)
    try:
        src, dst = Path(tmp) / "input.txt", Path(tmp) / "output.txt"
        _write(backend, src, input_text, tmp, "the input")
        args = [a.replace("{input}", str(src)).replace("{output}", str(dst)) for a in argv]
        out, err, returncode, seconds = _run(backend, args, tmp, timeout)
        _check_exit(backend, returncode, out, err, err + out)
        text = dst.read_text(errors="replace") if dst.exists() else ""
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return text, out + err, seconds


def _temporary_folder(backend: str) -> str:
    try:
        return tempfile.mkdtemp(prefix="flexion-")
    except OSError as e:
        raise CasScriptError(backend, f"cannot create a temporary folder ({e.strerror}); set "
                                      "TMPDIR to a writable folder with free space") from None


def _write(backend: str, path: Path, text: str, tmp: str, what: str) -> None:
    try:
        path.write_text(text)
    except OSError as e:
        raise CasScriptError(backend, f"cannot write {what} to {tmp} ({e.strerror}); "
                                      "set TMPDIR to a folder with free space") from None


def _check_exit(backend: str, returncode: int, out: str, err: str, messages: str) -> None:
    """A program killed by a signal is a :class:`CasCrash`; another nonzero exit status a
    :class:`CasScriptError` quoting the first line of ``messages``."""
    if returncode < 0:
        raise CasCrash(backend, f"killed by signal {-returncode}", out + err)
    if returncode != 0:
        first = next((ln for ln in messages.splitlines() if ln.strip()), "no message")
        raise CasScriptError(backend, f"exit status {returncode}: {first.strip()}", out + err)


def _run(backend: str, argv: list[str], cwd: str, timeout: float) -> tuple[str, str, int, float]:
    """Start the CAS in its own session and wait at most ``timeout`` seconds."""
    start = time.perf_counter()
    proc = start_cas(backend, argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                     errors="replace", cwd=cwd)
    limit_cpu(proc.pid, timeout)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        kill_group(proc.pid)
        out, _ = _collect(proc)
        raise CasTimeout(backend, f"no answer within the time limit of {timeout:g} s", out) from None
    except BaseException:
        kill_group(proc.pid)
        _collect(proc)
        raise
    finally:
        forget_group(proc.pid)
    return out, err, proc.returncode, time.perf_counter() - start


def limit_cpu(pid: int, timeout: float, kept: bool = False) -> None:
    """A CPU-time limit on the CAS for its next ``timeout`` seconds of wall-clock time, as a
    second line of defence: if the process that waits for it dies (a batch worker killed
    with SIGKILL), nothing is left to enforce the wall-clock limit, and the CAS, in its own
    session, would run on.  The soft limit is the CPU time used so far (0 for a fresh
    process) plus the wall-clock limit times the number of cores plus 10 s, so it cannot stop
    a run that the wall-clock limit lets finish (CPU time is at most cores times wall time).
    A fresh process gets the hard limit 5 s above it (SIGKILL if SIGXCPU is ignored); a
    ``kept`` one keeps its hard limit, so that the soft one can be raised again for its next
    script without privileges (and never goes above it)."""
    try:
        import resource

        used = 0.0
        if kept:
            with open(f"/proc/{pid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            used = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        soft = int(used + timeout * (os.cpu_count() or 1)) + 10
        if kept:
            _, hard = resource.prlimit(pid, resource.RLIMIT_CPU)
            limits = (soft if hard == resource.RLIM_INFINITY else min(soft, hard), hard)
        else:
            limits = (soft, soft + 5)
        resource.prlimit(pid, resource.RLIMIT_CPU, limits)
    except (ImportError, AttributeError, OSError, ValueError, IndexError):
        pass  # not Linux, or the process is already gone: the wall-clock limit still holds


def _collect(proc: subprocess.Popen) -> tuple[str, str]:
    """The output of a killed process, waiting at most :data:`POST_KILL_WAIT` seconds."""
    try:
        return proc.communicate(timeout=POST_KILL_WAIT)
    except (subprocess.TimeoutExpired, ValueError, OSError):
        for pipe in (proc.stdout, proc.stderr):
            try:
                if pipe is not None:
                    pipe.close()
            except OSError:
                pass
        try:
            proc.wait(timeout=POST_KILL_WAIT)
        except subprocess.TimeoutExpired:
            pass
        return "", ""

