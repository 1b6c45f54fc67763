"""Benchmark of ``flexion rpr hierarchy``: the seconds of each level of our Singular script
(``m2scripts/flexion_rpr.lib`` through ``pipeline.backends.singular_rpr``) next to a
hand-written Singular script doing the same elimination (the seed's determinants, the charts,
the eliminant of q2 and its real roots), in the same run, and the whole command (with the
real poses isolated and, with ``--check``, each checked by the dual and numeric methods).

Run by hand::

    .venv/bin/python benchmarks/bench_rpr_hierarchy.py [--check] [FILE]

Default FILE: ``data/manipulators/seed001_design.toml`` (levels 1..4).  The hand-written
script does the same steps with plain ``std`` and no library: the seed's determinants, the
degree, the line multiplicity over Q(t), the rest by saturation, the rank criterion for
singular points (V_1, V_2), the chart eliminant of V_3 with its radical, real roots, factors
and shape basis, and V_4 (whose chart part must be empty).  Measured on the seed's design
(2 cores, Singular 4.3.1, nothing else running):

    step      ours (s)   raw Singular (s)   ratio
    V_1          0.063            0.002       32    (modStd's start-up)
    V_2          0.228            3.529       0.1   (modStd for the 60 minors of the rank criterion)
    V_3          0.330            1.599       0.2   (no radical: the eliminant on the chart ideal
                                                     is squarefree of degree 32)
    V_4          4.453            2.113       2.1   (ours also tests each new condition for
                                                     membership and looks at both charts)
    total        5.09             7.27        0.7
    command      5.63  (without checks)

On the design base (0,0), (4,-1), (2,5), platform (1,-2), (-1,1), (3,2): V_3 1.44 s against
8.33 s raw.  Before finitePart skipped the radical of a radical chart ideal, V_3 took 1.82 s on
the seed's design and 6.46 s on that one (the radical 5.3 s of it); before the rank criterion
used modStd, V_2 took 5.8 s.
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
LIB "elim.lib"; LIB "primdec.lib"; LIB "rootsur.lib";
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
proc lineMult(ideal I) { def R0 = basering; ring T = (0,t),(q0,q1),ds;
  map m = R0, q0, q1, 1, t; ideal J = std(m(I)); int d = dim(J); int e = 0;
  if (d >= 0) { e = mult(J); } setring R0; return(list(d, e)); }
proc rest(ideal I) { ideal J = std(intersect(sat(I, q0)[1], sat(I, q1)[1]));
  return(list(dim(J) - 1, mult(J))); }
proc singular(ideal I, int c) { ideal K = I + minor(jacob(I), c);
  return(list(dim(std(K + ideal(q1 - 1))), dim(std(K + ideal(q0 - 1, q1))))); }
proc newConditions(ideal F) { ideal N; int i, j;
  for (i = 1; i <= size(F); i++) { for (j = 1; j <= 4; j++) { N = N, swapped(G, j, F[i]); } }
  return(simplify(N, 2)); }
poly s = det(G);
list L1 = mult(std(s)), lineMult(s), rest(s), singular(s, 1);
print("@@1:ms " + string(rtimer - t0));
ideal F2 = newConditions(s);
ideal I2 = s, F2;
list L2 = mult(std(I2)), lineMult(I2), rest(I2), singular(I2, 2);
print("@@2:ms " + string(rtimer - t0));
ideal F3 = newConditions(F2);
ideal I3 = I2, F3;
list L3 = mult(std(I3)), lineMult(I3);
ring c = 0,(q0,q2,q3),dp;
map toChart = r, q0, 1, q2, q3;
ideal J = std(toChart(I3));
int n3 = vdim(J);
ideal Rad = std(radical(J));
int d3 = vdim(Rad);
poly g = eliminate(Rad, q0*q3)[1];
ring u = 0,(q2),dp;
poly g = imap(c, g);
int nr = nrroots(g);
list fa = factorize(g, 1);
setring c;
ring W = 0,(q0,q2,q3),lp;
ideal Rad = imap(c, Rad);
option(redSB);
ideal shape = std(Rad);
setring r;
print("@@3:ms " + string(rtimer - t0));
ideal I4 = I3, newConditions(F3);
list L4 = mult(std(I4)), lineMult(I4);
setring c;
ideal J4 = std(toChart(I4));
int d4 = dim(J4);
print("@@4:ms " + string(rtimer - t0));
print("@@raw " + string(n3) + " points, " + string(d3) + " distinct, " + string(nr) + " real; V4 chart dim " + string(d4));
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

    print(f"{Path(args.file).name}: levels 1..4, the same steps in both (the raw script: "
          "plain std everywhere, no library)")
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
