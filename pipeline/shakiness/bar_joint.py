"""The bar-joint model of a 3-RPR manipulator: its rigidity determinant against seed 001's
printed factors, and for a configuration its region of V1, the seed's bound n*, and its
multiplicity in both models, cross-checked by a product rule.

Seed 001 ("3-RPR manipulator as bar-joint framework"; a talk transcript, see
docs/sources.md) prints the factors s1 s2 s3 of the 8 x 8 rigidity determinant and the
bound n* of each region of V1 (:mod:`pipeline.manipulators.regions`).  The product rule
(``docs/background.md``, "The bar-joint model"): when the three base points and the three
platform points are pairwise distinct and the pose is isolated in the bar-plate model,

    multiplicity (bar-joint) = 2^f * multiplicity (bar-plate),

f the number of flat triangles among base and platform (s1 = 0, s2 = 0): each triangle's
shape has a double point where it is flat, and the bar-plate solutions near the pose form a
finite flat family over the shapes.  The two multiplicities come from different systems (8
distance equations; c_1..c_4), so the rule checks the engine as well as the seed's table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

from pipeline.backends.runner import CasError
from pipeline.backends.singular_barjoint import VARIABLES, bar_joint_determinant
from pipeline.frameworks.system import framework_system
from pipeline.manipulators.bar_joint import bar_joint_framework, platform_in_fixed_frame
from pipeline.manipulators.model import Manipulator
from pipeline.manipulators.regions import (
    COORDINATES,
    SEED_FACTORS,
    BarJointRegion,
    bar_joint_region,
)
from pipeline.manipulators.system import manipulator_system
from pipeline.methods.registry import flexion_order_of_system
from pipeline.methods.results import FlexionResult

SCHEMA = "flexion-rpr-bar-joint/1"


@dataclass
class FactorCheck:
    """One of the seed's factors and the factor of Singular's factorisation equal to it up to
    a sign (``sign`` = +1 or -1; ``computed`` empty if none is)."""

    name: str
    seed: str
    computed: str
    sign: int

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "seed": self.seed, "computed": self.computed,
                "sign": self.sign, "found": bool(self.computed)}


@dataclass
class DeterminantCheck:
    """Singular's factorisation of the rigidity determinant compared with the seed's."""

    constant: str = ""
    factors: list[FactorCheck] = field(default_factory=list)
    other_factors: list[str] = field(default_factory=list)
    product_equals_determinant: bool = False
    status: str = "ok"
    error: str = ""
    seconds: float = 0.0
    version: str = ""

    @property
    def agrees(self) -> bool:
        """Every seed factor found, nothing else but a constant, and the product checked."""
        return (self.status == "ok" and all(f.computed for f in self.factors)
                and not self.other_factors and self.product_equals_determinant)

    def to_json(self) -> dict[str, Any]:
        return {"status": self.status, "error": self.error, "constant": self.constant,
                "factors": [f.to_json() for f in self.factors],
                "other_factors": self.other_factors,
                "product_equals_determinant": self.product_equals_determinant,
                "agrees_with_seed": self.agrees, "seconds": round(self.seconds, 3),
                "cas": self.version}


def determinant_check(timeout: float = 60.0) -> DeterminantCheck:
    """Factor the rigidity determinant in Singular and compare each factor with the seed's
    (sympy, exact): det = constant * s1 * s2 * s3, each s_i up to a sign."""
    import sympy

    symbols = {v: sympy.Symbol(v) for v in VARIABLES}
    check = DeterminantCheck()
    try:
        data = bar_joint_determinant(timeout)
    except CasError as e:
        check.status, check.error = e.kind, str(e)
        return check
    check.seconds, check.version = data.seconds, data.version
    parse = lambda text: sympy.expand(sympy.sympify(text, locals=symbols))  # noqa: E731
    computed = [(e, parse(t)) for e, t in data.factors]
    constant = sympy.Integer(1)
    used = set()
    for name, text in SEED_FACTORS.items():
        s = parse(text)
        hit = next(((k, sign) for k, (_, f) in enumerate(computed) for sign in (1, -1)
                    if k not in used and sympy.expand(f - sign * s) == 0), None)
        if hit is None:
            check.factors.append(FactorCheck(name, text, "", 0))
            continue
        used.add(hit[0])
        check.factors.append(FactorCheck(name, text, data.factors[hit[0]][1], hit[1]))
        constant *= hit[1] ** computed[hit[0]][0]
    for k, (e, f) in enumerate(computed):
        if k in used:
            continue
        if f.is_number:
            constant *= f ** e
        else:
            check.other_factors.append(data.factors[k][1])
    check.constant = str(constant)
    product = constant * sympy.Mul(*(parse(t) for t in SEED_FACTORS.values()))
    check.product_equals_determinant = sympy.expand(product - parse(data.determinant)) == 0
    return check


@dataclass
class BarJointConfiguration:
    """A manipulator at its pose: the region of V1, the multiplicity in both models, the
    product-rule prediction (None when its hypothesis fails, ``why_no_prediction``)."""

    file: str
    name: str
    region: BarJointRegion
    bar_plate: FlexionResult
    bar_joint: FlexionResult
    predicted: int | str | None
    why_no_prediction: str = ""
    disagreements: list[str] = field(default_factory=list)

    @property
    def reaches_bound(self) -> bool | None:
        m = self.bar_joint.multiplicity
        return None if not isinstance(m, int) else m == self.region.n_star

    def to_json(self) -> dict[str, Any]:
        r = self.region
        text = lambda x: x.format(["a"])  # noqa: E731  (a: the field's generator)
        return {"file": self.file, "name": self.name,
                "normalised_coordinates": {k: text(x) for k, x in zip(COORDINATES,
                                                                       r.coordinates)},
                "s_values": {f"s{i + 1}": text(v) for i, v in enumerate(r.values)},
                "on": [f"S{i + 1}" for i in range(3) if r.zero[i]],
                "region": r.region, "n_star": r.n_star,
                "flat_triangles": r.flat_triangles,
                "bar_plate_multiplicity": _multiplicity(self.bar_plate),
                "bar_joint_multiplicity": _multiplicity(self.bar_joint),
                "predicted_bar_joint_multiplicity": self.predicted,
                "why_no_prediction": self.why_no_prediction,
                "reaches_bound": self.reaches_bound, "disagreements": self.disagreements,
                "bar_plate": self.bar_plate.to_json(), "bar_joint": self.bar_joint.to_json()}


def _multiplicity(res: FlexionResult) -> int | str | None:
    """The agreed multiplicity, "inf", or None (no answer, or the methods disagree)."""
    if not res.answers or not res.agree:
        return None
    return "inf" if res.flexion_order == "inf" else res.multiplicity


def _distinct(points: Sequence[tuple], man: Manipulator) -> bool:
    fld = man.field
    return all(not (fld.is_zero(p[0] - q[0]) and fld.is_zero(p[1] - q[1]))
               for i, p in enumerate(points) for q in points[i + 1:])


def bar_joint_configuration(man: Manipulator, methods: Sequence[str],
                            timeout: float) -> BarJointConfiguration:
    """The region of the pose on V1, its multiplicity by ``methods`` in the bar-plate and in
    the bar-joint model, and the product rule (module docstring) as a check."""
    region = bar_joint_region(man)
    fw = bar_joint_framework(man)
    plate = flexion_order_of_system(man.file, man.name, manipulator_system(man), tuple(methods),
                                    timeout, "manipulator")
    joint = flexion_order_of_system(fw.file, fw.name, framework_system(fw), tuple(methods),
                                    timeout, "manipulator-bar-joint")
    out = BarJointConfiguration(man.file, man.name, region, plate, joint, None)
    mp, mj = _multiplicity(plate), _multiplicity(joint)
    if not (_distinct(man.base, man) and _distinct(platform_in_fixed_frame(man), man)):
        out.why_no_prediction = "two base points or two platform points coincide"
    elif mp is None:
        out.why_no_prediction = "the bar-plate multiplicity is not decided"
    else:
        out.predicted = "inf" if mp == "inf" else 2 ** region.flat_triangles * mp
    for res, model in ((plate, "bar-plate"), (joint, "bar-joint")):
        if res.answers and not res.agree:
            out.disagreements.append(f"{model} model: the methods disagree")
    if out.predicted is not None and mj is not None and mj != out.predicted:
        out.disagreements.append(f"bar-joint multiplicity {mj} differs from 2^"
                                 f"{region.flat_triangles} x the bar-plate multiplicity {mp}")
    if isinstance(mj, int) and mj > region.n_star:
        out.disagreements.append(f"bar-joint multiplicity {mj} exceeds the seed's bound "
                                 f"n* = {region.n_star} of {region.region}")
    return out


@dataclass
class BarJointResult:
    """``flexion rpr bar-joint``: the determinant check and one entry per configuration."""

    determinant: DeterminantCheck
    configurations: list[BarJointConfiguration]
    methods: tuple[str, ...]

    @property
    def disagreements(self) -> list[str]:
        out = [] if self.determinant.agrees or self.determinant.status != "ok" else [
            "the rigidity determinant does not factor as the seed prints it"]
        return out + [f"{c.file}: {d}" for c in self.configurations for d in c.disagreements]

    def to_json(self) -> dict[str, Any]:
        return {"schema": SCHEMA, "methods": list(self.methods),
                "determinant": self.determinant.to_json(),
                "configurations": [c.to_json() for c in self.configurations],
                "disagreements": self.disagreements}
