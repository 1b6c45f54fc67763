"""Progress of a batch on stderr: a bar (cases done, failed, estimated time left) on a
terminal, one plain line per finished case otherwise, nothing with ``quiet``."""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

MODES = ("bar", "lines", "quiet")


def progress_mode(quiet: bool, stream: TextIO | None = None) -> str:
    """``quiet``, else ``bar`` on a terminal (``stream``, default stderr), else ``lines``."""
    if quiet:
        return "quiet"
    return "bar" if (stream or sys.stderr).isatty() else "lines"


class BatchProgress:
    """Reports ``start(total, skipped)``, ``advance(row, failed)`` per result, ``stop()``."""

    def __init__(self, mode: str, stream: TextIO | None = None) -> None:
        if mode not in MODES:
            raise ValueError(f"mode: one of {', '.join(MODES)}, got {mode!r}")
        self.mode, self.stream = mode, stream or sys.stderr
        self.total = self.done = self.failed = 0
        self._started = 0.0
        self._bar: Any = None
        self._task: Any = None

    def eta(self) -> float | None:
        """Seconds left at the mean rate so far (None before the first result)."""
        if not self.done:
            return None
        rate = (time.perf_counter() - self._started) / self.done
        return rate * (self.total - self.done)

    def start(self, total: int, skipped: int) -> None:
        self.total, self._started = total, time.perf_counter()
        if self.mode == "lines":
            print(f"batch: {total} to compute, {skipped} already in the store", file=self.stream,
                  flush=True)
        elif self.mode == "bar":
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeRemainingColumn,
            )

            self._bar = Progress(TextColumn("batch"), BarColumn(), MofNCompleteColumn(),
                                 TextColumn("failed {task.fields[failed]}"),
                                 TimeRemainingColumn(), console=Console(file=self.stream))
            self._task = self._bar.add_task("batch", total=total, failed=0)
            self._bar.start()

    def advance(self, row: dict[str, Any], failed: bool) -> None:
        self.done += 1
        self.failed += int(failed)
        if self.mode == "lines":
            eta = self.eta()
            print(f"[{self.done}/{self.total}] {row['case_id']} {row['analysis']}: "
                  f"{row['status']} ({row['seconds']:.2f} s); failed {self.failed}"
                  + (f"; about {eta:.0f} s left" if eta is not None else ""),
                  file=self.stream, flush=True)
        elif self.mode == "bar":
            self._bar.update(self._task, advance=1, failed=self.failed)

    def stop(self) -> None:
        if self._bar is not None:
            self._bar.stop()
