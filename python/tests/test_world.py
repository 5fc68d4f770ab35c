"""`ares.World` (a scenario stepped from Python) and `ares.Trial` (an experiment's trial)."""

import json

import numpy as np
import pytest

import ares
from conftest import DATA, run_ares


def test_stepping_a_world_is_ares_simulate_to_the_bit(tmp_path):
    scenario = DATA / "constant.toml"
    out = tmp_path / "run.json"
    run_ares("simulate", scenario, "--json", out)
    summary = json.loads(out.read_text())["summary"]
    world = ares.World(scenario)
    readings = world.readings
    assert readings.shape == (len(world.input_names),) and world.steps == 0
    for _ in range(summary["steps"]):
        readings = world.step([0.5, 0.3])
        if world.terminated:
            break
    pose = summary["final_pose"]
    assert world.pose == (pose["x"], pose["y"], pose["heading"])
    assert world.steps == summary["steps"] and world.collided == summary["collided"]
    assert world.time == pytest.approx(summary["steps"] * world.dt)
    assert world.pose != (1.0, 0.1, 0.3)  # it moved
    assert readings.max() > 0  # it sees a wall


def test_reset_restarts_the_run_and_seeds_the_noise():
    world = ares.World(DATA / "constant.toml")
    first = [world.step(np.array([0.4, 0.4])) for _ in range(50)]
    world.reset()
    again = [world.step((0.4, 0.4)) for _ in range(50)]
    assert all(np.array_equal(a, b) for a, b in zip(first, again))
    world.reset(seed=99)
    other = [world.step([0.4, 0.4]) for _ in range(50)]
    assert not all(np.array_equal(a, b) for a, b in zip(first, other))  # other noise draws
    with pytest.raises(ValueError, match="two numbers"):
        world.step([1.0])
    with pytest.raises(ValueError, match="finite"):
        world.step([np.nan, 0.0])


def test_a_trial_driven_by_the_champions_network_scores_as_evaluate(tiny, tiny_champion):
    exp = ares.Experiment.load(tiny)
    genome = np.array(tiny_champion["genome"])
    evaluated = exp.evaluate(genome.reshape(1, -1), trials=4, trials_seed=8)
    for t in range(4):
        net = exp.network(genome)
        trial = exp.trial(t, trials_seed=8)
        obs, total, done = trial.readings, 0.0, False
        while not done:
            obs, reward, done = trial.step(net(obs))
            total += reward
        assert trial.fitness == evaluated.trial_fitness[0, t]
        assert trial.success == evaluated.success[0, t]
        assert trial.collided == evaluated.collisions[0, t]
        assert total == pytest.approx(trial.fitness, abs=1e-12)
    with pytest.raises(RuntimeError, match="over"):
        trial.step([0.0, 0.0])
