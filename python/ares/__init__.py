"""ares, the Autonomous Robot Evolution Simulator, from Python.

    import ares, numpy as np
    exp = ares.Experiment.load("experiments/obstacle-avoidance.toml")
    genomes = np.zeros((20, exp.genome_length))
    result = exp.evaluate(genomes, trials_seed=7)   # in Rust, in parallel, GIL released
    result.fitness                                  # as `ares validate --trials-seed 7` gives

Everything runs in Rust (the `ares._ares` extension module); `ares.gym` is a Gymnasium
environment over `Experiment.trial` (it needs gymnasium).
"""

from ._ares import (
    Evaluation,
    Experiment,
    ExperimentError,
    Network,
    Trial,
    World,
    __version__,
)

__all__ = [
    "Evaluation",
    "Experiment",
    "ExperimentError",
    "Network",
    "Trial",
    "World",
    "__version__",
]


def __getattr__(name):
    """`ares.gym` on first use (it needs gymnasium, which `import ares` does not)."""
    if name == "gym":
        import importlib

        return importlib.import_module(".gym", __name__)
    raise AttributeError(f"module 'ares' has no attribute {name!r}")
