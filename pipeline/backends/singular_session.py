"""One Singular process kept for many scripts: the "one CAS process per worker" of a batch
(issue 14), which saves Singular's start-up and the loading of our libraries on every case.

Each script runs as the body of a procedure, so that everything it defines (rings, ideals,
integers) is local and is gone when the procedure returns, and an error leaves only that
procedure (Singular then goes on with the next line).  The libraries a script loads (its
``LIB "...";`` lines) are loaded once, at the top level.  After every script the options it
changed (``option(redSB)``...) are reset to those of a fresh process.  So a script gives the
same output in a kept process as in a fresh one; ``tests/backends/test_singular_session.py``
checks this on scripts that fail, time out, change options or kill the process, and the
whole test suite passes with ``FLEXION_SINGULAR_SESSION=1`` (every Singular call kept).

A time-out kills the kept process (and its process group); the next script starts a new one.
The answer is read exactly as :func:`pipeline.backends.runner.run_script` reads that of a
fresh process: an error line or a missing sentinel is a failure.
"""

from __future__ import annotations

import atexit
import os
import re
import secrets
import selectors
import signal
import subprocess
import time

from pipeline.backends.runner import (
    SENTINEL,
    CasCrash,
    CasNotFound,
    CasOutput,
    CasScriptError,
    CasTimeout,
    forget_group,
    parse_tags,
    register_group,
)

_LIB_LINE = re.compile(r'^LIB "[^"]*";\s*$')
_JOB = "flexionJob"
MAX_KEPT_MEMORY = 1 << 30   # bytes of resident memory above which a kept process is not kept:
                            # Singular keeps what a large script allocated


class SingularSession:
    """A Singular process that runs one script after another (module docstring).

    ``argv`` starts Singular reading commands from its standard input; ``error_marker`` is
    the prefix of its error lines.  Not thread-safe: one script at a time, as a batch worker
    runs one case at a time.
    """

    def __init__(self, backend: str, argv: list[str], error_marker: str) -> None:
        self.backend = backend
        self.argv = argv
        self.error_marker = error_marker
        self.scripts_run = 0
        self.processes_started = 0
        self._proc: subprocess.Popen | None = None
        self._libraries: set[str] = set()

    @property
    def pid(self) -> int | None:
        """The process id of the kept Singular (``None`` before the first script)."""
        return self._proc.pid if self._proc is not None and self._proc.poll() is None else None

    def run(self, script: str, timeout: float) -> CasOutput:
        """Run ``script`` (without the sentinel and ``quit;``) within ``timeout`` seconds of
        wall-clock time; raises the :class:`~pipeline.backends.runner.CasError` a fresh
        process would give."""
        libraries = [ln.strip() for ln in script.splitlines() if _LIB_LINE.match(ln)]
        body = "".join(ln + "\n" for ln in script.splitlines() if not _LIB_LINE.match(ln))
        new = [lib for lib in dict.fromkeys(libraries) if lib not in self._libraries]
        end = f"@@end-of-job {secrets.token_hex(8)}"
        # the call stands alone on its line: after an error Singular skips the rest of it
        text = ("".join(lib + "\n" for lib in new) +
                f"proc {_JOB}()\n{{\n{body}print(\"{SENTINEL}\");\n}}\n"
                f"{_JOB}();\n"
                f"kill {_JOB};\noption(set, flexionOptions);\nprint(\"{end}\");\n")
        started = time.perf_counter()
        out = self._exchange(text, end, timeout)
        seconds = time.perf_counter() - started
        self.scripts_run += 1
        errors = [ln for ln in out.splitlines() if ln.startswith(self.error_marker)]
        if errors:
            raise CasScriptError(self.backend, "reported an error: " + " | ".join(
                e.strip() for e in errors[:3]), out)
        if SENTINEL not in out.split():
            raise CasCrash(self.backend, "stopped before the end of the script (no sentinel)",
                           out)
        self._libraries.update(new)
        if _resident_bytes(self._proc) > MAX_KEPT_MEMORY:
            self.close()
        return CasOutput(parse_tags(out), out, seconds, self.backend)

    def close(self) -> None:
        """Stop the kept process (the next :meth:`run` starts a new one)."""
        proc, self._proc = self._proc, None
        self._libraries.clear()
        if proc is None:
            return
        forget_group(proc.pid)
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        for pipe in (proc.stdin, proc.stdout):
            try:
                pipe.close()
            except OSError:
                pass
        try:
            proc.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            pass

    def _start(self) -> subprocess.Popen:
        try:
            proc = subprocess.Popen(self.argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, bufsize=0,
                                    start_new_session=True)
        except FileNotFoundError:
            raise CasNotFound(self.backend, f"{self.argv[0]} is not installed (run "
                                            "scripts/setup.sh)") from None
        except OSError as e:
            raise CasNotFound(self.backend, f"{self.argv[0]} cannot be run "
                                            f"({e.strerror or e}); check PATH") from None
        register_group(proc.pid)
        self._proc = proc
        self._libraries.clear()
        self.processes_started += 1
        return proc

    def _exchange(self, text: str, end: str, timeout: float) -> str:
        """Send ``text``, return what Singular printed up to the line ``end``; on a time-out,
        an interruption or the death of the process, the process is stopped."""
        proc = self._proc if self._proc is not None and self._proc.poll() is None else None
        if proc is None:
            self.close()
            proc = self._start()
            text = "intvec flexionOptions = option(get);\n" + text
        _limit_cpu(proc.pid, timeout)
        data = text.encode()
        received = bytearray()
        marker = end.encode()
        deadline = time.monotonic() + timeout
        try:
            with selectors.DefaultSelector() as sel:
                sel.register(proc.stdout, selectors.EVENT_READ)
                sel.register(proc.stdin, selectors.EVENT_WRITE)
                while marker not in received:
                    left = deadline - time.monotonic()
                    if left <= 0:
                        self.close()
                        raise CasTimeout(self.backend, "no answer within the time limit of "
                                                       f"{timeout:g} s", received.decode(
                                                           errors="replace"))
                    for key, _ in sel.select(left):
                        if key.fileobj is proc.stdin:
                            sent = os.write(proc.stdin.fileno(), data[:65536])
                            data = data[sent:]
                            if not data:
                                sel.unregister(proc.stdin)
                        else:
                            chunk = os.read(proc.stdout.fileno(), 65536)
                            if not chunk:
                                return self._died(proc, received)
                            received += chunk
        except BrokenPipeError:
            return self._died(proc, received)
        except BaseException:
            self.close()
            raise
        return received.decode(errors="replace").split(end, 1)[0]

    def _died(self, proc: subprocess.Popen, received: bytearray) -> str:
        try:
            code = proc.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            code = None
        self.close()
        output = received.decode(errors="replace")
        if code is not None and code < 0:
            raise CasCrash(self.backend, f"killed by signal {-code}", output)
        raise CasCrash(self.backend, f"the kept process ended (exit status {code})", output)


def _resident_bytes(proc: subprocess.Popen | None) -> int:
    """The resident memory of ``proc`` (0 if unknown or gone)."""
    if proc is None:
        return 0
    try:
        with open(f"/proc/{proc.pid}/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


def _limit_cpu(pid: int, timeout: float) -> None:
    """As :func:`pipeline.backends.runner._limit_cpu` for a fresh process, for the next script
    of a kept one: the soft CPU limit is what it has used so far plus the wall-clock limit
    times the number of cores plus 10 s (the hard limit is left alone, so that the soft one
    can be raised again for the next script without privileges)."""
    try:
        import resource

        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        used = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        soft = int(used + timeout * (os.cpu_count() or 1)) + 10
        resource.prlimit(pid, resource.RLIMIT_CPU, (soft, resource.RLIM_INFINITY))
    except (ImportError, AttributeError, OSError, ValueError, IndexError):
        pass  # not Linux, or the process is already gone: the wall-clock limit still holds


_KEPT: dict[tuple[str, ...], SingularSession] = {}


def kept_session(backend: str, argv: list[str], error_marker: str) -> SingularSession:
    """This process's kept session for ``argv`` (started by its first script, stopped when
    the process exits)."""
    key = tuple(argv)
    session = _KEPT.get(key)
    if session is None:
        session = _KEPT[key] = SingularSession(backend, argv, error_marker)
    return session


@atexit.register
def _close_kept() -> None:
    for session in _KEPT.values():
        session.close()
