#!/usr/bin/env python3
"""Peer comparison of ares's optimisers with pycma (IPOP-CMA-ES) and DEAP (eaSimple GA).

Every run minimises one test function for a fixed budget of evaluations and records the
lowest f seen within that budget. Runs are sequential (the machine is shared); run the
script under `nice -n 10`. See README.md in this folder for the exact setups.

    nice -n 10 python3 peers.py --tools pycma,deap --out peers.json
    nice -n 10 python3 peers.py --tools ares --ares openai-es --seeds 1-3 --out ares.json
    nice -n 10 python3 peers.py --tools ares --ares ga --ares-tag old-defaults \
        --ares-params '{"mutation": "creep", "creep_width": 0.05}' --update --out peers.json
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import time

import numpy as np

# name -> (f(x) for a numpy vector, (lo, hi) of every coordinate)
FUNCTIONS = {
    "sphere": (lambda x: float(np.dot(x, x)), (-5.0, 5.0)),
    "ellipsoid": (
        lambda x: float(np.dot(1e6 ** (np.arange(len(x)) / (len(x) - 1)), x * x)),
        (-5.0, 5.0),
    ),
    "rosenbrock": (
        lambda x: float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2)),
        (-5.0, 10.0),
    ),
    "rastrigin": (
        lambda x: float(10.0 * len(x) + np.sum(x * x - 10.0 * np.cos(2.0 * math.pi * x))),
        (-5.12, 5.12),
    ),
}

# (function, dimension) pairs of the full comparison: every function at 10, 20 and 40 dimensions
DIMENSIONS = [10, 20, 40]
PROBLEMS = [(function, dimension) for function in FUNCTIONS for dimension in DIMENSIONS]

ARES_OPTIMIZERS = ["ga", "cmaes", "sep-cmaes", "openai-es"]


class BudgetSpent(Exception):
    """Raised by `Counted` on the first evaluation past the budget, to stop a peer's loop."""


class Counted:
    """The objective as a peer sees it: counts evaluations, keeps the lowest f within the
    budget, and stops the peer (raising `BudgetSpent`) when it asks for one more."""

    def __init__(self, f, budget):
        self.f, self.budget = f, budget
        self.evaluations = 0
        self.best = math.inf

    def __call__(self, x):
        if self.evaluations >= self.budget:
            raise BudgetSpent()
        self.evaluations += 1
        value = self.f(np.asarray(x, dtype=float))
        self.best = min(self.best, value)
        return value


def run_pycma(function, dimension, seed, budget):
    """IPOP-CMA-ES as pycma's `fmin` runs it: restarts with a doubled population, each from a
    new uniform start point, until the budget is spent."""
    import cma

    f, (lo, hi) = FUNCTIONS[function]
    objective = Counted(f, budget)
    rng = np.random.default_rng(seed)
    x0 = lambda: rng.uniform(lo, hi, dimension)  # noqa: E731  (called again on each restart)
    options = {"bounds": [lo, hi], "seed": seed, "maxfevals": budget, "verbose": -9}
    try:
        # 20 restarts are more than 100,000 evaluations allow in these dimensions (the
        # population doubles each time); Counted stops the run at the budget.
        cma.fmin(objective, x0, (hi - lo) / 4, options=options, restarts=20, incpopsize=2)
    except BudgetSpent:
        pass
    return objective


def run_deap(function, dimension, seed, budget):
    """DEAP's `eaSimple` as its tutorial sets it up, with real-valued genes (see README.md)."""
    from deap import algorithms, base, creator, tools

    f, (lo, hi) = FUNCTIONS[function]
    objective = Counted(f, budget)
    random.seed(seed)  # DEAP draws from Python's global generator
    if not hasattr(creator, "FitnessMin"):
        creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
        creator.create("Individual", list, fitness=creator.FitnessMin)

    def clip(operator):
        def clipped(*args, **kwargs):
            children = operator(*args, **kwargs)
            for child in children:
                child[:] = [min(max(g, lo), hi) for g in child]
            return children

        return clipped

    toolbox = base.Toolbox()
    toolbox.register("gene", random.uniform, lo, hi)
    toolbox.register("individual", tools.initRepeat, creator.Individual, toolbox.gene, dimension)
    toolbox.register("population", tools.initRepeat, list, toolbox.individual)
    toolbox.register("evaluate", lambda ind: (objective(ind),))
    toolbox.register("mate", tools.cxTwoPoint)
    toolbox.register("mutate", tools.mutGaussian, mu=0.0, sigma=0.1 * (hi - lo), indpb=1.0 / dimension)
    toolbox.register("select", tools.selTournament, tournsize=3)
    toolbox.decorate("mate", clip)
    toolbox.decorate("mutate", clip)
    try:
        algorithms.eaSimple(
            toolbox.population(n=300), toolbox, cxpb=0.5, mutpb=0.2, ngen=10**9, verbose=False
        )
    except BudgetSpent:
        pass
    return objective


class AresRefused(Exception):
    """The benchmark example does not know this optimiser (yet)."""


def run_ares(optimizer, function, dimension, seed, budget, params=None):
    """One run of ares's benchmark example; returns its JSON line as a dict."""
    command = [
        "cargo", "run", "--quiet", "--release", "-p", "ares-evo", "--example", "benchmark", "--",
        "--optimizer", optimizer, "--function", function, "--dimension", str(dimension),
        "--evaluations", str(budget), "--seed", str(seed),
    ]
    if params:
        command += ["--params", params]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode == 2:
        raise AresRefused(done.stderr.strip())
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def parse_list(text, allowed, what):
    items = [s.strip() for s in text.split(",") if s.strip()]
    for item in items:
        if allowed is not None and item not in allowed:
            sys.exit(f"--{what}: unknown {item!r}; allowed: {', '.join(allowed)}")
    return items


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        seeds.extend(range(int(a), int(b or a) + 1))
    return seeds


def quartiles(values):
    q1, median, q3 = np.percentile(values, [25, 50, 75])
    return float(q1), float(median), float(q3)


def summarise(runs):
    """Median and quartiles of the best values per (function, dimension, tool)."""
    groups = {}
    for run in runs:
        groups.setdefault((run["function"], run["dimension"], run["tool"]), []).append(run["best"])
    medians = []
    def order(key):
        function, dimension, tool = key
        problem = (function, dimension)
        return (PROBLEMS.index(problem) if problem in PROBLEMS else len(PROBLEMS), function, dimension, tool)

    for (function, dimension, tool), bests in sorted(groups.items(), key=lambda item: order(item[0])):
        q1, median, q3 = quartiles(bests)
        medians.append({
            "function": function, "dimension": dimension, "tool": tool, "runs": len(bests),
            "median": median, "q1": q1, "q3": q3, "iqr": q3 - q1,
        })
    return medians


def print_table(medians):
    print(f"{'function':<11} {'dim':>3}  {'tool':<16} {'runs':>4}  {'median best':>12}  {'IQR':>10}  {'q1 .. q3'}")
    for m in medians:
        print(f"{m['function']:<11} {m['dimension']:>3}  {m['tool']:<16} {m['runs']:>4}  "
              f"{m['median']:>12.4g}  {m['iqr']:>10.3g}  {m['q1']:.3g} .. {m['q3']:.3g}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tools", default="pycma,deap,ares", help="comma list of pycma, deap, ares (default all)")
    parser.add_argument("--ares", default=",".join(ARES_OPTIMIZERS),
                        help="ares optimisers to run through the benchmark example (default %(default)s)")
    parser.add_argument("--ares-params", default=None,
                        help="a JSON object of optimizer keys for the ares runs (e.g. the GA's old "
                             "defaults); needs --ares-tag")
    parser.add_argument("--ares-tag", default=None,
                        help="suffix of the ares tool names with --ares-params: ares-NAME-TAG")
    parser.add_argument("--functions", default=",".join(FUNCTIONS), help="comma list (default all)")
    parser.add_argument("--dimensions", default=None,
                        help="comma list; default: 10, 20 and 40 for every function")
    parser.add_argument("--seeds", default="1-10", help="e.g. 1-10 or 1,4,7 (default %(default)s)")
    parser.add_argument("--budget", type=int, default=100_000, help="evaluations per run (default %(default)s)")
    parser.add_argument("--out", default=None, help="JSON file for every run and the medians")
    parser.add_argument("--update", action="store_true",
                        help="keep the runs already in --out that this invocation does not redo")
    args = parser.parse_args()

    tools = parse_list(args.tools, ["pycma", "deap", "ares"], "tools")
    if (args.ares_params is None) != (args.ares_tag is None):
        sys.exit("--ares-params and --ares-tag go together")
    ares = parse_list(args.ares, None, "ares")
    functions = parse_list(args.functions, list(FUNCTIONS), "functions")
    seeds = parse_seeds(args.seeds)
    if args.dimensions is None:
        problems = [(f, d) for f, d in PROBLEMS if f in functions]
    else:
        problems = [(f, int(d)) for f in functions for d in args.dimensions.split(",")]

    runners = []  # (tool name, function(function, dimension, seed, budget) -> (best, evaluations))
    for tool in tools:
        if tool == "pycma":
            runners.append(("pycma-ipop", lambda *a: _peer(run_pycma, *a)))
        elif tool == "deap":
            runners.append(("deap-easimple", lambda *a: _peer(run_deap, *a)))
        else:
            suffix = f"-{args.ares_tag}" if args.ares_tag else ""
            for name in ares:
                runners.append((f"ares-{name}{suffix}",
                                lambda *a, name=name: _ares(name, *a, params=args.ares_params)))

    previous = []
    if args.update and args.out and os.path.exists(args.out):
        with open(args.out) as file:
            previous = json.load(file)["runs"]

    runs, refused = [], set()
    for function, dimension in problems:
        for tool, runner in runners:
            for seed in seeds:
                if tool in refused:
                    continue
                start = time.perf_counter()
                try:
                    best, evaluations = runner(function, dimension, seed, args.budget)
                except AresRefused as why:
                    print(f"skipping {tool}: the benchmark example refuses it: {why}", file=sys.stderr)
                    refused.add(tool)
                    continue
                seconds = time.perf_counter() - start
                runs.append({"tool": tool, "function": function, "dimension": dimension, "seed": seed,
                             "budget": args.budget, "evaluations": evaluations, "best": best,
                             "seconds": round(seconds, 3)})
                print(f"{function} {dimension}-D {tool} seed {seed}: best {best:.6g} after {evaluations} "
                      f"evaluations, {seconds:.1f} s", file=sys.stderr, flush=True)

    redone = {(r["tool"], r["function"], r["dimension"], r["seed"], r["budget"]) for r in runs}
    kept = [r for r in previous if (r["tool"], r["function"], r["dimension"], r["seed"], r["budget"]) not in redone]
    runs = kept + runs
    medians = summarise(runs)
    print_table(medians)
    if args.out:
        with open(args.out, "w") as file:
            json.dump({"budget": args.budget, "runs": runs, "medians": medians}, file, indent=1)
            file.write("\n")


def _peer(run, function, dimension, seed, budget):
    objective = run(function, dimension, seed, budget)
    return objective.best, objective.evaluations


def _ares(name, function, dimension, seed, budget, params=None):
    result = run_ares(name, function, dimension, seed, budget, params)
    return float(result["best"]), int(result["evaluations"])


if __name__ == "__main__":
    main()
