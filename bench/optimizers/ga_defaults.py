#!/usr/bin/env python3
"""Choosing the GA's defaults by measurement: candidate settings of ares's `ga` on the test
functions of peers.py at 10, 20 and 40 dimensions (100,000 evaluations, median best f).

The candidates run on the tuning seeds 1001-1010, kept apart from the reporting seeds 1-10 of
peers.py, so the reported table is not the one the defaults were chosen on.

    cargo build --release -p ares-evo --example benchmark
    nice -n 10 python3 bench/optimizers/ga_defaults.py --out bench/optimizers/ga_defaults.json

The robot-task half of the first measurement (tournament 3 and uniform crossover, 2026) is
`results/optimizers/ga-defaults/` (see docs/optimisers.md).
"""
import argparse, json, statistics, subprocess, sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "target" / "release" / "examples" / "benchmark"

# Every candidate is tournament 3 (p 1), uniform crossover (0.8), 1 elite, mutation rate
# 1/n, population 100 unless it says otherwise.
CANDIDATES = {
    # the defaults before this measurement (and what the shipped GA experiments pin)
    "creep-0.05": {"mutation": "creep", "creep_width": 0.05},
    "creep-0.1": {"mutation": "creep", "creep_width": 0.1},
    "creep-0.02": {"mutation": "creep", "creep_width": 0.02},
    "creep-0.05-rate-0.01": {"mutation": "creep", "creep_width": 0.05, "mutation_probability": 0.01},
    "creep-0.05-pop-300": {"mutation": "creep", "creep_width": 0.05, "population": 300},
    "creep-0.02-t2": {"mutation": "creep", "creep_width": 0.02, "tournament_size": 2},
    "multi-scale-0.2": {"mutation": "multi-scale", "creep_width": 0.2},
    # the defaults now
    "multi-scale-0.1": {"mutation": "multi-scale", "creep_width": 0.1},
}
PROBLEMS = [(f, d) for f in ("sphere", "ellipsoid", "rosenbrock", "rastrigin") for d in (10, 20, 40)]


def run(params, function, dimension, seed, budget):
    out = subprocess.run(
        [str(EXAMPLE), "--optimizer", "ga", "--function", function, "--dimension", str(dimension),
         "--evaluations", str(budget), "--seed", str(seed), "--params", json.dumps(params)],
        check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["best"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="1001-1010", help="first-last (default %(default)s: tuning seeds)")
    ap.add_argument("--budget", type=int, default=100_000)
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    if not EXAMPLE.exists():
        sys.exit(f"{EXAMPLE} is missing: cargo build --release -p ares-evo --example benchmark")
    first, _, last = a.seeds.partition("-")
    seeds = list(range(int(first), int(last or first) + 1))
    table = {}
    print(f"{'candidate':<22}" + "".join(f"{f[:5]}-{d:<6}" for f, d in PROBLEMS))  # noqa: E501
    for name, params in CANDIDATES.items():
        row = {}
        for function, dimension in PROBLEMS:
            bests = [run(params, function, dimension, s, a.budget) for s in seeds]
            row[f"{function}-{dimension}"] = {"median": statistics.median(bests), "runs": bests}
        table[name] = {"params": params, "results": row}
        print(f"{name:<22}" + "".join(f"{row[f'{f}-{d}']['median']:<12.3g}" for f, d in PROBLEMS), flush=True)
    if a.out:
        a.out.write_text(json.dumps({"budget": a.budget, "seeds": seeds, "candidates": table}, indent=1) + "\n")


if __name__ == "__main__":
    main()
