"""Deadlines of batch cases: a case still running at its deadline
(:meth:`~pipeline.batch.jobfile.Job.deadline_of`) is stuck outside every time limit (a loop
in Python, a limit not honoured); the batch records it as an error and frees its worker.

How the client knows when a case started: the task announces its start as an event of
:data:`STARTED_TOPIC` (``log_event``, no round trip), and the client notes the time it
received it (its own monotonic clock, so that a scheduler on another machine with another
clock changes nothing).  How a worker is freed: a restart by its nanny, during which a
worker plugin kills its CAS processes (none runs on without the thread that waited for it);
a worker without a nanny cannot be restarted, so only its CAS processes are killed and the
stuck Python thread keeps that worker busy (the row says so).
"""

from __future__ import annotations

import threading
import time
from typing import Any, Callable

STARTED_TOPIC = "flexion-case-started"
RESTART_WAIT = 60.0   # seconds to wait for a worker's restart


def announce_start(key: str) -> None:
    """In a batch worker: tell the client that task ``key`` starts now (nothing outside a
    worker)."""
    try:
        from distributed import get_worker

        worker = get_worker()
    except ValueError:  # not in a worker (a test calling the task directly)
        return
    worker.log_event(STARTED_TOPIC, {"key": key, "worker": worker.address})


class StartTimes:
    """The client's record of when each watched task started and on which worker: a handler
    of the events of :data:`STARTED_TOPIC` (called in the client's event loop)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._watched: set[str] = set()
        self._started: dict[str, tuple[float, str]] = {}

    def watch(self, key: str) -> None:
        with self._lock:
            self._watched.add(key)

    def forget(self, key: str) -> None:
        """Stop watching ``key`` (its result came); a late event of it is ignored."""
        with self._lock:
            self._watched.discard(key)
            self._started.pop(key, None)

    def __call__(self, event: tuple[float, dict]) -> None:
        _, message = event
        with self._lock:
            if message["key"] in self._watched:   # a retried task starts its clock again
                self._started[message["key"]] = (time.monotonic(), message["worker"])

    def overdue(self, deadline: Callable[[str], float]) -> list[tuple[str, float, str]]:
        """(key, seconds running, worker) of the watched tasks that have run longer than
        their deadline (``deadline``: key -> seconds)."""
        now = time.monotonic()
        with self._lock:
            started = list(self._started.items())
        return [(key, now - since, worker) for key, (since, worker) in started
                if now - since > deadline(key)]


def stop_cas_plugin() -> Any:
    """A worker plugin that kills the worker's CAS processes when the worker closes (a
    restart at a deadline included).  Registering the plugin again (a second batch on the
    same cluster) also calls ``teardown`` of the old one; the worker is not closing then, so
    nothing is killed."""
    from distributed import WorkerPlugin
    from distributed.core import Status

    from pipeline.backends.runner import kill_running_cas

    class StopCasOnClose(WorkerPlugin):
        name = "flexion-stop-cas"

        def teardown(self, worker: Any) -> None:
            if worker.status in (Status.closing, Status.closed, Status.closing_gracefully):
                kill_running_cas()

    return StopCasOnClose()


def free_worker(client: Any, worker: str) -> str:
    """Restart ``worker`` (its CAS processes killed on the way); without a nanny only kill
    its CAS processes.  Returns what was done, for the row's message."""
    from pipeline.backends.runner import kill_running_cas

    try:
        status = client.restart_workers([worker], timeout=RESTART_WAIT, raise_for_error=False)
        if status.get(worker) == "OK":
            return "its worker was restarted"
    except Exception:  # noqa: BLE001 - "requires a nanny" and the like
        pass
    try:
        client.run(kill_running_cas, workers=[worker])
    except Exception:  # noqa: BLE001 - the worker is gone: nothing of it runs on
        return "its worker could not be restarted and did not answer"
    return ("its worker could not be restarted (no nanny): its CAS processes were killed, "
            "and the stuck case keeps that worker busy")
