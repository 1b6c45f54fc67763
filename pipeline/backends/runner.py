"""Running a computer algebra system as a subprocess: script -> run with a wall-clock
limit -> tagged output -> typed result or typed error.

Scripts print result lines ``@@key value`` and, as their last statement, the sentinel
``@@done``.  A run without the sentinel failed, whatever the exit code says (Singular keeps
exit code 0 after an error; docs/backends.md, "Singular").
"""

from __future__ import annotations

import os
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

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

    def one(self, key: str) -> str:
        values = self.tags.get(key)
        if not values:
            raise KeyError(key)
        return values[-1]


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


def run_script(backend: str, argv: list[str], script: str, suffix: str, timeout: float,
               error_marker: str | None = None) -> CasOutput:
    """Write ``script`` to a temporary file, run ``argv + [file]`` with a wall-clock limit.

    ``error_marker``: a line prefix by which the program reports errors on stdout.
    Raises a :class:`CasError` subclass on every failure.
    """
    with tempfile.TemporaryDirectory(prefix="flexion-") as tmp:
        path = Path(tmp) / f"job{suffix}"
        path.write_text(script)
        start = time.perf_counter()
        try:
            proc = subprocess.Popen(argv + [str(path)], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, cwd=tmp,
                                    start_new_session=True)
        except FileNotFoundError:
            raise CasNotFound(backend, f"{argv[0]} is not installed (run scripts/setup.sh)") from None
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill_group(proc)
            out, err = proc.communicate()
            raise CasTimeout(backend, f"no answer within the time limit of {timeout:g} s",
                             out) from None
        seconds = time.perf_counter() - start
    if error_marker is not None:
        errors = [ln for ln in out.splitlines() if ln.startswith(error_marker)]
        if errors:
            raise CasScriptError(backend, "reported an error: " + " | ".join(
                e.strip() for e in errors[:3]), out + err)
    if proc.returncode < 0:
        raise CasCrash(backend, f"killed by signal {-proc.returncode}", out + err)
    if proc.returncode != 0:
        first = next((ln for ln in err.splitlines() if ln.strip()), "no message")
        raise CasScriptError(backend, f"exit status {proc.returncode}: {first.strip()}", out + err)
    if SENTINEL not in out.split():
        raise CasCrash(backend, "stopped before the end of the script (no sentinel)", out + err)
    return CasOutput(parse_tags(out), out, seconds)


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
