"""Robot-steps per second of Experiment.evaluate (populations of 20 from a pycma loop, 4 trials
each, 2 threads) against the same evaluations inside `ares evolve` (CMA-ES, population 20,
-j 2, its per-generation evaluation time from fitness.jsonl), in interleaved rounds of 25
generations, per robot-step. The experiment (default bench/python/oa-still.toml, where every
genome stands still for every trial's 1000 steps, so that both do the same work) counts
evaluations only. Run from the repository's root after `cargo build --release`:

    python3 bench/python/evaluate_vs_evolve.py 5 [EXPERIMENT]
"""
import os
# numpy's OpenBLAS threads spin after pycma's linear algebra, taking cores from ares's threads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json, statistics, subprocess, sys, time, warnings
import numpy as np
warnings.filterwarnings("ignore")
import cma
import ares

ARES = "target/release/ares"
GENS, ROUNDS = 25, int(sys.argv[1]) if len(sys.argv) > 1 else 5
EXP = sys.argv[2] if len(sys.argv) > 2 else "bench/python/oa-still.toml"

def evolve_rate(r):
    out = f"target/bench-python/evolve-{r}-{time.time_ns()}"
    subprocess.run([ARES, "evolve", EXP, "-o", out, "--generations", str(GENS),
                    "-j", "2", "--quiet", "--seed", str(100 + r)], check=True, capture_output=True)
    run = json.load(open(f"{out}/run.json"))
    secs = sum(json.loads(l)["seconds"] for l in open(f"{out}/fitness.jsonl"))
    return run["robot_steps"] / secs

def python_rate(r):
    exp = ares.Experiment.load(EXP)
    low, high = exp.bounds  # ares's sigma 0.25 is of the genes' range
    es = cma.CMAEvolutionStrategy(np.zeros(exp.genome_length), 0.25 * float(np.mean(high - low)),
                                  {"popsize": 20, "bounds": [list(low), list(high)],
                                   "seed": 100 + r, "verbose": -9})
    spent = 0.0
    for g in range(GENS):
        x = np.array(es.ask())
        t = time.perf_counter()
        f = exp.evaluate(x, trials_seed=g, threads=2).fitness
        spent += time.perf_counter() - t
        es.tell(list(x), list(-f))
    return exp.robot_steps / spent

ev, py = [], []
for r in range(ROUNDS):
    ev.append(evolve_rate(r)); py.append(python_rate(r))
    print(f"round {r}: ares evolve {ev[-1]:.4g} robot-steps/s, evaluate {py[-1]:.4g}", flush=True)
me, mp = statistics.median(ev), statistics.median(py)
print(f"median: ares evolve {me:.4g}, Experiment.evaluate {mp:.4g} robot-steps/s; "
      f"evaluate's wall time per robot-step is {100 * (me / mp - 1):+.1f}% of evolve's")
