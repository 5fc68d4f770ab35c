"""ares, the Autonomous Robot Evolution Simulator, from Python.

    import ares, numpy as np
    exp = ares.Experiment.load("experiments/obstacle-avoidance.toml")
    genomes = np.zeros((20, exp.genome_length))
    result = exp.evaluate(genomes, trials_seed=7)   # in Rust, in parallel, GIL released
    result.fitness                                  # as `ares validate --trials-seed 7` gives

Everything runs in Rust (the `ares._ares` extension module); `ares.gym` is a Gymnasium
environment over `Experiment.trial` (it needs gymnasium).
"""

import json as _json
import pathlib as _pathlib

from ._ares import (
    Evaluation,
    Experiment,
    ExperimentError,
    Network,
    Trial,
    World,
    __version__,
    evolve,
    resume,
)
from ._ares import Run as _Run


class Run(_Run):
    """A run folder: its champion (`genome`, `fitness`, `replay()`), its fitness log."""

    def fitness_log(self):
        """The run's per-generation statistics (`fitness.jsonl`): a pandas DataFrame when
        pandas is installed, else a list of dicts (generation, best, mean, median, min, std,
        evaluations, seconds, ...)."""
        folder = _pathlib.Path(self.path)
        if folder.is_file():
            folder = folder.parent
        rows = [_json.loads(line) for line in (folder / "fitness.jsonl").read_text().splitlines() if line.strip()]
        try:
            import pandas
        except ImportError:
            return rows
        return pandas.DataFrame(rows)


__all__ = [
    "Evaluation",
    "Experiment",
    "ExperimentError",
    "Network",
    "Run",
    "Trial",
    "World",
    "__version__",
    "evolve",
    "resume",
]


def __getattr__(name):
    """`ares.gym` on first use (it needs gymnasium, which `import ares` does not)."""
    if name == "gym":
        import importlib

        return importlib.import_module(".gym", __name__)
    raise AttributeError(f"module 'ares' has no attribute {name!r}")
