"""A Gymnasium environment over an ares experiment: one trial an episode.

>>> import ares.gym
>>> env = ares.gym.make("experiments/obstacle-avoidance.toml")
>>> obs, info = env.reset(seed=7)

The observation is the robot's sensor readings (in the order of `env.unwrapped.input_names`),
the action its two motor commands (left, right, in [-1, 1]; 1 is full voltage; values outside
are clipped), the reward the task's per-step score: the rewards of an episode sum to the
trial's fitness (the last step's reward takes back what a collision zeroes). Episode i after
`reset(seed=K)` is trial i of `trials_seed=K`, the very trial `Experiment.evaluate(...,
trials_seed=K)` runs as its i-th, so a policy's return is comparable with evaluated fitness.
The id `ares/Experiment-v0` is registered too: `gymnasium.make("ares/Experiment-v0",
experiment=path)`.
"""

from __future__ import annotations

import os
from typing import Any, Optional, Union

import gymnasium
import numpy as np
from gymnasium import spaces

from ._ares import Experiment

ENV_ID = "ares/Experiment-v0"


class AresEnv(gymnasium.Env):
    """One robot of an ares experiment, its brain the agent."""

    metadata = {"render_modes": []}

    def __init__(self, experiment: Union[str, os.PathLike, Experiment], trials_seed: Optional[int] = None):
        if not isinstance(experiment, Experiment):
            experiment = Experiment.load(experiment)
        self.experiment = experiment
        self._trials_seed = experiment.seed if trials_seed is None else int(trials_seed)
        self._episode = -1
        self._trial = experiment.trial(0, self._trials_seed)
        self.input_names = list(self._trial.input_names)
        n = len(self.input_names)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts the next trial: trial 0 of `seed` when a seed is given, else the next one."""
        super().reset(seed=seed)
        if seed is not None:
            self._trials_seed = int(seed)
            self._episode = 0
        else:
            self._episode += 1
        self._trial = self.experiment.trial(self._episode, self._trials_seed)
        info = {"trial": self._episode, "trials_seed": self._trials_seed}
        return self._trial.readings, info

    def step(self, action):
        """One time step with the motor commands `action`."""
        commands = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        obs, reward, done = self._trial.step(commands)
        t = self._trial
        terminated = done and t.steps < t.max_steps
        truncated = done and not terminated
        info: dict[str, Any] = {"pose": t.pose, "collided": t.collided, "time": t.time, "steps": t.steps}
        if done:
            info["fitness"] = t.fitness
            info["success"] = t.success
        return obs, float(reward), terminated, truncated, info


def make(experiment: Union[str, os.PathLike, Experiment], trials_seed: Optional[int] = None, **kwargs):
    """`gymnasium.make` of the experiment's environment (with Gymnasium's usual wrappers)."""
    return gymnasium.make(ENV_ID, experiment=experiment, trials_seed=trials_seed, **kwargs)


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point=AresEnv, disable_env_checker=False)
