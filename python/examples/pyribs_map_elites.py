"""pyribs MAP-Elites over ares's behaviour descriptor (the final position), evaluated by ares.

    python3 python/examples/pyribs_map_elites.py --iterations 250

The archive is a grid over the experiment's descriptor (`descriptor_names`, bounds
`descriptor_bounds`); each batch is evaluated on fresh trials of its own seed (trials_seed =
the iteration), fitness and descriptors from the same simulations.
"""

import argparse

import numpy as np
from ribs.archives import GridArchive
from ribs.emitters import GaussianEmitter
from ribs.schedulers import Scheduler

import ares


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--experiment", default="experiments/exploration-map-elites.toml")
    p.add_argument("--iterations", type=int, default=250)
    p.add_argument("--batch", type=int, default=20)
    p.add_argument("--cells", type=int, default=10, help="per descriptor dimension")
    p.add_argument("--trials", type=int, default=None)
    p.add_argument("--seed", type=int, default=3)
    a = p.parse_args(argv)

    exp = ares.Experiment.load(a.experiment)
    if not exp.descriptor_names:
        raise SystemExit(f"{a.experiment}: the task has no descriptor (set task.descriptor)")
    dlow, dhigh = exp.descriptor_bounds
    low, high = exp.bounds
    archive = GridArchive(
        solution_dim=exp.genome_length,
        dims=[a.cells] * len(exp.descriptor_names),
        ranges=list(zip(dlow, dhigh)),
        seed=a.seed,
    )
    emitter = GaussianEmitter(
        archive, sigma=0.5, x0=np.zeros(exp.genome_length), bounds=list(zip(low, high)),
        batch_size=a.batch, seed=a.seed + 1,
    )
    scheduler = Scheduler(archive, [emitter])
    for iteration in range(a.iterations):
        genomes = scheduler.ask()
        r = exp.evaluate(genomes, trials=a.trials, trials_seed=iteration)
        scheduler.tell(r.fitness, r.descriptors)
    stats = archive.stats
    print(f"iterations {a.iterations} cells {stats.num_elites}/{archive.cells} "
          f"coverage {stats.coverage:.3f} best {stats.obj_max:.6f}")
    return stats


if __name__ == "__main__":
    main()
