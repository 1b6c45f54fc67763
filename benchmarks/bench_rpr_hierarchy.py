"""Benchmark of ``flexion rpr hierarchy``: the seconds of each level of our Singular script
(``m2scripts/flexion_rpr.lib`` through ``pipeline.backends.singular_rpr``) next to a
hand-written Singular script doing the same elimination (the seed's determinants, the charts,
the eliminant of q2 and its real roots), in the same run, and the whole command (with the
real poses isolated and, with ``--check``, each checked by the dual and numeric methods).

Run by hand::

    .venv/bin/python benchmarks/bench_rpr_hierarchy.py [--check] [FILE]

Default FILE: ``data/manipulators/seed001_design.toml`` (levels 1..4).  The hand-written
script does less: no singular points, no line multiplicity over Q(t), no radical or factors;
the table shows what each costs.  Measured on the seed's design (2 cores, Singular 4.3.1):
V_1 0.003 s; V_2 5.8 s against 0.04 s raw (the rank criterion for singular points, 60 minors,
is the cost); V_3 2.2 s against 0.75 s (radical, separating form, shape basis, factors);
V_4 6.3 s (the raw script stops at V_3); the whole Singular run 14 s against 0.8 s, the
command 15 s without checks, 30 s with the 10 engine checks.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.api import load, shakiness_hierarchy  # noqa: E402
from pipeline.backends.singular import run  # noqa: E402
from pipeline.backends.singular_rpr import hierarchy_script, number_text  # noqa: E402
from pipeline.shakiness.hierarchy import rational_design  # noqa: E402

RAW = """
system("--ticks-per-sec", 1000);
LIB "elim.lib"; LIB "rootsur.lib";
int t0 = rtimer;
ring r = 0,(q0,q1,q2,q3),dp;
matrix D[3][4] = %s;
ideal C;
int i, j, k;
for (i = 1; i <= 3; i++) {
  poly A = D[i,1]; poly B = D[i,2]; poly a = D[i,3]; poly b = D[i,4];
  C[i] = 2*A*a*q1^2 - 2*A*a*q0^2 + 4*A*b*q0*q1 - 4*B*a*q0*q1 - 2*B*b*q0^2 + 2*B*b*q1^2
         + (a^2+b^2)*(q0^2+q1^2) - 4*A*q0*q3 - 4*A*q1*q2 + 4*B*q0*q2 - 4*B*q1*q3
         + 4*a*q0*q3 - 4*a*q1*q2 - 4*b*q0*q2 - 4*b*q1*q3 + A^2 + B^2 + 4*q2^2 + 4*q3^2;
  kill A, B, a, b;
}
C[4] = q0^2 + q1^2 - 1;
matrix G = jacob(C);
proc swapped(matrix G, int j, poly f) { matrix H = G; ideal g = jacob(f);
  for (int k = 1; k <= 4; k++) { H[j,k] = g[k]; } return(det(H)); }
poly s = det(G);
int d1 = mult(std(s));
print("@@1:ms " + string(rtimer - t0));
ideal I2 = s;
for (j = 1; j <= 4; j++) { I2 = I2, swapped(G, j, s); }
int d2 = mult(std(I2)); int r2 = mult(std(sat(I2, ideal(q0, q1))[1]));
print("@@2:ms " + string(rtimer - t0));
ideal I3 = I2;
for (i = 2; i <= 5; i++) { for (j = 1; j <= 4; j++) { I3 = I3, swapped(G, j, I2[i]); } }
int d3 = mult(std(I3));
ring c = 0,(q0,q2,q3),dp;
map toChart = r, q0, 1, q2, q3;
ideal J = std(toChart(I3));
int n3 = vdim(J);
poly g = eliminate(J, q0*q3)[1];
ring u = 0,(q2),dp;
poly g = imap(c, g);
int nr = nrroots(g);
print("@@3:ms " + string(rtimer - t0));
print("@@raw " + string(d2) + " " + string(r2) + " " + string(d3) + " " + string(n3) + " " + string(nr));
"""

def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("file", nargs="?", default=str(REPO / "data/manipulators/seed001_design.toml"))
    p.add_argument("--check", action="store_true")
    args = p.parse_args()
    design = rational_design(load(args.file))
    ours = run(hierarchy_script(design, 4), 600)
    raw = run(RAW % ", ".join(number_text(x) for row in design for x in row), 600)
    t = time.monotonic()
    result = shakiness_hierarchy(args.file, 4, 600, check_poses=args.check)
    whole = time.monotonic() - t

    def step(out, k):
        now = out.tags.get(f"{k}:ms")
        before = out.tags.get(f"{k - 1}:ms") if k > 1 else ["0"]
        return None if not now or not before else (int(now[-1]) - int(before[-1])) / 1000

    print(f"{Path(args.file).name}: levels 1..4 (raw script: 1..3, no singular points, "
          "no radical, no factors)")
    print(f"{'step':<28}{'ours (s)':>10}{'raw Singular (s)':>18}{'ratio':>8}")
    for k in (1, 2, 3, 4):
        a, b = step(ours, k), step(raw, k)
        ratio = f"{a / b:.1f}" if a is not None and b else "-"
        print(f"{'V_' + str(k):<28}{a if a is not None else '-':>10}"
              f"{b if b is not None else '-':>18}{ratio:>8}")
    print(f"{'Singular process, total':<28}{ours.seconds:>10.2f}{raw.seconds:>18.2f}"
          f"{ours.seconds / raw.seconds:>8.1f}")
    print(f"{'flexion rpr hierarchy':<28}{whole:>10.2f}   (checks: {args.check}; status "
          f"{result.status}; raw found {raw.one('raw')})")

if __name__ == "__main__":
    main()
