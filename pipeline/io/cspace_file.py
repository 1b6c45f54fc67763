"""Reading and validating constraint-equation files (TOML): a configuration space given
directly by its constraints, ``V = {q | h(q) = 0}`` (seed 000 L124-L131), at a point q0.

Keys: ``name``, ``source``, ``description``; ``variables`` (names of the unknowns q);
``equations`` (polynomials in them, each meaning "= 0"; exact numbers and ``sqrt`` of
numbers as in framework files); ``point`` (exact coordinates of q0, default the origin);
``[expect]`` with published values (``delta_diff``, ``delta_loc``, ``shaky_order``,
``c_space_singularity``, ``kinematic_singularity``, ``source``).  See ``docs/commands.md``,
"Constraint-equation files".

The polynomials are kept as :class:`~pipeline.algebra.poly.Poly` in ``1 + n`` variables: variable 0 is
the number-field generator ``a`` (unused over Q), variables 1..n are the unknowns.  Scripts
name them ``a, q(1), ..., q(n)``; the user's names are for display only.

>>> cs = cspace_from_dict({"name": "curve", "variables": ["x", "y"],
...                        "equations": ["y^3 + y*x^2 - x^4"]})
>>> cs.n, cs.point_texts(), cs.equation_texts()
(2, ['0', '0'], ['-q(1)^4+q(1)^2*q(2)+q(2)^3'])
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pipeline.algebra.expr import Node, sqrt_nodes
from pipeline.algebra.numberfield import radical_field
from pipeline.algebra.ring import PolyRing
from pipeline.cspaces.model import ConstraintSpace, CspaceExpectation
from pipeline.errors import DefinitionError, ExpressionError
from pipeline.io.linkage_file import expect_values
from pipeline.io.values import (
    check_header,
    coordinate_tree,
    field_value,
    is_name,
    plain_data,
    polynomial_tree,
    read_toml,
)

TOP_KEYS = {"name", "source", "description", "variables", "equations", "point", "expect"}
EXPECT_KEYS = {"delta_diff", "delta_loc", "shaky_order", "c_space_singularity",
               "kinematic_singularity", "source", "note"}


def _fail(file: str, where: str, problem: str) -> DefinitionError:
    return DefinitionError(file, where, problem)


def load_cspace(path: str | Path) -> ConstraintSpace:
    """Read and validate a constraint-equation file."""
    return cspace_from_dict(read_toml(path), str(path))


def cspace_from_dict(data: dict[str, Any], file: str = "<input>") -> ConstraintSpace:
    """Validate parsed TOML data (see :func:`load_cspace`)."""
    name = check_header(file, data, TOP_KEYS)
    variables = data.get("variables")
    if not isinstance(variables, list) or not variables:
        raise _fail(file, "variables", 'expected a non-empty list of names such as ["x", "y"]')
    for k, v in enumerate(variables):
        if not is_name(v) or v == "sqrt":
            raise _fail(file, f"variables[{k}]", f"not a valid name: {v!r} (letters, digits and "
                                                 "_, starting with a letter)")
    if len(set(variables)) != len(variables):
        dup = next(v for v in variables if variables.count(v) > 1)
        raise _fail(file, "variables", f"lists {dup!r} twice")
    n = len(variables)

    raw_eqs = data.get("equations")
    if not isinstance(raw_eqs, list) or not raw_eqs:
        raise _fail(file, "equations", "expected a non-empty list of polynomials (strings, each "
                                       "meaning '= 0')")
    trees: list[Node] = []
    for k, text in enumerate(raw_eqs):
        where = f"equations[{k}]"
        if not isinstance(text, str):
            raise _fail(file, where, "must be a string (a polynomial meaning '= 0')")
        trees.append(polynomial_tree(file, where, text, set(variables),
                                     f"the variables are {', '.join(variables)}"))

    raw_point = data.get("point", [0] * n)
    if not isinstance(raw_point, list) or len(raw_point) != n:
        raise _fail(file, "point", f"expected a list of {n} exact numbers (one per variable)")
    point_trees = [coordinate_tree(file, f"point[{k}]", v) for k, v in enumerate(raw_point)]

    radicals = [r for t in trees + point_trees for r in sqrt_nodes(t)]
    try:
        fld, values = radical_field(radicals, 1)
    except ExpressionError as e:
        raise _fail(file, "equations", str(e)) from None
    point = tuple(field_value(file, f"point[{k}]", t, values, fld) for k, t in enumerate(point_trees))

    ring = PolyRing(fld, tuple(f"q({i})" for i in range(1, n + 1)))
    lifted = {node: ring.from_field(v) for node, v in values.items()}
    names = {v: 1 + i for i, v in enumerate(variables)}
    equations = []
    for k, tree in enumerate(trees):
        h = field_value(file, f"equations[{k}]", tree, lifted, fld, names, n + 1, "variables")
        where = f"equations[{k}]"
        if h.is_zero():
            raise _fail(file, where, "is the zero polynomial")
        at_point = ring.evaluate(h, point)
        if not at_point.is_zero():
            raise _fail(file, where, "does not vanish at the point (h(q0) = "
                                     f"{at_point.format(['a'])})")
        equations.append(h)

    return ConstraintSpace(file, name, tuple(variables), tuple(equations), point, fld,
                           _expectation(file, data.get("expect")), data.get("source", ""),
                           data.get("description", ""), plain_data(data))


def _expectation(file: str, raw: Any) -> CspaceExpectation | None:
    if raw is None:
        return None
    v = expect_values(file, raw, EXPECT_KEYS, ("c_space_singularity", "kinematic_singularity"))
    return CspaceExpectation(v["delta_diff"], v["delta_loc"], v["shaky_order"],
                             v["c_space_singularity"], v["kinematic_singularity"], v["source"])
