"""The public Python API: build or load a structure, then ask for its flexion order or its
local kinematic analysis.  The ``flexion`` command is a thin layer over these functions.

>>> from pipeline import framework, flexion_order
>>> fw = framework([(0, 1), (1, 2)], {0: [0, 0], 1: [1, 0], 2: [2, 0]}, pinned=[0, 2])
>>> fw.bars
(('v0', 'v1'), ('v1', 'v2'))

The flexion order of a configuration X is its multiplicity among the realizations minus 1,
or infinity when X lies on a continuous flex (``docs/background.md``, "Flexion order").
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence

from pipeline.analyses.classical import (  # noqa: F401 - part of the API
    MAX_CLASSICAL_ORDER,
    checked_classical,
)
from pipeline.analyses.linkage import MAX_ORDER, checked_order  # noqa: F401 - part of the API
from pipeline.analyses.models import (
    MANIPULATOR_MODELS,  # noqa: F401 - part of the API
    MAX_LEVELS,  # noqa: F401 - part of the API
    MAX_TIMEOUT,  # noqa: F401 - part of the API
    bar_joint_manipulator,
    bar_joint_model,
    checked_levels,  # noqa: F401 - part of the API
    checked_timeout,
    from_dict,
    hierarchy_model,  # noqa: F401 - part of the API
    load,
    model_kind,
    model_of,
    polynomial_system,
)
from pipeline.analyses.shakiness import shakiness_model  # noqa: F401 - part of the API
from pipeline.errors import DefinitionError
from pipeline.frameworks.model import Framework
from pipeline.io.framework_file import framework_from_dict
from pipeline.io.values import is_name
from pipeline.kinematics import DEFAULT_MAX_ORDER
from pipeline.methods.registry import METHOD_CHOICES, methods_named
from pipeline.methods.results import FlexionResult

if TYPE_CHECKING:  # the other domains' classes are imported where they are needed
    from pipeline.cspaces.model import ConstraintSpace
    from pipeline.io.definition import Model
    from pipeline.kinematics.results import LinkageResult
    from pipeline.linkages.model import Linkage
    from pipeline.manipulators.model import Manipulator
    from pipeline.rigidity.analysis import InfinitesimalResult
    from pipeline.rigidity.classical import ClassicalResult
    from pipeline.rigidity.compare import Comparison
    from pipeline.shakiness.bar_joint import BarJointResult
    from pipeline.shakiness.framework_levels import ShakinessResult
    from pipeline.shakiness.hierarchy import HierarchyResult

__all__ = ["load", "from_dict", "framework", "polynomial_system", "flexion_order",
           "kinematic_analysis", "shakiness_hierarchy", "bar_joint_model", "bar_joint_rigidity",
           "infinitesimal_rigidity", "classical_flexes", "compare_definitions",
           "framework_shakiness", "shakiness_model"]

Number = int | Fraction | str


def _vertex_names(vertices: Iterable[Any]) -> dict[Any, str]:
    """Point names for graph vertices: a string that is a name stays; a non-negative integer
    ``k`` becomes ``vk``."""
    names: dict[Any, str] = {}
    for v in vertices:
        if isinstance(v, str) and is_name(v):
            names[v] = v
        elif isinstance(v, int) and not isinstance(v, bool) and v >= 0:
            names[v] = f"v{v}"
        else:
            raise ValueError(f"graph: vertex {v!r} must be a non-negative integer or a name of "
                             "letters, digits and _")
    if len(set(names.values())) != len(names):
        raise ValueError("graph: two vertices get the same point name (an integer k and the "
                         "string 'vk')")
    return names


def _exact(where: str, x: Any) -> int | str:
    if isinstance(x, bool) or not isinstance(x, (int, Fraction, str)):
        raise ValueError(f"positions: {where} is {x!r}; coordinates are exact: give an int, a "
                         "Fraction or a string such as '1/3' or 'sqrt(2)/2'")
    return str(x) if isinstance(x, Fraction) else x


def framework(graph: Any, positions: Mapping[Any, Sequence[Number]], *,
              pinned: Iterable[Any] | None = None, name: str = "framework",
              equations: Sequence[str] = (), derived: Mapping[str, str] | None = None
              ) -> Framework:
    """A bar-joint framework in the configuration ``positions``.

    ``graph`` is a networkx graph or any iterable of edges ``(u, v)``; vertices are
    non-negative integers (point ``vk``) or names.  ``positions`` maps every vertex to its 2 or
    3 exact coordinates.  Bad arguments raise ValueError (a
    :class:`~pipeline.errors.DefinitionError` for what a definition file would get wrong too),
    naming the parameter.  ``pinned`` lists vertices whose coordinates are fixed (otherwise the
    trivial motions are removed by a slice through X); ``equations`` and ``derived`` are as in
    a definition file (``docs/background.md``, "Frameworks and their constraint system").
    """
    edges = list(graph.edges()) if hasattr(graph, "edges") else [tuple(e) for e in graph]
    nodes = list(graph.nodes()) if hasattr(graph, "nodes") else []
    for e in edges:
        if len(e) != 2:
            raise ValueError(f"graph: the edge {e!r} must join two vertices")
    derived_names = set(derived or {})  # bars may end at a derived point, which has no position
    vertices = list(dict.fromkeys(v for v in nodes + [v for e in edges for v in e] + list(positions)
                                  if v not in derived_names))
    names = _vertex_names(vertices)
    names.update({d: d for d in derived_names})
    missing = [v for v in vertices if v not in positions]
    if missing:
        raise ValueError(f"positions: vertex {missing[0]!r} has no position")
    dims = {len(positions[v]) for v in vertices}
    if len(dims) != 1:
        raise ValueError("positions: every vertex needs the same number (2 or 3) of coordinates")
    data: dict[str, Any] = {
        "name": name, "dimension": dims.pop(),
        "points": {names[v]: [_exact(f"the coordinate {k} of {v!r}", x)
                              for k, x in enumerate(positions[v])] for v in vertices},
        "bars": [[names[u], names[v]] for u, v in edges],
        "equations": list(equations), "derived": dict(derived or {})}
    if pinned is not None:
        pins = list(pinned)
        unknown = [p for p in pins if p not in names]
        if unknown:
            raise ValueError(f"pinned: {unknown[0]!r} is not a vertex of the graph")
        data["pinned"] = [names[p] for p in pins]
    return framework_from_dict(data, "<python>")


def flexion_order(model_or_path: Model | str | Path, methods: str | Sequence[str] = "local",
                  timeout: float = 120.0, manipulator_model: str = "bar-plate",
                  peel: bool = True) -> FlexionResult:
    """Run the flexion-order ``methods`` (a name of ``flexion order --method``, or a list of
    method names) independently on the model's system at X, each within ``timeout`` seconds;
    the result says what each answered, with its evidence, and whether they agree.  A 3-RPR
    manipulator is read in the bar-plate model (at most 6 realizations) or, with
    ``manipulator_model="bar-joint"``, as the framework of :func:`bar_joint_model` (at most
    24).

    ``peel``: for a framework, first remove the points attached by d bars
    (:func:`~pipeline.frameworks.peel.henneberg_peel`), run the methods on the core and lift
    their answers (multiplicity times 1 or 2 per point; ``docs/background.md``, "The
    Henneberg peel"); ``peel=False`` runs them on the whole system.

    >>> chain = framework([(0, 1), (1, 2), (0, 2), (2, 3), (1, 3)],
    ...                   {0: [0, 0], 1: [1, 0], 2: [2, 0], 3: [3, 0]})
    >>> res = flexion_order(chain)
    >>> res.multiplicity, res.peel["factor"], res.peel["core_points"]
    (4, 4, 2)
    >>> flexion_order(chain, peel=False).multiplicity
    4
    """
    from pipeline.analyses.order import ORDER, OrderOptions
    from pipeline.analyses.protocol import run

    options = OrderOptions(timeout=timeout, model=manipulator_model, peel=peel,
                           methods=methods_named(methods))
    return run(ORDER, model_of(model_or_path), options)


def infinitesimal_rigidity(model_or_path: Framework | str | Path, timeout: float = 60.0
                           ) -> "InfinitesimalResult":
    """First- and second-order rigidity of a framework at X: the rank of the rigidity
    matrix, a basis of the nontrivial infinitesimal flexes and of the self-stresses,
    infinitesimal rigidity, prestress stability and second-order rigidity (each verdict with
    the criterion that decided it, or ``None`` with the reason), and the generic rigidity of
    the graph (``docs/background.md``, "Infinitesimal and second-order rigidity").  Exact over
    the field of the coordinates; within a stated tolerance for approximate coordinates.
    ``timeout`` bounds the one CAS call of the general second-order case.

    >>> from pipeline import framework, infinitesimal_rigidity
    >>> square = framework([(0, 1), (1, 2), (2, 3), (3, 0)],
    ...                    {0: [0, 0], 1: [1, 0], 2: [1, 1], 3: [0, 1]})
    >>> res = infinitesimal_rigidity(square)
    >>> res.rank, len(res.flexes), len(res.stresses), res.second_order.second_order_rigid
    (4, 1, 0, False)
    """
    from pipeline.analyses.infinitesimal import INFINITESIMAL, InfinitesimalOptions
    from pipeline.analyses.protocol import run

    return run(INFINITESIMAL, model_of(model_or_path), InfinitesimalOptions(timeout=timeout))


def framework_shakiness(model_or_path: Framework | str | Path, levels: int = 3,
                        timeout: float = 120.0, check: bool = True, all_levels: bool = False
                        ) -> "ShakinessResult":
    """The shakiness variety V_1 of a framework whose free coordinates are symbolic (the
    zero set of the r x r minors of its rigidity matrix, r the generic rank), the levels
    V_2 ⊃ V_3 ⊃ ... of seed 001 (a nontrivial flex tangent to the level before), at most
    ``levels`` of them, where the configuration X lies on them, seed 001's prediction of its
    multiplicity, and (``check``) the multiplicity from the ``local`` method beside it.
    Returns a :class:`~pipeline.shakiness.framework_levels.ShakinessResult`
    (``docs/background.md``, "The shakiness variety of a framework").

    >>> from pipeline import framework, framework_shakiness
    >>> flat = framework([(0, 1), (1, 2), (0, 2)], {0: [-1, 0], 1: [0, 0], 2: [1, 0]})
    >>> res = framework_shakiness(flat)
    >>> [f.polynomial for f in res.factors]   # twice the signed area: collinear points
    ['y_v0*x_v1-x_v0*y_v1-y_v0*x_v2+y_v1*x_v2+x_v0*y_v2-x_v1*y_v2']
    >>> res.point_level, res.predicted_multiplicity, res.engine_multiplicity, res.agree
    (1, 2, 2, True)
    """
    from pipeline.analyses.shakiness import SHAKINESS, ShakinessOptions

    from pipeline.analyses.protocol import run

    options = ShakinessOptions(levels=levels, timeout=timeout, check_multiplicity=check,
                               all_levels=all_levels)
    return run(SHAKINESS, model_of(model_or_path), options)


def classical_flexes(model_or_path: Model | str | Path, max_order: int = 8, max_k: int = 3,
                     timeout: float = 120.0) -> "ClassicalResult":
    """The classical power-series analysis of the configuration: for k = 1..max_k the largest
    n (up to ``max_order``) of a real (k, n)-flex, its irreducibility where the count decides
    it, the classical order (k = 1), Gáspár–Tarnai's (from k = 2) and Stachel's sequence
    (``docs/background.md``, "Classical higher-order flexes"); exact, by real radicals in
    Singular within ``timeout`` seconds in all.

    >>> from pipeline import framework, classical_flexes
    >>> flat = framework([(0, 1), (1, 2)], {0: [0, 0], 1: [1, 0], 2: [2, 0]}, pinned=[0, 2])
    >>> classical_flexes(flat, max_order=3, max_k=1).classical
    'flexible of order 1, rigid of order 2'
    """
    from pipeline.analyses.classical import CLASSICAL, ClassicalOptions
    from pipeline.analyses.protocol import run

    options = ClassicalOptions(max_order=max_order, max_k=max_k, timeout=timeout)
    return run(CLASSICAL, model_of(model_or_path), options)


def compare_definitions(model_or_path: Model | str | Path, max_order: int = 8, max_k: int = 3,
                        methods: str | Sequence[str] = "local", timeout: float = 120.0
                        ) -> "Comparison":
    """The definitions side by side: first and second order (frameworks), classical,
    Gáspár–Tarnai, Stachel's sequence, and the global flexion order by ``methods``, with a
    plain-language verdict and the disagreements between definitions stated.  With
    ``methods`` one of the ``--method`` choices the model's polynomial system is built once for
    all three (``flexion compare``); another list of methods runs the three analyses one by
    one."""
    from pipeline.analyses.classical import COMPARE, CompareOptions
    from pipeline.analyses.protocol import run

    names = methods_named(methods)
    method = next((k for k, v in METHOD_CHOICES.items() if v == names), None)
    model = model_of(model_or_path)
    COMPARE.accepts(model)
    if method is not None:
        options = CompareOptions(max_order=max_order, max_k=max_k, timeout=timeout,
                                 method=method)
        return run(COMPARE, model, options)
    from pipeline.rigidity.compare import Comparison

    infinitesimal = infinitesimal_rigidity(model, timeout) if isinstance(model, Framework) \
        else None
    classical = classical_flexes(model, max_order, max_k, timeout)
    order = flexion_order(model, names, timeout)
    return Comparison(model.file, model.name, infinitesimal, classical, order)


def kinematic_analysis(model_or_path: Linkage | ConstraintSpace | str | Path,
                       order: int = DEFAULT_MAX_ORDER, timeout: float = 120.0
                       ) -> "LinkageResult":
    """The local kinematic analysis (``flexion linkage``) of a linkage at q = 0 or of a
    constraint-equation file at its point: the cones K^1 ⊃ ... ⊃ K^order, δ_diff, δ_loc,
    shakiness, rank strata and the singularity statements (``docs/background.md``,
    "Linkages")."""
    from pipeline.analyses.linkage import LINKAGE, LinkageOptions
    from pipeline.analyses.protocol import run

    return run(LINKAGE, kinematic_model(model_or_path), LinkageOptions(order=order,
                                                                       timeout=timeout))


def kinematic_model(model_or_path: Model | str | Path) -> Linkage | ConstraintSpace:
    """The model, if the kinematic analysis applies to it (a linkage or a constraint-equation
    file); a framework file is a :class:`~pipeline.errors.DefinitionError`."""
    model = model_of(model_or_path)
    if model_kind(model) in ("linkage", "constraints"):
        return model
    if isinstance(model, Framework):
        raise DefinitionError(model.file, "", "a framework file: the kinematic analysis needs a "
                                              "linkage file ([[joints]]) or a constraint-equation "
                                              "file (variables, equations, point)")
    raise TypeError(f"model: expected a Linkage or a ConstraintSpace, got "
                    f"{type(model).__name__}")


def shakiness_hierarchy(model_or_path: Manipulator | str | Path, levels: int = 6,
                        timeout: float = 600.0, methods: str | Sequence[str] = ("dual", "numeric"),
                        check_poses: bool = True) -> HierarchyResult:
    """The shakiness hierarchy V_1 ⊃ V_2 ⊃ ... of a 3-RPR design (bar-plate model), at most
    ``levels`` levels: per level its dimension and degree in P^3, the line q0 = q1 = 0 with
    its multiplicity apart from the rest, singular points by the rank criterion, and for a
    finite level the points per chart, the eliminant, the real points counted exactly and
    located, each real pose checked by the flexion-order ``methods`` (which must find
    multiplicity level + 1).  Returns a
    :class:`~pipeline.shakiness.hierarchy.HierarchyResult` (``docs/background.md``, "The
    shakiness hierarchy"); the analysis ``rpr hierarchy``
    (:mod:`pipeline.analyses.hierarchy`).  The pose of the file, if any, is not used."""
    from pipeline.analyses.hierarchy import HIERARCHY, HierarchyOptions
    from pipeline.analyses.protocol import run

    options = HierarchyOptions(levels=levels, methods=methods, check_poses=check_poses,
                               timeout=timeout)
    return run(HIERARCHY, model_of(model_or_path), options)


def bar_joint_rigidity(models_or_paths: Sequence[Model | str | Path] = (),
                       methods: str | Sequence[str] = ("local", "dual"),
                       timeout: float = 120.0) -> BarJointResult:
    """The bar-joint model's rigidity determinant factored by Singular and compared with
    seed 001's s1 s2 s3, and for each 3-RPR model with a pose: its region of V1 with the
    seed's bound n*, its multiplicity by ``methods`` in the bar-plate and the bar-joint model,
    and the product rule bar-joint = 2^(flat triangles) x bar-plate as a check
    (``docs/background.md``, "The bar-joint model").  Returns a
    :class:`~pipeline.shakiness.bar_joint.BarJointResult`."""
    from pipeline.shakiness.bar_joint import (
        BarJointResult,
        bar_joint_configuration,
        determinant_check,
    )

    timeout, names = checked_timeout(timeout), methods_named(methods)
    models = [bar_joint_manipulator(m) for m in models_or_paths]
    return BarJointResult(determinant_check(timeout),
                          [bar_joint_configuration(m, names, timeout) for m in models], names)
