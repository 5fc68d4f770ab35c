"""`ares.Experiment`: loading, and evaluating genomes as `ares validate --trials-seed` does."""

import json
import threading
import time

import numpy as np
import pytest

import ares
from conftest import DATA, REPO, run_ares


def validate(run, trials, seed, tmp_path):
    """`ares validate RUN --trials N --trials-seed K --noise 1`: the level report."""
    out = tmp_path / f"validation-{seed}"
    run_ares("validate", run, "--trials", trials, "--trials-seed", seed, "--noise", "1",
             "-o", out, "--quiet")
    report = json.loads((out / "validation.json").read_text())
    (level,) = report["levels"]
    assert level["matched"] and report["trials_seed"] == seed
    return level["summary"]


@pytest.mark.parametrize("seed", [0, 11])
def test_fitness_is_that_of_validate_to_the_bit(tiny, tiny_run, tiny_champion, seed, tmp_path):
    summary = validate(tiny_run, 7, seed, tmp_path)
    exp = ares.Experiment.load(tiny)
    genome = np.array([tiny_champion["genome"]])
    result = exp.evaluate(genome, trials=7, trials_seed=seed)
    assert result.fitness[0].hex() == float(summary["mean"]).hex()
    assert result.trial_fitness.min() == summary["min"]
    assert result.trial_fitness.max() == summary["max"]
    assert result.collisions.mean() == summary["collision_rate"]
    assert sum(result.success[0]) / 7 == summary["success"]
    # A different seed is a different set of trials.
    other = exp.evaluate(genome, trials=7, trials_seed=seed + 1000)
    assert not np.array_equal(other.trial_fitness, result.trial_fitness)


def test_the_main_jobs_shipped_champion_validates_as_the_command_does(tmp_path):
    run = REPO / "results" / "obstacle-avoidance"
    champion = json.loads((run / "champion.json").read_text())
    summary = validate(run, 3, 42, tmp_path)
    exp = ares.Experiment.load(REPO / "experiments" / "obstacle-avoidance.toml")
    result = exp.evaluate(np.array([champion["genome"]]), trials=3, trials_seed=42)
    assert result.fitness[0] == summary["mean"]
    assert 0.0 < result.fitness[0] < 1.0


def random_genomes(exp, n, seed):
    low, high = exp.bounds
    return np.random.default_rng(seed).uniform(low, high, size=(n, exp.genome_length))


def test_results_are_identical_on_one_and_two_threads(tiny):
    exp = ares.Experiment.load(tiny)
    genomes = random_genomes(exp, 9, seed=3)
    one = exp.evaluate(genomes, trials=5, trials_seed=2, threads=1)
    two = exp.evaluate(genomes, trials=5, trials_seed=2, threads=2)
    for name in ("fitness", "trial_fitness", "success", "collisions", "descriptors"):
        a, b = getattr(one, name), getattr(two, name)
        assert a.tobytes() == b.tobytes(), name
    assert len(set(one.fitness)) > 1  # the genomes differ, and so do their fitnesses


def test_shapes_defaults_and_descriptors(tiny):
    exp = ares.Experiment.load(tiny)
    assert exp.genome_length == 2 * 3 + 3 + 3 * 2 + 2 + 0  # inputs: 2 IR sensors
    low, high = exp.bounds
    assert low.shape == high.shape == (exp.genome_length,)
    assert (low == -5.0).all() and (high == 5.0).all()
    assert exp.descriptor_names == ["x", "y"]
    assert exp.trials == 3 and exp.seed == 5 and exp.task == "obstacle-avoidance"
    result = exp.evaluate(random_genomes(exp, 4, seed=1))
    assert len(result) == 4
    assert result.fitness.shape == (4,)
    assert result.trial_fitness.shape == result.success.shape == (4, 3)
    assert result.collisions.dtype == bool
    assert result.descriptors.shape == (4, 2)
    assert ((result.descriptors >= 0) & (result.descriptors <= 1)).all()
    for row, f in zip(result.trial_fitness, result.fitness):
        assert f == sum(row) / 3  # the task combines trials by their mean, in order
    # The default trials seed is the experiment's own.
    again = exp.evaluate(random_genomes(exp, 4, seed=1), trials_seed=5)
    assert again.fitness.tobytes() == result.fitness.tobytes()


def test_a_bad_experiment_file_raises_with_file_line_and_key():
    bad = DATA / "bad.toml"
    with pytest.raises(ares.ExperimentError) as caught:
        ares.Experiment.load(bad)
    e = caught.value
    assert isinstance(e, ValueError)
    assert e.file == str(bad) and e.line == 10 and e.key == "brain.activation"
    assert str(e).startswith(f"{bad}:10:")
    assert "brain.activation" in str(e) and "sigmoidish" in str(e)
    # The message is the command's own.
    import subprocess
    from conftest import ares_bin
    done = subprocess.run([ares_bin(), "check", str(bad)], capture_output=True, text=True)
    assert done.returncode != 0 and str(e) in done.stderr


def test_a_missing_file_raises_naming_it(tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(ares.ExperimentError, match="cannot read the file") as caught:
        ares.Experiment.load(missing)
    assert caught.value.file == str(missing) and caught.value.line is None


@pytest.mark.parametrize(
    "genomes, says",
    [
        (np.zeros(17), "2-D array is needed"),
        (np.zeros((2, 16)), r"shape \(2, 16\).*\(n, 17\)"),
        (np.zeros((0, 17)), r"shape \(0, 17\)"),
        (np.zeros((2, 17, 1)), "2-D array is needed"),
        (np.where(np.eye(3, 17) == 1, np.nan, 0.0), r"genomes\[0, 0\] is NaN"),
        (np.pad([[0.0, np.inf]], ((1, 0), (0, 15))), r"genomes\[1, 1\] is inf"),
        ([["a"] * 17], "not an array of numbers"),
    ],
)
def test_bad_genomes_are_refused_with_a_value_error(tiny, genomes, says):
    exp = ares.Experiment.load(tiny)
    with pytest.raises(ValueError, match=says):
        exp.evaluate(genomes)


def test_bad_trials_and_threads_are_refused(tiny):
    exp = ares.Experiment.load(tiny)
    g = np.zeros((1, exp.genome_length))
    with pytest.raises(ValueError, match="trials=0"):
        exp.evaluate(g, trials=0)
    with pytest.raises(ValueError, match="threads=0"):
        exp.evaluate(g, threads=0)
    # A list of lists is an array too.
    assert exp.evaluate(g.tolist()).fitness.shape == (1,)


def test_the_gil_is_released_during_evaluation(tiny):
    exp = ares.Experiment.load(tiny)
    genomes = random_genomes(exp, 8, seed=4)
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    # Enough trials for a call of about half a second on this machine.
    start = time.perf_counter()
    exp.evaluate(genomes, trials=20, threads=1)
    trials = max(20, int(20 * 0.5 / (time.perf_counter() - start)))
    thread = threading.Thread(target=ticker)
    thread.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        exp.evaluate(genomes, trials=trials, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        thread.join()
    during = [t for t in ticks if start < t < end]
    assert end - start > 0.1, "the evaluation is too short to tell"
    # Holding the GIL, the ticker would not tick at all while Rust runs.
    assert len(during) >= 0.2 * (end - start) / 0.001, (len(during), end - start)
