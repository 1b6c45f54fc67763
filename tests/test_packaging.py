"""What `pip install .` installs: every package folder, and the CAS libraries as package data,
so that an installed `flexion` (not only a source checkout) runs the exact methods."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib

import pytest

from tests.conftest import DATA, REPO, needs_singular


def test_every_package_folder_is_installed():
    config = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    folders = {".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "pipeline").rglob("__init__.py")}
    assert folders | {"pipeline.m2scripts"} == listed
    assert config["package-dir"]["pipeline.m2scripts"] == "m2scripts"


def test_version_and_module_entry_point():
    import pipeline

    out = subprocess.run([sys.executable, "-m", "pipeline", "--version"], capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == f"flexion {pipeline.__version__}"


@pytest.mark.slow
@needs_singular
def test_installed_copy_finds_its_libraries(tmp_path):
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                    str(target), str(REPO)], check=True, capture_output=True)
    assert (target / "pipeline" / "m2scripts" / "flexion_local.lib").is_file()
    env = dict(os.environ, PYTHONPATH=str(target))
    env.pop("FLEXION_M2SCRIPTS", None)
    where = subprocess.run([sys.executable, "-c", "import pipeline.backends.runner as r; "
                            "print(r.__file__); print(r.scripts_dir())"], cwd=tmp_path, env=env,
                           capture_output=True, text=True, check=True).stdout.split()
    assert where == [str(target / "pipeline" / "backends" / "runner.py"),
                     str(target / "pipeline" / "m2scripts")]
    out = subprocess.run([sys.executable, "-m", "pipeline", "order", "--json",
                          str(DATA / "flat_triangle.toml")], cwd=tmp_path, env=env,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert '"flexion_order": 1' in out.stdout
