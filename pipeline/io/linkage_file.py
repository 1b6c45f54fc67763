"""Reading and validating linkage definition files (TOML), seed 000.

A linkage is a set of bodies joined by 1-DOF lower-pair joints.  Each joint is given by its
screw coordinates ``Y = (e; p x e + h e)`` at the reference configuration ``q = 0`` (angular
part first, seed 000 L741), either directly (``screw = [e1, e2, e3, v1, v2, v3]``) or from its
``type`` (``revolute``, ``prismatic``, ``helical``), ``axis`` e, a ``point`` p on the axis and
the ``pitch`` h, and by the two bodies it joins (``between = ["A", "B"]``: the joint variable
measures the motion of B relative to A).  A serial chain may give body-fixed screws instead
(seed 000 L864-L898): with ``frame = {offset = r, rotation = R}`` on every joint, the screw is
``^jX_j`` in the frame of body j, ``B_j = (R, r)`` is that frame's reference configuration
relative to the previous body's frame, and the spatial screw is ``Y_j = Ad_(A_j) ^jX_j`` with
``A_j = B_1 ... B_j``.  Numbers are exact as in framework files (integers,
fractions, decimals, ``sqrt``).  See ``docs/commands.md``, "Linkages".
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pipeline.algebra.expr import Node, names_in, parse, sqrt_nodes, walk
from pipeline.algebra.field import Field
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.poly import Poly
from pipeline.errors import DefinitionError, ExpressionError
from pipeline.io.values import (
    check_header,
    coordinate_tree,
    field_value,
    is_name,
    parameter_names,
    plain_data,
    polynomial_tree,
    read_toml,
)
from pipeline.linkages.body_fixed import is_rotation, joint_screw, spatial_screws
from pipeline.linkages.model import SINGULARITY_FLAGS, Linkage, LinkageExpectation, PublishedCone

TOP_KEYS = {"name", "source", "description", "joints", "expect", "kinematics", "parameters"}
KINEMATICS_KEYS = {"input", "output", "ground"}
JOINT_KEYS = {"name", "screw", "type", "axis", "point", "pitch", "between", "frame"}
FRAME_KEYS = {"offset", "rotation"}
JOINT_TYPES = ("revolute", "prismatic", "helical")
EXPECT_KEYS = {"delta_diff", "delta_loc", "shaky_order", "cones", "source", "note",
               "input_singularity", "output_singularity", "c_space_singularity",
               "kinematic_singularity"}


def _fail(file: str, where: str, problem: str) -> DefinitionError:
    return DefinitionError(file, where, problem)


def load_linkage(path: str | Path) -> Linkage:
    """Read and validate a linkage definition file."""
    return linkage_from_dict(read_toml(path), str(path))


def _vector(file: str, where: str, value: Any, length: int,
            parameters: tuple[str, ...] = ()) -> list[Node]:
    if not isinstance(value, list) or len(value) != length:
        raise _fail(file, where, f"expected a list of {length} numbers")
    return [_number_tree(file, f"{where}[{k}]", v, parameters) for k, v in enumerate(value)]


def _number_tree(file: str, where: str, value: Any, parameters: tuple[str, ...]) -> Node:
    """An exact number, or with ``parameters`` a polynomial in them (a string)."""
    if not parameters or not isinstance(value, str):
        return coordinate_tree(file, where, value)
    return polynomial_tree(file, where, value, set(parameters),
                           f"the parameters are {', '.join(parameters)}")


def linkage_from_dict(data: dict[str, Any], file: str = "<input>") -> Linkage:
    """Validate parsed TOML data (see :func:`load_linkage`)."""
    name = check_header(file, data, TOP_KEYS)
    params = parameter_names(file, data.get("parameters"), r"x\d+",
                             "x1, x2, ... are the joint rates")
    joints = data.get("joints")
    if not isinstance(joints, list) or not joints:
        raise _fail(file, "joints", "missing or empty list of [[joints]] tables")
    entries = [_joint_entry(file, k, jt, params) for k, jt in enumerate(joints)]
    names = [e["name"] for e in entries]
    for k, n in enumerate(names):
        if n in names[:k]:
            raise _fail(file, f"joints[{k}].name", f"duplicate joint name {n!r}")
    betweens = [e["between"] for e in entries]
    trees = [e["trees"] for e in entries]
    frames = [e["frame"] for e in entries]
    expect_raw = data.get("expect")
    cone_trees = _cone_trees(file, expect_raw, len(joints), params)

    radicals = [r for t in trees for vec in t.values() for node in vec for r in sqrt_nodes(node)]
    radicals += [r for f in frames if f for node in f["offset"] + sum(f["rotation"], [])
                 for r in sqrt_nodes(node)]
    radicals += [r for _, comps in cone_trees for comp in comps for _, node in comp
                 for r in sqrt_nodes(node)]
    try:
        fld, values = radical_field(radicals, 1 + len(params))
    except ExpressionError as e:
        raise _fail(file, "joints", str(e)) from None

    def value(where: str, node: Node) -> Poly:
        return _parameter_value(file, where, node, values, fld, params)

    screws = [_joint_screw(file, f"joints[{k}]", t, value, fld) for k, t in enumerate(trees)]
    if any(f is not None for f in frames):
        screws = _spatial_from_body_fixed(file, frames, betweens, screws, value, fld)
    _check_connected(file, betweens)
    expect = _expectation(file, expect_raw, cone_trees)
    inputs, output, ground = _kinematics(file, data.get("kinematics"), names, betweens)
    return Linkage(file, name, tuple(names), tuple(screws), tuple(betweens), fld, values, expect,
                   data.get("source", ""), data.get("description", ""), inputs, output, ground,
                   params, plain_data(data))


def _check_connected(file: str, betweens: list[tuple[str, str]]) -> None:
    """The joints must connect all bodies (union-find over the pairs ``between``)."""
    parent: dict[str, str] = {}

    def root(b: str) -> str:
        while parent.setdefault(b, b) != b:
            parent[b] = parent[parent[b]]
            b = parent[b]
        return b

    for a, b in betweens:
        parent[root(a)] = root(b)
    if len({root(b) for b in list(parent)}) > 1:
        raise _fail(file, "joints", "the bodies do not form one connected linkage")


def _joint_entry(file: str, k: int, jt: Any, params: tuple[str, ...]) -> dict[str, Any]:
    """One ``[[joints]]`` table: its name, the two bodies it joins, the parsed screw data
    (``screw``, or ``type`` with ``axis``, ``point``, ``pitch``) and its ``frame`` if any."""
    where = f"joints[{k}]"
    if not isinstance(jt, dict):
        raise _fail(file, where, "must be a table")
    bad = sorted(set(jt) - JOINT_KEYS)
    if bad:
        raise _fail(file, f"{where}.{bad[0]}", f"unknown key (allowed: {', '.join(sorted(JOINT_KEYS))})")
    jname = jt.get("name", str(k + 1))
    if not isinstance(jname, str) or not jname.strip():
        raise _fail(file, f"{where}.name", "must be a non-empty string")
    if not all(c.isprintable() for c in jname):
        raise _fail(file, f"{where}.name", "contains control characters (a newline, a "
                                           "terminal escape)")
    pair = jt.get("between")
    if not (isinstance(pair, list) and len(pair) == 2 and all(is_name(b) for b in pair)):
        raise _fail(file, f"{where}.between", 'expected two body names such as ["ground", "crank"]')
    if pair[0] == pair[1]:
        raise _fail(file, f"{where}.between", f"joins body {pair[0]!r} to itself")
    frame = _frame_trees(file, where, jt["frame"], params) if "frame" in jt else None
    return {"name": jname, "between": (pair[0], pair[1]), "frame": frame,
            "trees": _screw_trees(file, where, jt, params)}


def _screw_trees(file: str, where: str, jt: dict[str, Any], params: tuple[str, ...]) -> dict:
    """The parsed ``screw = [6 numbers]``, or ``type``, ``axis``, ``point`` and ``pitch``."""
    if "screw" in jt:
        extra = sorted(set(jt) & {"type", "axis", "point", "pitch"})
        if extra:
            raise _fail(file, f"{where}.{extra[0]}", "give either screw or type/axis/point/pitch")
        return {"screw": _vector(file, f"{where}.screw", jt["screw"], 6, params)}
    jtype = jt.get("type")
    if jtype not in JOINT_TYPES:
        raise _fail(file, f"{where}.type", f"must be one of {', '.join(JOINT_TYPES)} "
                                           "(or give screw = [6 numbers])")
    entry = {"type": jtype, "axis": _vector(file, f"{where}.axis", jt.get("axis"), 3, params)}
    if jtype == "prismatic":
        for key in ("point", "pitch"):
            if key in jt:
                raise _fail(file, f"{where}.{key}", "a prismatic joint has only an axis")
        return entry
    entry["point"] = _vector(file, f"{where}.point", jt.get("point"), 3, params)
    if jtype == "helical":
        if "pitch" not in jt:
            raise _fail(file, f"{where}.pitch", "a helical joint needs its pitch")
        entry["pitch"] = [_number_tree(file, f"{where}.pitch", jt["pitch"], params)]
    elif "pitch" in jt:
        raise _fail(file, f"{where}.pitch", "a revolute joint has pitch 0 (use type = \"helical\")")
    return entry


def _joint_screw(file: str, where: str, t: dict, value, fld: Field) -> tuple[Poly, ...]:
    """The exact screw of one joint from its parsed data (:func:`joint_screw`)."""
    if "screw" in t:
        y = [fld.reduce(value(f"{where}.screw[{i}]", n)) for i, n in enumerate(t["screw"])]
    else:
        e = [value(f"{where}.axis[{i}]", n) for i, n in enumerate(t["axis"])]
        if all(c.is_zero() for c in e):
            raise _fail(file, f"{where}.axis", "the axis direction is the zero vector")
        p = None if t["type"] == "prismatic" else \
            [value(f"{where}.point[{i}]", n) for i, n in enumerate(t["point"])]
        h = value(f"{where}.pitch", t["pitch"][0]) if "pitch" in t else None
        y = joint_screw(e, p, h, fld)
    if all(c.is_zero() for c in y):
        raise _fail(file, f"{where}.screw", "the zero screw is not a joint")
    return tuple(y)


def _kinematics(file: str, raw: Any, names: list[str], betweens: list[tuple[str, str]]
                ) -> tuple[tuple[int, ...], str | None, str | None]:
    """``[kinematics]``: input joints, output body, ground body (all optional)."""
    if raw is None:
        return (), None, None
    if not isinstance(raw, dict):
        raise _fail(file, "kinematics", "must be a table with input, output, ground")
    bad = sorted(set(raw) - KINEMATICS_KEYS)
    if bad:
        raise _fail(file, f"kinematics.{bad[0]}", f"unknown key (allowed: {', '.join(sorted(KINEMATICS_KEYS))})")
    bodies = {b for pair in betweens for b in pair}
    inputs = raw.get("input", [])
    if not isinstance(inputs, list) or not all(isinstance(j, str) for j in inputs):
        raise _fail(file, "kinematics.input", "must be a list of joint names")
    for j in inputs:
        if j not in names:
            raise _fail(file, "kinematics.input", f"unknown joint {j!r}")
    out = []
    for key in ("output", "ground"):
        v = raw.get(key)
        if v is not None and (not isinstance(v, str) or v not in bodies):
            raise _fail(file, f"kinematics.{key}", f"unknown body {v!r}")
        out.append(v)
    ground = out[1] or betweens[0][0]
    if out[0] is not None and out[0] == ground:
        raise _fail(file, "kinematics.output", f"the output body {out[0]!r} is the ground")
    return tuple(names.index(j) for j in inputs), out[0], out[1]


def _cone_trees(file: str, raw: Any, n: int,
                params: tuple[str, ...] = ()) -> list[tuple[int, list[list[tuple[str, Node]]]]]:
    if raw is None:
        return []
    if not isinstance(raw, dict):
        raise _fail(file, "expect", "must be a table")
    cones = raw.get("cones", [])
    if not isinstance(cones, list):
        raise _fail(file, "expect.cones", "must be a list of [[expect.cones]] tables")
    allowed = {f"x{i}" for i in range(1, n + 1)} | set(params)
    out = []
    for k, c in enumerate(cones):
        where = f"expect.cones[{k}]"
        if not isinstance(c, dict) or set(c) - {"order", "components", "note"}:
            raise _fail(file, where, "expected a table with order and components")
        order = c.get("order")
        if not isinstance(order, int) or isinstance(order, bool) or order < 1:
            raise _fail(file, f"{where}.order", "must be a positive integer")
        comps = c.get("components")
        if not isinstance(comps, list) or not comps:
            raise _fail(file, f"{where}.components", "expected a list of components, each a list "
                                                      'of equations such as ["x1 + x3", "x2"]')
        parsed = []
        for i, comp in enumerate(comps):
            if not isinstance(comp, list) or not all(isinstance(e, str) for e in comp):
                raise _fail(file, f"{where}.components[{i}]", "expected a list of equations (strings)")
            eqs = []
            for text in comp:
                try:
                    tree = parse(text)
                except ExpressionError as e:
                    raise _fail(file, f"{where}.components[{i}]", f"cannot read {text!r}: {e}") from None
                bad = sorted(names_in(tree) - allowed)
                if bad:
                    raise _fail(file, f"{where}.components[{i}]",
                                f"unknown symbol {bad[0]!r} (the joint rates are x1..x{n}"
                                + (f", the parameters {', '.join(params)})" if params else ")"))
                for node in walk(tree):
                    if node[0] == "sqrt" and names_in(node[1]):
                        raise _fail(file, f"{where}.components[{i}]", "sqrt may only be taken of a number")
                eqs.append((text, tree))
            parsed.append(eqs)
        out.append((order, parsed))
    return out


def expect_values(file: str, raw: Any, allowed: set[str], flags: tuple[str, ...]) -> dict[str, Any]:
    """The checked ``[expect]`` table of a linkage or constraint-equation file: only keys in
    ``allowed``; ``delta_diff``, ``delta_loc``, ``shaky_order`` non-negative integers or
    absent; the ``flags`` true, false or absent; a ``source`` (a citation) is required."""
    if not isinstance(raw, dict):
        raise _fail(file, "expect", "must be a table")
    bad = sorted(set(raw) - allowed)
    if bad:
        raise _fail(file, f"expect.{bad[0]}", f"unknown key (allowed: {', '.join(sorted(allowed))})")
    for key in flags:
        if key in raw and not isinstance(raw[key], bool):
            raise _fail(file, f"expect.{key}", "must be true or false")
    for key in ("delta_diff", "delta_loc", "shaky_order"):
        v = raw.get(key)
        if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < 0):
            raise _fail(file, f"expect.{key}", f"must be a non-negative integer, got {v!r}")
    source = raw.get("source")
    if not isinstance(source, str) or not source.strip():
        raise _fail(file, "expect.source", "published values need a citation")
    return {key: raw.get(key) for key in ("delta_diff", "delta_loc", "shaky_order", "source")
            + flags}


def _expectation(file: str, raw: Any, cones: list) -> LinkageExpectation | None:
    if raw is None:
        return None
    v = expect_values(file, raw, EXPECT_KEYS, SINGULARITY_FLAGS)
    published = tuple(PublishedCone(order, tuple(tuple(c) for c in comps)) for order, comps in cones)
    return LinkageExpectation(v["delta_diff"], v["delta_loc"], v["shaky_order"], published,
                              v["source"], v["input_singularity"], v["output_singularity"],
                              v["c_space_singularity"], v["kinematic_singularity"])


def _frame_trees(file: str, where: str, frame: Any, params: tuple[str, ...] = ()) -> dict:
    """Parsed ``frame = {offset = [3 numbers], rotation = [[3 numbers] x 3]}`` of a joint."""
    where = f"{where}.frame"
    if not isinstance(frame, dict):
        raise _fail(file, where, "expected a table with offset and rotation")
    bad = sorted(set(frame) - FRAME_KEYS)
    if bad:
        raise _fail(file, f"{where}.{bad[0]}", "unknown key (allowed: offset, rotation)")
    rot = frame.get("rotation", [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    if not (isinstance(rot, list) and len(rot) == 3):
        raise _fail(file, f"{where}.rotation", "expected a 3x3 matrix (three rows of three numbers)")
    return {"offset": _vector(file, f"{where}.offset", frame.get("offset", [0, 0, 0]), 3, params),
            "rotation": [_vector(file, f"{where}.rotation[{i}]", row, 3) for i, row in enumerate(rot)]}


def _spatial_from_body_fixed(file: str, frames: list, betweens: list[tuple[str, str]],
                             body_screws: list, value, fld: Field) -> list:
    """Spatial screws from body-fixed ones (:func:`~pipeline.linkages.body_fixed.spatial_screws`)
    for a serial chain whose joints are listed from the ground in order, every joint with a
    frame whose rotation is exactly a rotation."""
    exact = []
    for k, frame in enumerate(frames):
        where = f"joints[{k}].frame"
        if frame is None:
            raise _fail(file, f"joints[{k}]", "body-fixed screws need a frame on every joint")
        if k and betweens[k][0] != betweens[k - 1][1]:
            raise _fail(file, f"joints[{k}].between", "body-fixed screws need a serial chain "
                                                      "listed from the ground: this joint must "
                                                      f"start at body {betweens[k - 1][1]!r}")
        offset = [value(f"{where}.offset[{i}]", n) for i, n in enumerate(frame["offset"])]
        r = [[value(f"{where}.rotation[{i}][{j}]", n) for j, n in enumerate(row)]
             for i, row in enumerate(frame["rotation"])]
        if not is_rotation(r, fld):
            raise _fail(file, f"{where}.rotation", "is not a rotation (R^T R = I and det R = 1 "
                                                   "exactly)")
        exact.append((r, offset))
    return spatial_screws(exact, body_screws, fld)


def _parameter_value(file: str, where: str, tree: Node, radicals: dict[Node, Poly],
                     fld: Field, params: tuple[str, ...]) -> Poly:
    """A field element, a polynomial in ``a, p1..pm`` (variable 0 = ``a``)."""
    return field_value(file, where, tree, radicals, fld, {p: i + 1 for i, p in enumerate(params)},
                        1 + len(params), "parameters")
