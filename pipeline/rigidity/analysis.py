"""``flexion infinitesimal``: first- and second-order rigidity of a framework at X, with the
generic rigidity of its graph beside it (``docs/background.md``, "Infinitesimal and
second-order rigidity" and "Generic rigidity")."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import Any

from pipeline import __version__
from pipeline.algebra.poly import Poly
from pipeline.backends.transcript import clock, taped
from pipeline.frameworks.model import Framework
from pipeline.rigidity.infinitesimal import flexes_and_stresses
from pipeline.rigidity.matrix import RigidityMatrix, rigidity_matrix
from pipeline.rigidity.numerical import numerical_flexes_and_stresses
from pipeline.rigidity.pebble import generic_rank_lower_bound, pebble_game
from pipeline.rigidity.second_order import SecondOrderVerdict, energy_forms, second_order_verdict

INFINITESIMAL_SCHEMA = "flexion-infinitesimal/1"


@dataclass
class GenericRigidity:
    """The graph's generic rigidity: ``method`` (pebble game or random rank), ``rank`` of
    the generic rigidity matrix (a proven lower bound for the random rank), ``full`` the
    rank of a generically rigid graph on these points, ``rigid`` (None if not applicable),
    the rigid ``components`` (plane pebble game only) and a ``note``."""

    method: str
    rank: int | None
    full: int | None
    rigid: bool | None
    components: list[list[str]] = dataclass_field(default_factory=list)
    note: str = ""

    def to_json(self) -> dict[str, Any]:
        return {"method": self.method, "rank": self.rank, "full_rank": self.full,
                "rigid": self.rigid, "components": self.components, "note": self.note}


@dataclass
class InfinitesimalResult:
    """The answer of ``flexion infinitesimal`` for one framework (keys in docs/commands.md)."""

    file: str
    name: str
    field: str
    exact: bool
    rows: list[str]
    columns: list[str]
    rank: int
    trivial_flexes: int
    flexes: list[dict[str, list[str]]]
    stresses: list[dict[str, str]]
    infinitesimally_rigid: bool
    second_order: SecondOrderVerdict
    generic: GenericRigidity
    tolerance: float | None
    seconds: float
    notes: list[str] = dataclass_field(default_factory=list)

    @property
    def verdict(self) -> str:
        """A plain-language verdict."""
        if self.infinitesimally_rigid:
            return "infinitesimally rigid"
        so = self.second_order
        if so.prestress_stable:
            return "prestress stable (hence second-order rigid and rigid)"
        if so.second_order_rigid:
            return "second-order rigid (hence rigid), not prestress stable"
        if so.second_order_rigid is False:
            return "second-order flexible: first and second order do not decide rigidity"
        return "not decided at second order"

    schema = INFINITESIMAL_SCHEMA

    @property
    def outcome(self) -> str:
        """The analysis outcome (:data:`pipeline.analyses.protocol.OUTCOMES`): ``ok`` when
        second-order rigidity is decided (True or False), else ``undecided``."""
        return "ok" if self.second_order.second_order_rigid is not None else "undecided"

    def to_json(self) -> dict[str, Any]:
        so = self.second_order
        fmt = _format
        return {
            "schema": INFINITESIMAL_SCHEMA, "outcome": self.outcome, "version": __version__, "file": self.file,
            "name": self.name, "field": self.field, "exact": self.exact,
            "tolerance": self.tolerance, "rows": self.rows, "columns": self.columns,
            "rank": self.rank, "trivial_flexes": self.trivial_flexes,
            "nontrivial_flexes": len(self.flexes), "self_stresses": len(self.stresses),
            "flexes": self.flexes, "stresses": self.stresses,
            "infinitesimally_rigid": self.infinitesimally_rigid,
            "prestress_stable": so.prestress_stable, "second_order_rigid": so.second_order_rigid,
            "second_order_criterion": so.criterion,
            "stress_combination": None if so.stress_combination is None else
            [fmt(x) for x in so.stress_combination],
            "energy_forms": [[[fmt(x) for x in row] for row in m] for m in so.forms],
            "dual_certificate": None if so.dual_certificate is None else
            [[fmt(x) for x in row] for row in so.dual_certificate],
            "generic": self.generic.to_json(), "verdict": self.verdict,
            "notes": self.notes, "seconds": round(self.seconds, 4)}


def _format(x: Poly | float) -> str:
    if isinstance(x, float):
        return f"{x:.12g}"
    return x.format(["a"])


def infinitesimal_analysis(fw: Framework, timeout: float = 60.0,
                           matrix: RigidityMatrix | None = None) -> InfinitesimalResult:
    """Rigidity matrix rank, nontrivial flexes, self-stresses, infinitesimal rigidity,
    prestress stability and second-order rigidity of ``fw`` at X (exact over the field of the
    coordinates; by the SVD within a stated tolerance for approximate coordinates), and the
    generic rigidity of its graph.  ``timeout`` bounds the one CAS call (the common zeros
    of the stress energies in the general second-order case); ``matrix``: R(X) of ``fw`` if
    it was already built."""
    start = clock()
    matrix = matrix or rigidity_matrix(fw)
    notes = []
    if fw.accuracy is None:
        fs = flexes_and_stresses(matrix)
        forms = energy_forms(matrix, fs.flexes, fs.stresses) if fs.flexes and fs.stresses else []
        so = second_order_verdict(forms, len(fs.flexes), fw.field, timeout)
        flexes, stresses, tol = fs.flexes, fs.stresses, None
        rank, trivial = fs.rank, fs.trivial_flexes
    else:
        nf = numerical_flexes_and_stresses(matrix)
        flexes, stresses, tol = nf.flexes, nf.stresses, nf.tolerance
        rank, trivial = nf.rank, nf.trivial_flexes
        so = _numerical_second_order(len(flexes), len(stresses), tol)
        notes.append(f"approximate coordinates (accuracy {fw.accuracy}): singular values "
                     f"<= {tol:.3g} are treated as zero (2 accuracy sqrt(nnz) + rounding)")
        if fw.equations:
            notes.append("the tolerance bounds the bar rows only, not the equation rows")
    return InfinitesimalResult(
        fw.file, fw.name, fw.field.describe(), fw.accuracy is None, list(matrix.row_labels),
        list(matrix.columns), rank, trivial, [_by_point(matrix, v) for v in flexes],
        [{lab: _format(x) for lab, x in zip(matrix.row_labels, w) if not _is_zero(x)}
         for w in stresses],
        not flexes, so, generic_rigidity(fw), tol, clock() - start, notes)


def _is_zero(x: Poly | float) -> bool:
    return x == 0 if isinstance(x, float) else x.is_zero()


def _by_point(matrix: RigidityMatrix, v: list) -> dict[str, list[str]]:
    d = matrix.dimension
    return {p: [_format(v[d * i + k]) for k in range(d)] for i, p in enumerate(matrix.points)}


def _numerical_second_order(k: int, s: int, tol: float) -> SecondOrderVerdict:
    if k == 0:
        return SecondOrderVerdict(True, True, f"infinitesimally rigid within the tolerance {tol:.3g}")
    if s == 0:
        return SecondOrderVerdict(False, False, "no self-stress within the tolerance: every "
                                  "infinitesimal flex extends to a second-order flex")
    return SecondOrderVerdict(None, None, "not decided for approximate coordinates: the "
                              "stress energies would be compared with zero in floating point "
                              "(give exact coordinates)")


@taped("rigidity.generic_rigidity")
def generic_rigidity(fw: Framework) -> GenericRigidity:
    """Generic rigidity of the bar graph (points joined by bars; pinned points joined to each
    other, the ground being rigid): the (2, 3)-pebble game in the plane, the rank at random
    coordinates modulo a prime in space.  Not applicable with derived points or guidance
    equations, which are not bars between points."""
    if fw.derived or fw.equations:
        return GenericRigidity("none", None, None, None,
                               note="not applicable: derived points and guidance equations "
                                    "are not bars between points")
    names = list(fw.points)
    index = {p: i for i, p in enumerate(names)}
    edges = [(index[p], index[q]) for p, q in fw.bars]
    pins = [index[p] for p in fw.pinned or []]
    edges += [(a, b) for i, a in enumerate(pins) for b in pins[i + 1:]]
    n, d = len(names), fw.dimension
    full = d * n - d * (d + 1) // 2 if n >= d + 1 else n * (n - 1) // 2
    if d == 2:
        game = pebble_game(n, edges)
        return GenericRigidity("pebble game (2, 3), Laman", game.independent, full,
                               game.independent == full,
                               [[names[i] for i in c] for c in game.components],
                               "the pinned points are joined to each other" if pins else "")
    rank = generic_rank_lower_bound(n, edges, d)
    rigid = True if rank == full else (False if len(edges) < full else None)
    return GenericRigidity("rank at random coordinates modulo 2^31 - 1", rank, full, rigid,
                           note="a proven lower bound of the generic rank; equal to it with "
                                "high probability (Schwartz-Zippel); 'not rigid' is proven only "
                                "by fewer bars than the full rank" + ("; the pinned points are joined to each other"
                                            if pins else ""))
