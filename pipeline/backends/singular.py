"""Singular back-end: scripts that call ``m2scripts/flexion.lib``.

Only :class:`~pipeline.polysystem.PolySystem` objects come in; the script text is made of
generated names (``a``, ``z1``...) and rationals printed by :meth:`Poly.format`.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..polysystem import PolySystem
from .runner import CasOutput, run_script, scripts_dir

NAME = "Singular"
ERROR_MARKER = "   ? "


@dataclass(frozen=True)
class LocalGerm:
    """Local dimension and (if 0-dimensional) multiplicity of ``V(I)`` at X."""

    dimension: int
    multiplicity: int | None
    seconds: float
    version: str


@dataclass(frozen=True)
class GlobalAnswer:
    """Result of ``globalMultiplicity`` in ``flexion.lib`` (see its header)."""

    route: str
    global_dimension: int
    isolated: bool
    multiplicity: int | None
    components: int
    conjugates: int
    seconds: float
    version: str


def _version(out: CasOutput) -> str:
    v = out.one("version")
    return f"Singular {v[0]}.{v[1]}.{v[2]} ({v})" if len(v) == 4 and v.isdigit() else f"Singular {v}"


def _header(library: str = "flexion.lib") -> str:
    lib = scripts_dir() / library
    return (f'LIB "{lib}";\n'
            f'print("@@version " + string(system("version")));\n')


def _global_ring(system: PolySystem) -> str:
    """Ring over Q with the field generator ``a`` as a variable; ideal I includes minpoly(a)."""
    names = system.unknown_names()
    if system.field is not None:
        names = ["a"] + names
    gens = system.equation_texts()
    mX = system.maximal_ideal_texts()
    ev = system.point_texts()
    if system.field is not None:
        gens = gens + [system.minpoly_text()]
        mX = [system.minpoly_text()] + mX
        ev = ["a"] + ev
    return (f"ring R = 0,({','.join(names)}),dp;\n"
            f"ideal I = {_ideal(gens)};\n"
            f"ideal mX = {_ideal(mX)};\n"
            f"ideal ev = {_ideal(ev)};\n")


def _local_ring(system: PolySystem) -> str:
    """Ring over Q or over (0,a) with minpoly; global order (localGerm switches to ds)."""
    names = ",".join(system.unknown_names())
    if system.field is None:
        ring = f"ring R = 0,({names}),dp;\n"
    else:
        ring = f"ring R = (0,a),({names}),dp;\nminpoly = {system.minpoly_text()};\n"
    return (ring + f"ideal I = {_ideal(system.equation_texts())};\n"
            f"ideal pt = {_ideal(system.point_texts())};\n")


def _ideal(gens: list[str]) -> str:
    return ",\n  ".join(gens) if gens else "0"


def run(script: str, timeout: float) -> CasOutput:
    """Run a Singular script (the sentinel and ``quit;`` are appended) with a time limit."""
    return run_script(NAME, ["Singular", "-q", "--no-warn", "-t"], script + 'print("@@done");\nquit;\n',
                      ".sing", timeout, ERROR_MARKER)


def local_germ_script(system: PolySystem) -> str:
    return (_header("flexion_local.lib") + _local_ring(system) +
            "list answer = localGerm(I, pt);\n"
            'print("@@dim " + string(answer[1]));\n'
            'print("@@vdim " + string(answer[2]));\n')


def local_germ(system: PolySystem, timeout: float) -> LocalGerm:
    """Local dimension and multiplicity at X by a local standard basis (``localGerm``)."""
    out = run(local_germ_script(system), timeout)
    d, mu = int(out.one("dim")), int(out.one("vdim"))
    return LocalGerm(d, mu if d == 0 else None, out.seconds, _version(out))


def isolated_by_saturation(system: PolySystem, timeout: float) -> tuple[bool, float, str]:
    """Whether X is isolated in V(I), by ``I : m_X^infinity`` (``isolatedBySaturation``)."""
    script = (_header() + _global_ring(system) +
              'print("@@isolated " + string(isolatedBySaturation(I, mX)[1]));\n')
    out = run(script, timeout)
    return out.one("isolated") == "1", out.seconds, _version(out)


def global_multiplicity_script(system: PolySystem) -> str:
    return (_header() + _global_ring(system) +
            "list answer = globalMultiplicity(I, mX, ev);\n" +
            "".join(f'print("@@{k} " + string(answer[{i}]));\n' for i, k in
                    enumerate(["route", "gdim", "isolated", "mult", "ncomp", "ndeg"], start=1)))


def global_multiplicity(system: PolySystem, timeout: float) -> GlobalAnswer:
    """The 3-step algorithm of seed 001 (``globalMultiplicity`` in flexion.lib)."""
    out = run(global_multiplicity_script(system), timeout)
    iso = out.one("isolated") == "1"
    mult = int(out.one("mult"))
    return GlobalAnswer(out.one("route"), int(out.one("gdim")), iso, mult if iso else None,
                        int(out.one("ncomp")), int(out.one("ndeg")), out.seconds, _version(out))
