"""SIGINT and SIGTERM end ``flexion`` with one line and kill its CAS: no process of the CAS's
process group survives, no temporary folder remains (a long Singular and a long Macaulay2
run: the global methods on nested flat triangles of depth 5, which take minutes)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pipeline.frameworks.families import nested_flat_triangles
from tests.conftest import REPO, needs_m2, needs_singular


def _toml(data: dict) -> str:
    lines = [f'name = "{data["name"]}"', f"dimension = {data['dimension']}",
             "bars = [" + ", ".join(f'["{a}", "{b}"]' for a, b in data["bars"]) + "]",
             "[points]"]
    lines += [f"{p} = [{', '.join(repr(str(c)) if isinstance(c, str) else str(c) for c in xy)}]"
              .replace("'", '"') for p, xy in data["points"].items()]
    return "\n".join(lines) + "\n"


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True)
    return [int(x) for x in out.stdout.split()]


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.parametrize("method, signum, status", [
    pytest.param("global", signal.SIGTERM, 143, marks=needs_singular),
    pytest.param("global", signal.SIGINT, 130, marks=needs_singular),
    pytest.param("global-m2", signal.SIGTERM, 143, marks=needs_m2),
    pytest.param("global-m2", signal.SIGINT, 130, marks=needs_m2),
])
def test_a_signal_stops_the_cas_and_cleans_up(tmp_path, method, signum, status):
    case = tmp_path / "nested5.toml"
    case.write_text(_toml(nested_flat_triangles(5)))
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    env = dict(os.environ, TMPDIR=str(tmpdir), PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-m", "pipeline", "order", str(case), "--method",
                             method, "--timeout", "600", "--no-peel"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path)
    try:
        deadline = time.time() + 60
        children: list[int] = []
        while not children and time.time() < deadline and proc.poll() is None:
            time.sleep(0.2)
            children = _children(proc.pid)
        assert children, "the CAS did not start"
        time.sleep(1.0)  # let it compute
        pgid = os.getpgid(children[0])
        assert pgid != os.getpgid(proc.pid)  # the CAS has its own session
        proc.send_signal(signum)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == status
    assert len(err.strip().splitlines()) == 1 and "the CAS processes were stopped" in err, err
    time.sleep(0.5)
    assert not _group_alive(pgid)
    assert not [p for p in Path(tmpdir).iterdir() if p.name.startswith("flexion-")]
