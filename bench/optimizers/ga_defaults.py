#!/usr/bin/env python3
"""Choosing the GA's defaults by measurement: candidate settings of ares's `ga` on the test
functions of peers.py (seeds 1-10, 100,000 evaluations, median best f).

    cargo build --release -p ares-evo --example benchmark
    nice -n 10 python3 bench/optimizers/ga_defaults.py --out bench/optimizers/ga_defaults.json

The robot-task half of the measurement is `results/ga-defaults/` (see the README).
"""
import argparse, json, statistics, subprocess, sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "target" / "release" / "examples" / "benchmark"

CANDIDATES = {
    # the defaults before this measurement
    "t2-p0.75-1pt-c0.1": {"tournament_size": 2, "tournament_probability": 0.75},
    "t3-p1-1pt-c0.1": {"tournament_size": 3, "tournament_probability": 1.0},
    "t3-p1-uni-c0.1": {"tournament_size": 3, "tournament_probability": 1.0, "crossover": "uniform"},
    "t3-p1-1pt-c0.05": {"tournament_size": 3, "tournament_probability": 1.0, "creep_width": 0.05},
    "t5-p1-1pt-c0.1": {"tournament_size": 5, "tournament_probability": 1.0},
    "t3-p1-uni-c0.05": {"tournament_size": 3, "tournament_probability": 1.0, "crossover": "uniform", "creep_width": 0.05},
}
PROBLEMS = [("sphere", 10), ("ellipsoid", 10), ("rosenbrock", 10), ("rastrigin", 10), ("rastrigin", 30)]


def run(params, function, dimension, seed, budget):
    out = subprocess.run(
        [str(EXAMPLE), "--optimizer", "ga", "--function", function, "--dimension", str(dimension),
         "--evaluations", str(budget), "--seed", str(seed), "--params", json.dumps(params)],
        check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["best"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--budget", type=int, default=100_000)
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    if not EXAMPLE.exists():
        sys.exit(f"{EXAMPLE} is missing: cargo build --release -p ares-evo --example benchmark")
    table = {}
    print(f"{'candidate':<22}" + "".join(f"{f[:5]}-{d:<6}" for f, d in PROBLEMS))
    for name, params in CANDIDATES.items():
        row = {}
        for function, dimension in PROBLEMS:
            bests = [run(params, function, dimension, s, a.budget) for s in range(1, a.seeds + 1)]
            row[f"{function}-{dimension}"] = {"median": statistics.median(bests), "runs": bests}
        table[name] = {"params": params, "results": row}
        print(f"{name:<22}" + "".join(f"{row[f'{f}-{d}']['median']:<12.3g}" for f, d in PROBLEMS), flush=True)
    if a.out:
        a.out.write_text(json.dumps({"budget": a.budget, "seeds": a.seeds, "candidates": table}, indent=1) + "\n")


if __name__ == "__main__":
    main()
