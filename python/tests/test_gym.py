"""`ares.gym`: the Gymnasium environment passes Gymnasium's checker and scores as ares does."""

import gymnasium
import numpy as np
from gymnasium.utils.env_checker import check_env

import ares
import ares.gym


def test_the_environment_passes_check_env(tiny):
    env = ares.gym.AresEnv(tiny)
    check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (2,)  # the two IR sensors
    assert env.action_space.shape == (2,)


def test_the_registered_id_and_make(tiny):
    env = gymnasium.make(ares.gym.ENV_ID, experiment=str(tiny))
    obs, info = env.reset(seed=3)
    assert obs.shape == (2,) and info == {"trial": 0, "trials_seed": 3}
    assert ares.gym.make(tiny).unwrapped.experiment.name == "tiny"


def test_an_episode_is_the_trial_evaluate_runs(tiny, tiny_champion):
    exp = ares.Experiment.load(tiny)
    genome = np.array(tiny_champion["genome"])
    evaluated = exp.evaluate(genome.reshape(1, -1), trials=2, trials_seed=21)
    env = ares.gym.make(exp)
    obs, _ = env.reset(seed=21)
    for episode in range(2):
        net, ret, done = exp.network(genome), 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(net(obs))
            ret += reward
            done = terminated or truncated
        assert info["fitness"] == evaluated.trial_fitness[0, episode]
        assert abs(ret - info["fitness"]) < 1e-12
        obs, info = env.reset()
        assert info["trial"] == episode + 1
