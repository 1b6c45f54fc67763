"""The cross-checks of issue 3 against published values and independent facts: the
U-resultant route, the homotopy perturbation count, the dual space, the nested flat
triangles (multiplicity 2^depth), and configurations known only to 1e-9.  Every method runs
on the whole system (``peel=False``): the Henneberg peel has its own tests
(tests/frameworks/test_peel.py)."""

from __future__ import annotations

import functools
import random

import pytest

from pipeline.algebra.field import QQ
from pipeline.api import flexion_order
from pipeline.backends import macaulay2
from pipeline.frameworks.families import nested_flat_triangles
from pipeline.io.framework_file import framework_from_dict, load_framework
from pipeline.io.values import read_toml
from pipeline.methods.registry import METHODS
from pipeline.methods.results import INF
from pipeline.reports.regression import reference_files
from tests.conftest import DATA, needs_m2, needs_singular, some_slow

# every reference file except the known slow cases ([expect] timeout: some methods need
# minutes there; tests/methods/test_flexion23.py covers them)
FILES = sorted(p.name for p in reference_files(DATA) if "timeout" not in
               read_toml(p).get("expect", {}))


def _check_against_published(m, expect):
    if expect.flexion_order == INF:
        assert m.infinite, (m.status, m.message)
    else:
        assert m.status == "ok", m.message
        assert m.multiplicity == expect.flexion_order + 1


# files on which a method takes 15 to 30 s (some_slow's rule): the main job checks them with
# these methods in --all-methods, ./dev test-slow runs them live; double_watt_guided and
# double_watt_free stay live (the one shares its run with the vanishing-resultant test)
SLOW_URESULTANT = {"double_watt_cusp_guided.toml", "double_watt_cusp_free.toml"}
SLOW_NUMERIC = {"double_watt_cusp_free.toml", "double_watt_free.toml"}


@functools.cache
def _uresultant_of(name: str):
    """The uresultant method's answer on the whole system of ``name`` (one run per file for
    the tests of this module)."""
    (m,) = flexion_order(load_framework(DATA / name), ("uresultant",), timeout=200,
                         peel=False).methods
    return m


@needs_singular
@needs_m2
@pytest.mark.parametrize("name", some_slow(FILES, SLOW_URESULTANT))
def test_uresultant_route(name):
    fw = load_framework(DATA / name)
    m = _uresultant_of(name)
    if fw.expect.flexion_order == INF:
        # no 0-dimensional component through X: the route must say so, not answer
        assert m.status == "not-applicable" and not m.answered
        assert any("vanishes at X" in e for e in m.evidence)
    else:
        _check_against_published(m, fw.expect)


@needs_singular
def test_plain_u_resultant_of_a_distance_system_is_detected_as_zero():
    # docs/backends.md, "Macaulay2": the homogenised distance system meets infinity in a
    # positive-dimensional set of isotropic configurations, so the classical U-resultant of
    # the whole system vanishes identically; it must be reported, never read.
    m = _uresultant_of("double_watt_guided.toml")
    assert "vanishes identically" in m.evidence[0]


@needs_m2
def test_generalised_characteristic_polynomial_when_the_resultant_vanishes():
    # G = ((y2-1) y1^2, (y2-1) y2^2) contains the line y2 = 1, so its U-resultant is 0; at
    # the origin y2 - 1 is a unit, the local ring is K[y]/(y1^2, y2^2) of length 4.
    gens = ("(y(2)-1)*y(1)^2", "(y(2)-1)*y(2)^2")
    answers, _, _ = macaulay2.u_resultant(gens, QQ, [[3, 7]], (1, 2), 120)
    assert [a.zero for a in answers] == [True, True]
    assert [a.route for a in answers] == ["gcp", "gcp"]
    assert [a.exponent for a in answers] == [4, 4]


@pytest.mark.parametrize("name", some_slow(FILES, SLOW_NUMERIC))
def test_perturbation_count_and_real_branch(name):
    fw = load_framework(DATA / name)
    (m,) = flexion_order(fw, ("numeric",), timeout=200, peel=False).methods
    _check_against_published(m, fw.expect)
    if fw.expect.flexion_order == INF:
        # every flexible reference file moves in the real plane (a four-bar; the double-Watt
        # without guidance, seed 001)
        assert m.real_branch == "real flex"


@pytest.mark.parametrize("name", FILES)
def test_dual_space(name):
    fw = load_framework(DATA / name)
    (m,) = flexion_order(fw, ("dual",), timeout=60, peel=False).methods
    if fw.expect.flexion_order == INF:
        # the dual space cannot decide infinity and must not guess: it says that D did not
        # stabilise (a crash or a time-out would be another status)
        assert m.status == "not-decided" and m.multiplicity is None and not m.infinite, \
            (m.status, m.message)
        assert "did not stabilise" in m.message, m.message
    else:
        _check_against_published(m, fw.expect)


SLOW_NESTED = {(4, "global-m2"), (4, "uresultant"), (3, "numeric")}


@pytest.mark.parametrize("depth,method", [
    pytest.param(d, m, marks=[pytest.mark.slow] if (d, m) in SLOW_NESTED else [])
    for d in (1, 2, 3, 4) for m in METHODS if (d, m) != (4, "numeric")])
def test_nested_flat_triangles(depth, method):
    fw = framework_from_dict(nested_flat_triangles(depth))
    (m,) = flexion_order(fw, (method,), timeout=300, peel=False).methods
    assert m.status == "ok", m.message
    assert m.multiplicity == 2 ** depth


@pytest.mark.slow
def test_perturbation_count_does_not_miscount_depth_4():
    # At depth 4 the perturbation of level j moves C_j by about eps^(1/2), which breaks the
    # tangency of level j + 1 by that much: the roots spread like eps^(1/16), 0.4 at
    # eps = 1e-6, so double precision cannot isolate the cluster (homotopy.py, "Choice of
    # eps").  The method must then say it could not decide, never give another count.
    fw = framework_from_dict(nested_flat_triangles(4))
    (m,) = flexion_order(fw, ("numeric",), timeout=300, peel=False).methods
    # named "does not miscount": it must answer 16 or say it could not decide, within its
    # generous limit (a time-out would leave the claim untested)
    assert m.status in ("ok", "not-decided"), (m.status, m.message)
    assert m.status != "ok" or m.multiplicity == 16, m.multiplicity


def _perturbed(name: str, size: float, seed: int = 7) -> dict:
    """The reference file's data with every coordinate moved by a random amount of ``size``
    and ``accuracy = size``."""
    import tomllib

    data = tomllib.loads((DATA / name).read_text())
    rnd = random.Random(seed)
    data["points"] = {p: [float(c) + rnd.uniform(-size, size) for c in xy]
                      for p, xy in data["points"].items()}
    data["accuracy"] = size
    data.pop("expect")
    return data


@pytest.mark.parametrize("name,mult", [("double_watt_guided.toml", 6),
                                       ("double_watt_cusp_guided.toml", 7),
                                       ("flat_triangle.toml", 2)])
def test_configuration_known_to_1e_9(name, mult):
    fw = framework_from_dict(_perturbed(name, 1e-9), f"perturbed {name}")
    res = flexion_order(fw, METHODS[:4] + ("dual",), timeout=60, peel=False)
    by = {m.method: m for m in res.methods}
    assert by["dual"].status == "ok" and by["dual"].multiplicity == mult, by["dual"].evidence
    for exact in METHODS[:4]:
        assert by[exact].status == "not-applicable" and "approximate" in by[exact].message


def test_accuracy_is_validated(write_toml, run_cli):
    f = write_toml('''
        name = "x"
        dimension = 2
        accuracy = "2"
        bars = [["A", "B"]]
        [points]
        A = [0, 0]
        B = [1, 0]
        ''')
    code, _, err = run_cli("order", f, "--method", "dual")
    assert code == 2 and "accuracy" in err and str(f) in err
