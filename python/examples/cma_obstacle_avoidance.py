"""pycma's ask/tell loop evolving ares's obstacle-avoidance brain through `Experiment.evaluate`.

    python3 python/examples/cma_obstacle_avoidance.py --seed 1

Each generation's population meets the same fresh trials (trials_seed = 1_000_000 * seed +
generation: common random numbers within a generation, new trials every generation, as
`ares evolve` does); pycma minimises, so it is told minus the fitness. The champion is the
better of the best genome evaluated and pycma's final mean on 20 re-test trials (as ares
re-tests candidates on a selection set), measured on 100 fresh trials of seed 1000, the
trials `ares compare` measured the shipped CMA-ES replicates on (results/optimizers).
"""

import argparse
import warnings

import numpy as np

warnings.filterwarnings("ignore", message="Could not import matplotlib")
import cma  # noqa: E402

import ares  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--experiment", default="experiments/obstacle-avoidance.toml")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--evaluations", type=int, default=6000, help="budget of evaluations")
    p.add_argument("--trials", type=int, default=None, help="per evaluation (default: the file's)")
    p.add_argument("--fresh-trials", type=int, default=100)
    p.add_argument("--fresh-seed", type=int, default=1000)
    p.add_argument("--selection-trials", type=int, default=20)
    p.add_argument("--threads", type=int, default=None)
    a = p.parse_args(argv)

    exp = ares.Experiment.load(a.experiment)
    low, high = exp.bounds
    es = cma.CMAEvolutionStrategy(
        np.zeros(exp.genome_length),
        0.25 * float(np.mean(high - low)),  # ares's sigma: 0.25 of the genes' range
        {"popsize": 20, "bounds": [list(low), list(high)], "seed": a.seed + 1, "verbose": -9},
    )
    best, best_fitness, generation = None, -np.inf, 0
    while es.countevals < a.evaluations:
        genomes = np.array(es.ask())
        seed = 1_000_000 * a.seed + generation
        fitness = exp.evaluate(genomes, trials=a.trials, trials_seed=seed, threads=a.threads).fitness
        es.tell(list(genomes), list(-fitness))
        if fitness.max() > best_fitness:
            best, best_fitness = genomes[fitness.argmax()], float(fitness.max())
        generation += 1
    candidates = np.array([best, es.result.xfavorite])
    retest = exp.evaluate(candidates, trials=a.selection_trials, trials_seed=2_000_000 + a.seed)
    champion = candidates[retest.fitness.argmax()]
    fresh = exp.evaluate(champion.reshape(1, -1), trials=a.fresh_trials, trials_seed=a.fresh_seed)
    print(f"generations {generation} evaluations {es.countevals} best {best_fitness:.6f} "
          f"fresh {fresh.fitness[0]:.6f}")
    return fresh.fitness[0]


if __name__ == "__main__":
    main()
