"""Study: the third level V_3 of the shakiness hierarchy for random integer 3-RPR designs.

Husty (2023) wrote that third-order flexibility (poses on V_3, multiplicity 4) can be reached
by any design but that "neither the conditions nor the number of corresponding poses are
known"; the design of seed 001 has 32 such poses, 10 of them real.  This script runs
``flexion rpr hierarchy`` (levels 1..3, no engine checks) on random designs with integer
coordinates in [-R, R], drawn with a fixed seed, and records per design: the line
q0 = q1 = 0 in V_3 with its multiplicity, the points off the line in each chart (with
multiplicity, distinct), the real ones (Singular's ``nrroots`` and sympy's isolation, both
exact), and the degrees of the eliminant's irreducible factors.  It then prints the
distribution of the counts and lists the designs that differ from the common count.

Run by hand (about 10 s per design on 2 cores; resumable: designs already in OUT are
skipped)::

    .venv/bin/python studies/rpr_v3_random.py [--count 100] [--seed 2026] [--range 5]
        [--out docs/studies/rpr_v3_random.jsonl]

The page ``docs/rpr_v3_study.md`` describes the run that is stored in the repository.
"""

from __future__ import annotations

import argparse
import collections
import json
import random
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.api import from_dict, shakiness_hierarchy  # noqa: E402


def random_design(rng: random.Random, bound: int) -> dict[str, list[list[int]]]:
    """Base and platform points with integer coordinates in [-bound, bound]."""
    pick = lambda: [rng.randint(-bound, bound), rng.randint(-bound, bound)]  # noqa: E731
    return {"base": [pick() for _ in range(3)], "platform": [pick() for _ in range(3)]}


def collinear(points: list[list[int]]) -> bool:
    (x1, y1), (x2, y2), (x3, y3) = points
    return (x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1) == 0


def v3_record(design: dict[str, list[list[int]]], timeout: float) -> dict:
    """What V_3 of the design is: the line, the points per chart, the real points."""
    model = from_dict(dict(design, name="random design"), "random design")
    r = shakiness_hierarchy(model, levels=3, timeout=timeout, check_poses=False)
    rec = {"design": design, "status": r.status, "error": r.error,
           "seconds": round(r.seconds, 2), "degenerate_triangle":
           collinear(design["base"]) or collinear(design["platform"])}
    if r.status != "ok":
        return rec
    rec["stopped"] = r.stopped
    rec["levels"] = [{"level": lv.level, "dimension": lv.dimension, "degree": lv.degree,
                      "line_multiplicity": lv.line[1], "rest": list(lv.rest)}
                     for lv in r.levels]
    v3 = next((lv for lv in r.levels if lv.level == 3), None)
    if v3 is None:
        return rec
    rec["v3_rest_dimension"] = v3.rest[0]
    rec["v3_line_multiplicity"] = v3.line[1]
    rec["charts"] = [{"chart": p.data.chart, "length": p.data.length,
                      "distinct": p.data.distinct, "real": p.data.real_roots,
                      "real_sympy": p.real_roots_sympy,
                      "factor_degrees": [len(f) - 1 for f in p.data.factors]}
                     for p in v3.parts]
    rec["v3_points"] = sum(c["distinct"] for c in rec["charts"]) if v3.rest[0] == 0 else None
    rec["v3_length"] = sum(c["length"] for c in rec["charts"]) if v3.rest[0] == 0 else None
    rec["v3_real"] = sum(c["real"] for c in rec["charts"]) if v3.rest[0] == 0 else None
    return rec


# Designs of special shape, to see where the count of V_3 changes (run with --special).
SPECIAL = {
    "seed 001 design": {"base": [[0, 0], [3, 0], [1, 3]], "platform": [[0, 0], [1, 0], [2, 1]]},
    "collinear base": {"base": [[0, 0], [3, 0], [5, 0]], "platform": [[0, 0], [1, 0], [2, 1]]},
    "collinear platform": {"base": [[0, 0], [3, 0], [1, 3]], "platform": [[0, 0], [1, 0], [3, 0]]},
    "both collinear": {"base": [[0, 0], [3, 0], [5, 0]], "platform": [[0, 0], [1, 0], [3, 0]]},
    "congruent triangles": {"base": [[0, 0], [3, 0], [1, 3]], "platform": [[0, 0], [3, 0], [1, 3]]},
    "mirror-congruent triangles": {"base": [[0, 0], [3, 0], [1, 3]],
                                   "platform": [[0, 0], [3, 0], [1, -3]]},
    "similar triangles (ratio 2)": {"base": [[0, 0], [4, 0], [2, 6]],
                                    "platform": [[0, 0], [2, 0], [1, 3]]},
    "equilateral-like isosceles pair": {"base": [[0, 0], [4, 0], [2, 3]],
                                        "platform": [[0, 0], [2, 0], [1, 2]]},
    "coincident platform points": {"base": [[0, 0], [3, 0], [1, 3]],
                                   "platform": [[0, 0], [0, 0], [2, 1]]},
    "symmetric design": {"base": [[0, 0], [2, 0], [1, 3]], "platform": [[-1, 1], [3, 1], [1, -4]]},
}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--count", type=int, default=100)
    p.add_argument("--seed", type=int, default=2026)
    p.add_argument("--range", type=int, default=5, dest="bound")
    p.add_argument("--timeout", type=float, default=300.0)
    p.add_argument("--out", default=None,
                   help="JSON lines file (default docs/studies/rpr_v3_random.jsonl, or "
                        "docs/studies/rpr_v3_special.jsonl with --special)")
    p.add_argument("--special", action="store_true",
                   help="run the designs of special shape (SPECIAL) instead of random ones")
    p.add_argument("--search", type=int, default=0, metavar="N",
                   help="after the random designs, N steps of a local search for more real "
                        "points: move one coordinate of the best design so far by +-1 "
                        "(written to docs/studies/rpr_v3_search.jsonl)")
    args = p.parse_args()
    if args.out is None:
        args.out = str(REPO / "docs/studies" / ("rpr_v3_special.jsonl" if args.special
                                                 else "rpr_v3_random.jsonl"))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = {}
    if out.exists():
        for line in out.read_text().splitlines():
            rec = json.loads(line)
            done[json.dumps(rec["design"], sort_keys=True)] = rec
    rng = random.Random(args.seed)
    records = []
    designs = (list(SPECIAL.values()) if args.special else
               [random_design(rng, args.bound) for _ in range(args.count)])
    labels = list(SPECIAL) if args.special else [None] * len(designs)
    for i, design in enumerate(designs):
        key = json.dumps(design, sort_keys=True)
        if key in done:
            records.append(done[key])
            continue
        t = time.monotonic()
        rec = v3_record(design, args.timeout)
        rec["index"] = i
        if labels[i]:
            rec["label"] = labels[i]
        records.append(rec)
        with out.open("a") as f:
            f.write(json.dumps(rec) + "\n")
        print(f"{i:3d} {time.monotonic() - t:6.1f} s  points {rec.get('v3_points')}  "
              f"real {rec.get('v3_real')}  line {rec.get('v3_line_multiplicity')}  "
              f"{rec['status']}", flush=True)
    summarise(records)
    if args.search:
        local_search(records, args.search, args.timeout, random.Random(args.seed + 1),
                     out.with_name("rpr_v3_search.jsonl"))


def local_search(records: list[dict], steps: int, timeout: float, rng: random.Random,
                 out: Path) -> None:
    """Hill climbing on the real count of V_3: from the design with the most real points,
    move one coordinate by +-1 and keep the move if the count does not drop (a tie is kept,
    to walk across plateaus)."""
    ok = [r for r in records if r["status"] == "ok" and r.get("v3_real") is not None]
    best = max(ok, key=lambda r: r["v3_real"])
    print(f"\nlocal search from {best['design']} ({best['v3_real']} real)")
    for step in range(steps):
        design = json.loads(json.dumps(best["design"]))
        key = rng.choice(("base", "platform"))
        i, k = rng.randrange(3), rng.randrange(2)
        design[key][i][k] += rng.choice((-1, 1))
        rec = v3_record(design, timeout)
        rec["index"] = step
        with out.open("a") as f:
            f.write(json.dumps(rec) + "\n")
        real = rec.get("v3_real")
        print(f"step {step:3d}: real {real} (best {best['v3_real']})", flush=True)
        if real is not None and rec.get("v3_points") == 32 and real >= best["v3_real"]:
            best = rec
    print(f"largest real count found: {best['v3_real']} for {best['design']}")


def summarise(records: list[dict]) -> None:
    ok = [r for r in records if r["status"] == "ok" and r.get("v3_points") is not None]
    print(f"\n{len(records)} designs, {len(ok)} with a finite V_3 off the line")
    for key in ("v3_points", "v3_length", "v3_line_multiplicity", "v3_real"):
        counts = collections.Counter(r[key] for r in ok)
        print(f"{key:22s} " + ", ".join(f"{k}: {n}" for k, n in sorted(counts.items())))
    best = max(ok, key=lambda r: r["v3_real"], default=None)
    if best is not None:
        print(f"largest real count {best['v3_real']}: {best['design']}")
    for r in records:
        if r not in ok or r["v3_points"] != 32 or r["v3_line_multiplicity"] != 3:
            print("differs:", json.dumps({k: r.get(k) for k in
                  ("index", "label", "design", "status", "v3_rest_dimension", "v3_points", "v3_length",
                   "v3_line_multiplicity", "charts", "degenerate_triangle")}))


if __name__ == "__main__":
    main()
