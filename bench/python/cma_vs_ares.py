"""pycma driving Experiment.evaluate on the main job against `ares evolve` with CMA-ES: the
fresh-trial fitness (100 trials, trials_seed 1000) of 10 pycma runs (seeds 1-10, the main
job's 6000 evaluations; python/examples/cma_obstacle_avoidance.py, its figures read from a log
of its output lines) and of the 10 shipped CMA-ES replicates (results/optimizers/cmaes, their
fresh figures recomputed by evaluate and checked equal to `ares compare`'s compare.json).
Mann-Whitney U (two-sided) and Vargha-Delaney A12.

    for s in $(seq 1 10); do python3 python/examples/cma_obstacle_avoidance.py --seed $s; done > cma.log
    python3 bench/python/cma_vs_ares.py cma.log

It reads the 6000-evaluation study of seeds 1-10 that results/optimizers held at commit 46a2b38
(`git worktree add ../ares-46a2b38 46a2b38` and run both there); today's study budgets robot-steps.
"""
import json
import re
import statistics
import sys

from scipy.stats import mannwhitneyu

import ares

comp = json.load(open("results/optimizers/compare.json"))
assert comp["trials"] == 100 and comp["trials_seed"] == 1000
(group,) = [g for g in comp["groups"] if g["name"] == "cmaes"]
theirs = []
for r in group["runs"]:
    run = ares.Run(r["folder"])
    f = run.experiment.evaluate(run.genome.reshape(1, -1), trials=100, trials_seed=1000).fitness[0]
    assert f == r["fresh"]["mean"], r["folder"]
    theirs.append(f)
ours = [float(x) for x in re.findall(r"fresh ([0-9.]+)", open(sys.argv[1]).read())]
assert len(ours) == 10, ours
a12 = sum((x > y) + 0.5 * (x == y) for x in ours for y in theirs) / (len(ours) * len(theirs))
p = mannwhitneyu(ours, theirs, alternative="two-sided").pvalue
print("pycma + evaluate:", " ".join(f"{x:.4f}" for x in ours), f"median {statistics.median(ours):.4f}")
print("ares evolve cmaes:", " ".join(f"{x:.4f}" for x in theirs), f"median {statistics.median(theirs):.4f}")
print(f"Mann-Whitney U p = {p:.3f}, A12 (pycma over ares) = {a12:.2f}")
