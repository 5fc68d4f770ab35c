"""The very same 400 trials of the shipped main-job champion (trials_seed 9): Experiment.evaluate
against `ares validate --trials 400 --noise 1 --trials-seed 9 -j 2` (the whole process),
interleaved, 7 rounds; asserts the two fitnesses are equal. Run from the repository's root."""
import json, re, statistics, subprocess, time
import numpy as np
import ares
ARES = "target/release/ares"
RUN = "results/obstacle-avoidance"
exp = ares.Experiment.load("experiments/obstacle-avoidance.toml")
g = np.array([json.load(open(f"{RUN}/champion.json"))["genome"]])
py, cli = [], []
for r in range(7):
    t = time.perf_counter(); f = exp.evaluate(g, trials=400, trials_seed=9, threads=2).fitness[0]
    py.append(time.perf_counter() - t)
    t = time.perf_counter()
    out = subprocess.run([ARES, "validate", RUN, "--trials", "400", "--noise", "1", "--trials-seed", "9",
                          "-j", "2", "-q", "-o", f"target/bench-python/validate-{r}"], check=True, capture_output=True, text=True)
    cli.append(time.perf_counter() - t)
    mean = json.load(open(f"target/bench-python/validate-{r}/validation.json"))["levels"][0]["summary"]["mean"]
    assert mean == f
print("evaluate s", [round(x, 3) for x in py], "median", round(statistics.median(py), 3))
print("ares validate (whole process) s", [round(x, 3) for x in cli], "median", round(statistics.median(cli), 3))
