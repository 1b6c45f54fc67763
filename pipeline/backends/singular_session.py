"""One Singular process kept for many scripts: the "one CAS process per worker" of a batch
(issue 14), which saves Singular's start-up and the loading of our libraries on every case.

Each script runs as the body of a procedure, so that everything it defines (rings, ideals,
integers) is local and is gone when the procedure returns, and an error leaves only that
procedure (Singular then goes on with the next line).  The libraries a script loads (its
``LIB "...";`` lines) are loaded once, at the top level.  After every script the session
puts back what a script could leave behind at the top level: the options
(``option(redSB)``...), ``printlevel``, ``degBound`` and ``multBound``, and any name other
than a procedure that a script exported to the top level (the libraries' procedures are
top-level names too).  What stays different from a fresh process: the libraries loaded by
earlier scripts are still there (a script that loads a library of the same name from another
file, or from a file changed on disk since, gets a new process), procedures a script exported
stay, and inside the procedure ``voice`` is one higher (which only makes the libraries'
``dbprint`` debug output quieter).  A script whose text the procedure could not hold safely
(a comment, unbalanced braces or quotes) runs in a fresh process instead
(:func:`fits_in_a_procedure`).  ``tests/backends/test_singular_session.py`` checks these on
scripts that fail, time out, change options, swap a library or kill the process.

A time-out kills the kept process (and its process group); the next script starts a new one.
The answer is read exactly as :func:`pipeline.backends.runner.run_script` reads that of a
fresh process: an error line or a missing sentinel is a failure.  One session serves one
thread: :func:`kept_session` gives each thread of a process its own.
"""

from __future__ import annotations

import atexit
import os
import re
import secrets
import selectors
import shutil
import subprocess
import tempfile
import threading
import time

from pipeline.backends.runner import (
    SENTINEL,
    CasCrash,
    CasOutput,
    CasTimeout,
    check_error_lines,
    check_sentinel,
    kill_group,
    limit_cpu,
    parse_tags,
    start_cas,
)

_LIB_LINE = re.compile(r'^LIB "[^"]*";\s*$')
MAX_KEPT_MEMORY = 1 << 30   # bytes of resident memory above which a kept process is not kept:
                            # Singular keeps what a large script allocated

# Sent once to a new process: the top-level state to put back after every script.
_PRELUDE = """intvec flexionOptions = option(get);
ring flexionRing = 0, x, dp;      // degBound and multBound need a ring
int flexionDegBound = degBound;
int flexionMultBound = multBound;
kill flexionRing;
option(set, flexionOptions);
list flexionNames = names(Top);
proc flexionReset()
{
  ring flexionRing = 0, x, dp;    // a ring changes the options: they are set last
  degBound = flexionDegBound;
  multBound = flexionMultBound;
  kill flexionRing;
  printlevel = 0;
  list flexionNow = names(Top);   // inside a procedure this lists its locals too
  int flexionI = 1; int flexionJ; int flexionOld;
  // a script that exported nothing leaves the names as they were, and flexionNow itself
  if (size(flexionNow) == size(flexionNames) + 1) { flexionI = size(flexionNow) + 1; }
  while (flexionI <= size(flexionNow))
  {
    flexionOld = (flexionNow[flexionI][1, 7] == "flexion");
    for (flexionJ = 1; flexionJ <= size(flexionNames) && !flexionOld; flexionJ++)
    {
      flexionOld = (flexionNow[flexionI] == flexionNames[flexionJ]);
    }
    if (!flexionOld)
    {
      if (typeof(`flexionNow[flexionI]`) != "package" && typeof(`flexionNow[flexionI]`) != "proc")
      {
        execute("kill Top::" + flexionNow[flexionI] + ";");
      }
    }
    flexionI++;
  }
  option(set, flexionOptions);
}
flexionNames = names(Top);
"""


def job_text(body: str, end: str) -> str:
    """What the session sends for one script ``body`` (its LIB lines removed): the body as a
    procedure, its call alone on a line (after an error Singular skips the rest of that
    line), the reset, and the line ``end``."""
    return (f"proc flexionJob()\n{{\n{body}print(\"{SENTINEL}\");\n}}\n"
            "flexionJob();\n"
            f"kill flexionJob;\nflexionReset();\nprint(\"{end}\");\n")


def split_libraries(script: str) -> tuple[list[str], str]:
    """The ``LIB "...";`` lines of ``script`` (each once) and the rest of it."""
    lines = script.splitlines()
    libraries = list(dict.fromkeys(ln.strip() for ln in lines if _LIB_LINE.match(ln)))
    return libraries, "".join(ln + "\n" for ln in lines if not _LIB_LINE.match(ln))


def loading_text(libraries: list[str]) -> str:
    """The ``LIB`` lines of libraries not yet loaded, then the new list of top-level names
    to keep (the libraries' procedures are top-level names that the reset must keep)."""
    if not libraries:
        return ""
    return "".join(lib + "\n" for lib in libraries) + "flexionNames = names(Top);\n"


def session_text(scripts: list[str]) -> str:
    """All that a new kept process receives for ``scripts`` run one after another (without
    the end-of-job lines): for timing a raw Singular run of the same work
    (``benchmarks/bench_batch.py``)."""
    text, loaded = _PRELUDE, set()
    for script in scripts:
        libraries, body = split_libraries(script)
        new = [lib for lib in libraries if lib not in loaded]
        loaded.update(new)
        text += loading_text(new) + job_text(body, "@@end-of-job")
    return text


def fits_in_a_procedure(body: str) -> bool:
    """Whether ``body`` can be the body of a procedure as it stands: no comment (a brace in a
    comment would count), no backslash outside strings, strings closed, braces balanced.
    Our generated scripts all pass; a script that does not runs in a fresh process."""
    depth, in_string, k = 0, False, 0
    while k < len(body):
        c = body[k]
        if in_string:
            if c == "\\":
                k += 1
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
        elif c == "/" and body[k + 1:k + 2] in ("/", "*"):
            return False
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth < 0:
                return False
        k += 1
    return depth == 0 and not in_string


class SingularSession:
    """A Singular process that runs one script after another (module docstring).

    ``argv`` starts Singular reading commands from its standard input; ``error_marker`` is
    the prefix of its error lines.  One script at a time: not for sharing between threads.
    """

    def __init__(self, backend: str, argv: list[str], error_marker: str) -> None:
        self.backend = backend
        self.argv = argv
        self.error_marker = error_marker
        self.scripts_run = 0
        self.processes_started = 0
        self._proc: subprocess.Popen | None = None
        self._folder: str | None = None
        self._libraries: dict[str, tuple[str, float | None]] = {}   # file name -> stamp

    @property
    def pid(self) -> int | None:
        """The process id of the kept Singular (``None`` when none runs)."""
        return self._proc.pid if self._alive() else None

    def run(self, script: str, timeout: float) -> CasOutput:
        """Run ``script`` (without the sentinel and ``quit;``) within ``timeout`` seconds of
        wall-clock time; raises the :class:`~pipeline.backends.runner.CasError` a fresh
        process would give."""
        libraries, body = split_libraries(script)
        stamps = {lib: _library_stamp(lib) for lib in libraries}   # line -> (name, stamp)
        if any(self._libraries.get(name, stamp) != stamp for name, stamp in stamps.values()):
            self.close()   # a library of that name from another file, or changed on disk
        prelude = "" if self._alive() else self._start()
        new = [lib for lib in libraries if stamps[lib][0] not in self._libraries]
        end = f"@@end-of-job {secrets.token_hex(8)}"
        started = time.perf_counter()
        out = self._exchange(prelude + loading_text(new) + job_text(body, end), end, timeout)
        seconds = time.perf_counter() - started
        self.scripts_run += 1
        check_error_lines(self.backend, out, self.error_marker)
        check_sentinel(self.backend, out)
        self._libraries.update(stamps[lib] for lib in new)
        if _resident_bytes(self._proc) > MAX_KEPT_MEMORY:
            self.close()
        return CasOutput(parse_tags(out), out, seconds, self.backend)

    def close(self) -> None:
        """Stop the kept process (the next :meth:`run` starts a new one)."""
        proc, self._proc = self._proc, None
        folder, self._folder = self._folder, None
        self._libraries.clear()
        if proc is not None:
            kill_group(proc.pid)
            for pipe in (proc.stdin, proc.stdout):
                try:
                    pipe.close()
                except OSError:
                    pass
            try:
                proc.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                pass
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)

    def _alive(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    def _start(self) -> str:
        """Start a new process (in an empty folder of its own, as a fresh run's); return the
        prelude to send before its first script."""
        self.close()
        self._folder = tempfile.mkdtemp(prefix="flexion-kept-")
        self._proc = start_cas(self.backend, self.argv, stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, bufsize=0,
                               cwd=self._folder)
        os.set_blocking(self._proc.stdin.fileno(), False)
        self.processes_started += 1
        return _PRELUDE

    def _exchange(self, text: str, end: str, timeout: float) -> str:
        """Send ``text``, return what Singular printed before the line ``end``; on a
        time-out, an interruption or the death of the process, the process is stopped."""
        proc = self._proc
        limit_cpu(proc.pid, timeout, kept=True)
        data = memoryview(text.encode())
        received = bytearray()
        marker = end.encode() + b"\n"
        deadline = time.monotonic() + timeout
        try:
            with selectors.DefaultSelector() as sel:
                sel.register(proc.stdout, selectors.EVENT_READ)
                sel.register(proc.stdin, selectors.EVENT_WRITE)
                while True:
                    left = deadline - time.monotonic()
                    if left <= 0:
                        self.close()
                        raise CasTimeout(self.backend, "no answer within the time limit of "
                                         f"{timeout:g} s", received.decode(errors="replace"))
                    for key, _ in sel.select(left):
                        if key.fileobj is proc.stdin:
                            try:
                                data = data[os.write(proc.stdin.fileno(), data[:65536]):]
                            except BlockingIOError:
                                continue
                            if not data:
                                sel.unregister(proc.stdin)
                            continue
                        chunk = os.read(proc.stdout.fileno(), 65536)
                        if not chunk:
                            return self._died(proc, received)
                        searched = max(0, len(received) - len(marker))
                        received += chunk
                        at = received.find(marker, searched)
                        if at >= 0:
                            return received[:at].decode(errors="replace")
        except BrokenPipeError:
            return self._died(proc, received)
        except BaseException:
            self.close()
            raise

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


def _library_stamp(line: str) -> tuple[str, tuple[str, float | None]]:
    """The file name of the library a ``LIB "...";`` line loads, and its stamp: its path and
    modification time (``None`` for one of Singular's own, named without a folder)."""
    path = line.split('"')[1]
    try:
        mtime = os.stat(path).st_mtime if os.sep in path else None
    except OSError:
        mtime = None
    return os.path.basename(path), (path, mtime)


def _resident_bytes(proc: subprocess.Popen | None) -> int:
    """The resident memory of ``proc`` (0 if unknown or gone)."""
    if proc is None:
        return 0
    try:
        with open(f"/proc/{proc.pid}/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


_KEPT: dict[tuple[tuple[str, ...], int], SingularSession] = {}
_KEPT_LOCK = threading.Lock()


def kept_session(backend: str, argv: list[str], error_marker: str) -> SingularSession:
    """The calling thread's kept session for ``argv`` (started by its first script, stopped
    when the process exits)."""
    key = (tuple(argv), threading.get_ident())
    with _KEPT_LOCK:
        session = _KEPT.get(key)
        if session is None:
            session = _KEPT[key] = SingularSession(backend, argv, error_marker)
    return session


@atexit.register
def _close_kept() -> None:
    for session in list(_KEPT.values()):
        session.close()
