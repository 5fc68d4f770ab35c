#!/usr/bin/env python3
"""ares against pyribs on pyribs's sphere benchmark with linear-projection descriptors.

    pip install ribs numpy
    python3 bench/qd-pyribs/compare.py --iterations 1000 --seeds 10

Runs pyribs's own configurations from its `examples/sphere.py` (`map_elites`,
`line_map_elites`, `cma_me_imp_mu`: a 100 x 100 GridArchive over +-dim/2*5.12, 540 solutions
an iteration, x0 = 0, sigma 0.5) and the same problem through ares's optimisers (the example
`crates/evo/examples/qd_sphere.rs`, which documents what differs: bounded genomes, a uniform
start), for the same number of iterations and so of evaluations, over `--seeds` seeds each.
Prints, per method, the median and the range over seeds of the QD-score and the coverage at
the end, and of the optimiser's overhead per evaluation (ask and tell, without the fitness,
which costs nearly nothing here), then the ratios ares / pyribs of the medians. Single
threaded on both sides (OPENBLAS_NUM_THREADS=1 and friends are set before numpy loads).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
from ribs.archives import GridArchive  # noqa: E402
from ribs.emitters import EvolutionStrategyEmitter, GaussianEmitter, IsoLineEmitter  # noqa: E402
from ribs.schedulers import Scheduler  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def sphere(solutions):
    """pyribs's examples/sphere.py `sphere`, objectives and measures only."""
    dim = solutions.shape[1]
    shift = 5.12 * 0.4
    best_obj = 0.0
    worst_obj = (-5.12 - shift) ** 2 * dim
    raw = np.sum(np.square(solutions - shift), axis=1)
    objectives = (raw - worst_obj) / (best_obj - worst_obj) * 100
    clipped = solutions.copy()
    mask = (clipped < -5.12) | (clipped > 5.12)
    clipped[mask] = 5.12 / clipped[mask]
    measures = np.concatenate(
        (
            np.sum(clipped[:, : dim // 2], axis=1, keepdims=True),
            np.sum(clipped[:, dim // 2 :], axis=1, keepdims=True),
        ),
        axis=1,
    )
    return objectives, measures


def pyribs_run(method, seed, dim, iterations):
    max_bound = dim / 2 * 5.12
    bounds = [(-max_bound, max_bound)] * 2
    archive = GridArchive(solution_dim=dim, dims=(100, 100), ranges=bounds, seed=seed)
    x0 = np.zeros(dim)
    seeds = np.random.SeedSequence(seed).spawn(15)
    if method == "map-elites":
        emitters = [GaussianEmitter(archive, x0=x0, sigma=0.5, batch_size=540, seed=seeds[0])]
    elif method == "line-map-elites":
        emitters = [
            IsoLineEmitter(
                archive, x0=x0, iso_sigma=0.5, line_sigma=0.2, batch_size=540, seed=seeds[0]
            )
        ]
    elif method == "cma-me":
        emitters = [
            EvolutionStrategyEmitter(
                archive,
                x0=x0,
                sigma0=0.5,
                ranker="2imp",
                selection_rule="mu",
                restart_rule="no_improvement",
                batch_size=36,
                seed=s,
            )
            for s in seeds
        ]
    else:
        raise ValueError(method)
    scheduler = Scheduler(archive, emitters)
    optimizer = evaluation = 0.0
    evaluations = 0
    for _ in range(iterations):
        t = time.perf_counter()
        solutions = scheduler.ask()
        optimizer += time.perf_counter() - t
        t = time.perf_counter()
        objectives, measures = sphere(solutions)
        evaluation += time.perf_counter() - t
        evaluations += len(solutions)
        t = time.perf_counter()
        scheduler.tell(objectives, measures)
        optimizer += time.perf_counter() - t
    stats = archive.stats
    return {
        "qd_score": float(stats.qd_score),
        "coverage": float(stats.coverage),
        "best": float(stats.obj_max),
        "evaluations": evaluations,
        "overhead_us": optimizer / evaluations * 1e6,
    }


def ares_run(binary, method, seed, dim, iterations):
    out = subprocess.run(
        [binary, "--kind", method, "--seed", str(seed), "--dim", str(dim),
         "--iterations", str(iterations)],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


def summary(values):
    return statistics.median(values), min(values), max(values)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=1000)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--dim", type=int, default=100)
    parser.add_argument("--methods", default="map-elites,line-map-elites,cma-me")
    parser.add_argument("--json", help="also write every run to this file")
    args = parser.parse_args()
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "ares-evo", "--example", "qd_sphere"],
        check=True, cwd=ROOT,
    )
    binary = os.environ.get("ARES_QD_SPHERE") or str(
        ROOT / "target" / "release" / "examples" / "qd_sphere"
    )
    # Warm up: numba compiles pyribs's archive operations on first use.
    for method in args.methods.split(","):
        pyribs_run(method, 0, args.dim, 3)
    runs = []
    for method in args.methods.split(","):
        for seed in range(1, args.seeds + 1):
            for library, run in (("pyribs", pyribs_run), ("ares", None)):
                r = (
                    run(method, seed, args.dim, args.iterations)
                    if run
                    else ares_run(binary, method, seed, args.dim, args.iterations)
                )
                runs.append({"library": library, "method": method, "seed": seed, **r})
                print(f"{library:6} {method:15} seed {seed:2}: QD {r['qd_score']:10.1f} "
                      f"coverage {r['coverage']:.4f} overhead {r['overhead_us']:7.2f} us/eval",
                      file=sys.stderr, flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(runs, indent=1))
    print(f"\n{args.iterations} iterations x 540 = {args.iterations * 540} evaluations, "
          f"{args.seeds} seeds, dim {args.dim}: median [min, max]\n")
    print(f"{'method':15} {'library':7} {'QD-score':>30} {'coverage':>26} {'us/eval':>26}")
    for method in args.methods.split(","):
        med = {}
        for library in ("pyribs", "ares"):
            rs = [r for r in runs if r["method"] == method and r["library"] == library]
            q, c, o = (summary([r[k] for r in rs]) for k in ("qd_score", "coverage", "overhead_us"))
            med[library] = (q[0], c[0], o[0])
            print(f"{method:15} {library:7} {q[0]:10.1f} [{q[1]:8.1f}, {q[2]:8.1f}] "
                  f"{c[0]:8.4f} [{c[1]:.4f}, {c[2]:.4f}] {o[0]:8.2f} [{o[1]:6.2f}, {o[2]:6.2f}]")
        a, p = med["ares"], med["pyribs"]
        print(f"{method:15} ares/pyribs: QD-score {a[0] / p[0]:.3f}, coverage {a[1] / p[1]:.3f}, "
              f"overhead {a[2] / p[2]:.3f}")


if __name__ == "__main__":
    main()
