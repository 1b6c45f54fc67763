"""The 3-RPR of flexion order 23 (docs/flexion23.md): seed 001 publishes multiplicity 6 for
the bar-plate configuration with all six anchor points on one line and 24 for its bar-joint
form.  The values come from the seed; the base points are reconstructed (docs/flexion23.md)."""

from __future__ import annotations

import pytest

from pipeline.api import flexion_order, load
from tests.conftest import REPO, needs_m2, needs_singular

BAR_PLATE = REPO / "data" / "manipulators" / "flexion23_bar_plate.toml"
BAR_JOINT = REPO / "data" / "frameworks" / "rpr_flexion23_bar_joint.toml"


@needs_singular
def test_bar_plate_configuration_is_sixfold_exactly_and_numerically():
    res = flexion_order(load(BAR_PLATE), ("local", "dual"), timeout=60)
    assert {m.method: m.multiplicity for m in res.methods} == {"local": 6, "dual": 6}
    assert res.field.startswith("Q(a)")          # exact number-field arithmetic


def test_bar_joint_configuration_is_24fold_by_the_dual_space():
    (m,) = flexion_order(load(BAR_JOINT), ("dual",), timeout=60).methods
    assert m.multiplicity == 24 and m.flexion_order == 23


@pytest.mark.slow
@needs_m2
def test_bar_joint_configuration_is_24fold_exactly():
    # Macaulay2's primary decomposition over Q with a as a variable (about 110 s): the
    # component through X, counted over its 4 conjugates
    (m,) = flexion_order(load(BAR_JOINT), ("global-m2",), timeout=600).methods
    assert m.status == "ok" and m.multiplicity == 24
