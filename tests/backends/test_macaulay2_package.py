"""The Macaulay2 side is the package Flexion (m2scripts/Flexion.m2): its TEST blocks pass
(``check "Flexion"``), and the exact methods load it from the package data."""

from __future__ import annotations

import subprocess

from pipeline.backends.runner import scripts_dir
from tests.conftest import needs_m2


def test_the_package_exports_what_the_drivers_call():
    text = (scripts_dir() / "Flexion.m2").read_text()
    assert 'newPackage("Flexion"' in text and text.count("TEST ///") >= 4
    for name in ("globalMultiplicity", "uResultant", "printTagged", "isolatedBySaturation",
                 "lowestPower"):
        assert f'"{name}"' in text.split("export", 1)[1].split("}", 1)[0]


@needs_m2
def test_package_tests_pass(tmp_path):
    script = tmp_path / "check.m2"
    script.write_text(f'path = prepend("{scripts_dir()}/", path);\ncheck "Flexion";\n')
    out = subprocess.run(["M2", "--script", str(script)], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path)
    assert out.returncode == 0, (out.stdout + out.stderr)[-3000:]
