"""The model of a lower-pair linkage: joint screws at the reference configuration q = 0 and
the topology (which bodies each joint joins); ``docs/background.md``, "Linkages"."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field

from pipeline.algebra.expr import Node
from pipeline.algebra.field import Field
from pipeline.algebra.poly import Poly

SINGULARITY_FLAGS = ("c_space_singularity", "kinematic_singularity", "input_singularity",
                     "output_singularity")


@dataclass(frozen=True)
class PublishedCone:
    """A published cone K^order: its components, each given by defining equations (the
    parsed trees, in the joint rates ``x1..xn``) with their texts."""

    order: int
    components: tuple[tuple[tuple[str, Node], ...], ...]


@dataclass(frozen=True)
class LinkageExpectation:
    delta_diff: int | None
    delta_loc: int | None
    shaky_order: int | None
    cones: tuple[PublishedCone, ...]
    source: str
    input_singularity: bool | None = None
    output_singularity: bool | None = None
    c_space_singularity: bool | None = None
    kinematic_singularity: bool | None = None


@dataclass(frozen=True)
class Linkage:
    """Joint screws at ``q = 0`` (each six field elements, polynomials in ``a``) and the
    topology: ``between[j] = (A, B)`` for joint j."""

    file: str
    name: str
    joint_names: tuple[str, ...]
    screws: tuple[tuple[Poly, ...], ...]
    between: tuple[tuple[str, str], ...]
    field: Field
    radicals: dict[Node, Poly]
    expect: LinkageExpectation | None
    source: str = ""
    description: str = ""
    inputs: tuple[int, ...] = ()     # joint indices of the input joints (``[kinematics]``)
    output: str | None = None        # the output body
    ground: str | None = None        # the fixed body (default: the first body of joint 1)
    parameters: tuple[str, ...] = ()  # symbolic parameters (variables 1..m of the field elements)
    #: the definition-file data it was read from (plain JSON types), kept so that an
    #: analysis's raw output can name the model (:mod:`pipeline.analyses.replayed`)
    definition: dict | None = dataclass_field(default=None, compare=False, repr=False)

    @property
    def n(self) -> int:
        return len(self.screws)

    def cas_names(self) -> list[str]:
        """Generated names of the variables of field elements: ``a``, ``p(1)``, ..."""
        return ["a"] + [f"p({i})" for i in range(1, len(self.parameters) + 1)]

    def field_text(self) -> str:
        """``Q``, ``Q(a), a = ...`` or ``Q(g)(p1, ...)`` for people (the user's parameter names;
        the field generator is then shown as ``g`` = :meth:`generator_display`)."""
        if not self.parameters:
            return self.field.describe()
        names = ", ".join(self.parameters)
        if self.field.is_rational:
            return f"Q({names})"
        g = self.generator_display()
        return f"Q({g})({names}), {g} = {self.field.generator}"

    def generator_display(self) -> str:
        """The name shown for the field generator ``a`` (not one of the parameters)."""
        if not self.parameters:
            return "a"
        candidates = ("alpha", "gen") + tuple(f"gen_{i}" for i in range(len(self.parameters) + 1))
        return next(n for n in candidates if n not in self.parameters)

    @property
    def bodies(self) -> list[str]:
        return list(dict.fromkeys(b for pair in self.between for b in pair))
