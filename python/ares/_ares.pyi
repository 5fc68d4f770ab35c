"""Type stubs of the `ares._ares` extension module (Rust, PyO3)."""

import os
from typing import Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, os.PathLike]
_Commands = Union[Sequence[float], npt.NDArray[np.float64]]

class ExperimentError(ValueError):
    """A file that cannot be used; `str(e)` is the `ares` command's message."""

    file: str
    line: Optional[int]
    column: Optional[int]
    key: str
    message: str

class Evaluation:
    """The result of `Experiment.evaluate`, one row per genome."""

    fitness: npt.NDArray[np.float64]  # (n,)
    trial_fitness: npt.NDArray[np.float64]  # (n, trials)
    success: npt.NDArray[np.float64]  # (n, trials)
    collisions: npt.NDArray[np.bool_]  # (n, trials)
    descriptors: npt.NDArray[np.float64]  # (n, d), d = len(descriptor_names)
    def __len__(self) -> int: ...

class Network:
    """A genome decoded into the experiment's network: readings in, motor commands out."""

    def reset(self) -> None: ...
    def step(self, readings: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def __call__(self, readings: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...

class Trial:
    """One trial of an experiment stepped from Python, the task's score as reward."""

    readings: npt.NDArray[np.float64]
    input_names: list[str]
    pose: Tuple[float, float, float]
    collided: bool
    steps: int
    time: float
    dt: float
    max_steps: int
    done: bool
    fitness: Optional[float]
    success: Optional[float]
    def step(self, motor_commands: _Commands) -> Tuple[npt.NDArray[np.float64], float, bool]: ...

class World:
    """A scenario file's world, its brain the caller: step(commands) -> readings."""

    def __init__(self, scenario: _Path) -> None: ...
    def reset(self, seed: Optional[int] = None) -> npt.NDArray[np.float64]: ...
    def step(self, motor_commands: _Commands) -> npt.NDArray[np.float64]: ...
    readings: npt.NDArray[np.float64]
    input_names: list[str]
    pose: Tuple[float, float, float]
    odometer: Tuple[float, float, float]
    collided: bool
    terminated: bool
    time: float
    steps: int
    dt: float
    max_steps: int

class Experiment:
    """An experiment file, read and checked as `ares evolve` checks it."""

    @staticmethod
    def load(path: _Path) -> "Experiment": ...
    path: str
    name: str
    seed: int
    genome_length: int
    bounds: Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]
    trials: int
    steps: int
    task: str
    robot_steps: int
    descriptor_names: list[str]
    descriptor_bounds: Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]
    def evaluate(
        self,
        genomes: npt.ArrayLike,
        trials: Optional[int] = None,
        trials_seed: Optional[int] = None,
        threads: Optional[int] = None,
    ) -> Evaluation: ...
    def trial(self, trial: int = 0, trials_seed: Optional[int] = None) -> Trial: ...
    def network(self, genome: npt.ArrayLike) -> Network: ...

class Run:
    """A run folder (or champion file): its champion, replayed from Python."""

    def __init__(self, path: _Path) -> None: ...
    path: str
    genome: npt.NDArray[np.float64]
    fitness: float
    measured_fitness: Optional[float]
    seed: int
    generation: int
    experiment: Experiment
    def replay(self, trial: int = 0, trials_seed: Optional[int] = None) -> dict: ...

def evolve(
    experiment: _Path,
    out: _Path,
    seed: Optional[int] = None,
    replicates: Optional[int] = None,
    generations: Optional[int] = None,
    threads: Optional[int] = None,
    quiet: bool = True,
) -> None: ...
def resume(
    run: _Path, generations: Optional[int] = None, threads: Optional[int] = None, quiet: bool = True
) -> None: ...
