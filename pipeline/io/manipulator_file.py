"""Reading and validating 3-RPR manipulator files (TOML).

Keys: ``name``, ``source``, ``description``; ``base`` (three points M_i = [A_i, B_i] in the
fixed frame), ``platform`` (three points m_i = [a_i, b_i] in the moving frame), optional ``pose``
(Blaschke–Grünwald parameters [q0, q1, q2, q3], a projective point with q0, q1 not both
0; with q0^2 + q1^2 = 1 the system is the seed's c_1..c_4, else the chart system) or instead
``rotation`` [cos phi, sin phi] and ``position`` [t_x, t_y] of the motion m -> R(phi) m + t, optional
``legs`` (the leg lengths [r1, r2, r3], which must be those of the pose).  Numbers are exact
as in framework files (integers, fractions, decimals, ``sqrt``).  With ``parameters`` (names)
the coordinates may be polynomials in them, and the file is a family of designs without a
pose (for the shakiness hierarchy of generic members).  See ``docs/files.md``,
"3-RPR manipulator files", and ``docs/background.md``, "3-RPR manipulators".

>>> man = manipulator_from_dict({"name": "seed 001", "base": [[0, 0], [3, 0], [1, 3]],
...                              "platform": [[0, 0], [1, 0], [2, 1]], "pose": [1, 0, 0, 0]})
>>> [x.format(["a"]) for x in man.legs2]  # |m_i - M_i|^2 at the identity pose
['0', '4', '5']
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from pipeline.algebra.expr import sqrt_nodes
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.poly import Poly
from pipeline.errors import DefinitionError, ExpressionError
from pipeline.io.expectation import read_expectation
from pipeline.io.values import (
    check_header,
    coordinate_tree,
    field_value,
    parameter_names,
    plain_data,
    polynomial_tree,
    pose_keys,
    read_toml,
)
from pipeline.manipulators.model import Manipulator
from pipeline.manipulators.system import pose_parameters, squared_leg_lengths

TOP_KEYS = {"name", "source", "description", "base", "platform", "pose", "legs", "expect",
            "expect_bar_joint", "expect_hierarchy", "rotation", "position", "parameters"}


def load_manipulator(path: str | Path) -> Manipulator:
    """Read and validate a 3-RPR manipulator file."""
    return manipulator_from_dict(read_toml(path), str(path))


def _list(file: str, where: str, value: Any, n: int) -> list:
    if not isinstance(value, list) or len(value) != n:
        raise DefinitionError(file, where, f"expected a list of {n} entries")
    return value


def _pose_from_motion(file: str, fld, value: dict[str, Any]) -> tuple:
    """(q0 : q1 : q2 : q3) of the motion m -> R(phi) m + t: (q0 : q1) = (1 + cos phi : sin phi)
    = (cos(phi/2) : sin(phi/2)), or (0 : 1) for phi = pi, and q2 = (q1 t_x - q0 t_y)/2,
    q3 = (q0 t_x + q1 t_y)/2, which hold for every multiple of (q0, q1)
    (:func:`pipeline.manipulators.system.pose_parameters`)."""
    c, s = value["rotation[0]"], value["rotation[1]"]
    if not fld.is_zero(c * c + s * s - 1):
        raise DefinitionError(file, "rotation", "[cos phi, sin phi] must satisfy "
                                                "cos^2 + sin^2 = 1 exactly")
    q0, q1 = (c + 1, s) if not fld.is_zero(c + 1) else (Poly(1), Poly.const(1, 1))
    return pose_parameters(q0, q1, value["position[0]"], value["position[1]"], fld)


POSE_KEYS = ("pose", "rotation", "position", "legs", "expect", "expect_bar_joint",
             "expect_hierarchy")


def _parametric_design(file: str, name: str, data: dict[str, Any],
                       params: tuple[str, ...]) -> Manipulator:
    """A design whose coordinates are polynomials in the symbolic ``params`` (rational
    coefficients): its shakiness hierarchy holds for generic values.  It has no pose: the
    flexion order and the bar-joint model need numbers."""
    for key in POSE_KEYS:
        if key in data:
            raise DefinitionError(file, key, "a design with symbolic parameters has no pose or "
                                             "published values: its hierarchy is computed for "
                                             "generic values of the parameters")
    names = {p: i + 1 for i, p in enumerate(params)}
    fld, radicals = radical_field([], 1 + len(params))
    value = {}
    for key in ("base", "platform"):
        for i, p in enumerate(_list(file, key, data.get(key), 3)):
            for k, v in enumerate(_list(file, f"{key}[{i}]", p, 2)):
                where = f"{key}[{i}][{k}]"
                tree = (polynomial_tree(file, where, v, set(params),
                                        f"the parameters are {', '.join(params)}")
                        if isinstance(v, str) else coordinate_tree(file, where, v))
                if sqrt_nodes(tree):
                    raise DefinitionError(file, where, "sqrt together with symbolic parameters "
                                                       "is not supported: use rationals")
                value[where] = field_value(file, where, tree, radicals, fld, names,
                                           1 + len(params), "parameters")
    point = lambda key, i: (value[f"{key}[{i}][0]"], value[f"{key}[{i}][1]"])  # noqa: E731
    return Manipulator(file, name, tuple(point("base", i) for i in range(3)),
                       tuple(point("platform", i) for i in range(3)), fld, None, None,
                       data.get("source", ""), data.get("description", ""), parameters=params)


def manipulator_from_dict(data: dict[str, Any], file: str = "<input>") -> Manipulator:
    """The model of a manipulator file's data (module docstring), with that data kept."""
    return replace(_manipulator(data, file), definition=plain_data(data))


def _manipulator(data: dict[str, Any], file: str) -> Manipulator:
    name = check_header(file, data, TOP_KEYS)
    params = parameter_names(file, data.get("parameters"), r"q[0-3]",
                             "q0, q1, q2, q3 are the pose coordinates of the output")
    if params:
        return _parametric_design(file, name, data, params)
    trees: dict[str, Any] = {}
    for key in ("base", "platform"):
        for i, p in enumerate(_list(file, key, data.get(key), 3)):
            for k, v in enumerate(_list(file, f"{key}[{i}]", p, 2)):
                trees[f"{key}[{i}][{k}]"] = coordinate_tree(file, f"{key}[{i}][{k}]", v)
    has_pose = pose_keys(file, data, ("rotation", "[cos phi, sin phi]"),
                         ("position", "[t_x, t_y]"), ("pose", "[q0, q1, q2, q3]"))
    if "legs" in data and not has_pose:
        raise DefinitionError(file, "legs", "leg lengths are checked against a pose: give the "
                                            "pose [q0, q1, q2, q3] too")
    for key, n in (("rotation", 2), ("position", 2), ("pose", 4), ("legs", 3)):
        if key in data:
            for i, v in enumerate(_list(file, key, data[key], n)):
                trees[f"{key}[{i}]"] = coordinate_tree(file, f"{key}[{i}]", v)
    try:
        fld, radicals = radical_field([n for t in trees.values() for n in sqrt_nodes(t)], 1)
    except ExpressionError as e:
        raise DefinitionError(file, "base", str(e)) from None
    value = {where: field_value(file, where, t, radicals, fld) for where, t in trees.items()}
    point = lambda key, i: (value[f"{key}[{i}][0]"], value[f"{key}[{i}][1]"])  # noqa: E731
    man = Manipulator(file, name, tuple(point("base", i) for i in range(3)),
                      tuple(point("platform", i) for i in range(3)), fld, None, None,
                      data.get("source", ""), data.get("description", ""),
                      read_expectation(file, data.get("expect")),
                      read_expectation(file, data.get("expect_bar_joint"), "expect_bar_joint"))
    for key, expected in (("expect", man.expect), ("expect_bar_joint", man.expect_bar_joint)):
        if expected is not None and not has_pose:
            raise DefinitionError(file, key, "a published flexion order needs the pose")
    if not has_pose:
        return man
    if "pose" in data:
        pose = tuple(value[f"pose[{i}]"] for i in range(4))
    else:
        pose = _pose_from_motion(file, fld, value)
    if fld.is_zero(pose[0] * pose[0] + pose[1] * pose[1]):
        raise DefinitionError(file, "pose", "q0 and q1 are both 0: the line q0 = q1 = 0 of "
                                            "P^3 is no pose of the platform")
    measured = squared_leg_lengths(man, pose)
    if "legs" in data:
        for i in range(3):
            r = value[f"legs[{i}]"]
            if fld.approx_value(r) < 0 or not fld.is_zero(r * r - measured[i]):
                raise DefinitionError(file, f"legs[{i}]", "is not the length of leg "
                                      f"{i + 1} at the pose (its square there is "
                                      f"{measured[i].format(['a'])})")
    return replace(man, pose=pose, legs2=measured)
