"""`ares.evolve`, `ares.resume` and `ares.Run`: what `ares evolve` runs, stopped by Ctrl-C."""

import _thread
import json
import signal
import threading
import time

import numpy as np
import pytest

import ares


def champion(folder):
    return json.loads((folder / "champion.json").read_text())


def test_evolve_runs_what_the_command_runs(tiny, tiny_run, tmp_path):
    out = tmp_path / "py"
    ares.evolve(tiny, out=out)
    ours, theirs = champion(out), champion(tiny_run)
    assert ours["genome"] == theirs["genome"] and ours["fitness"] == theirs["fitness"]
    run = ares.Run(out)
    assert np.array_equal(run.genome, np.array(theirs["genome"]))
    assert run.fitness == theirs["fitness"] and run.seed == 5
    log = run.fitness_log()
    assert list(log["generation"]) == [0, 1, 2, 3]
    assert log["best"].max() == run.fitness  # the best evaluation is the champion


def test_replicates_and_seed(tiny, tmp_path):
    out = tmp_path / "reps"
    ares.evolve(tiny, out=out, seed=10, replicates=2, generations=2, threads=1)
    assert ares.Run(out / "seed-10").seed == 10 and ares.Run(out / "seed-11").seed == 11


def test_ctrl_c_stops_cleanly_and_resume_gives_the_uninterrupted_bits(tiny, tmp_path):
    # 400 generations: long enough (seconds) for the interrupt to land mid-run even on a
    # loaded machine, where the watching thread may wait long for a core.
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    ares.evolve(tiny, out=whole, generations=400)

    def logged():
        log = cut / "fitness.jsonl"
        return log.read_text().count("\n") if log.exists() else 0

    def interrupt_after_two_generations():
        deadline = time.time() + 60
        while logged() < 2 and time.time() < deadline:
            time.sleep(0.001)
        _thread.interrupt_main()

    # Python raises KeyboardInterrupt only under its own SIGINT handler, which it does not
    # install when started with SIGINT ignored (as a shell starts background jobs).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    threading.Thread(target=interrupt_after_two_generations, daemon=True).start()
    try:
        with pytest.raises(KeyboardInterrupt):
            ares.evolve(tiny, out=cut, generations=400)
    finally:
        signal.signal(signal.SIGINT, previous)
    stopped = len(ares.Run(cut).fitness_log())
    assert 2 <= stopped < 400  # it stopped early, after a checkpoint
    ares.resume(cut)
    assert champion(cut)["genome"] == champion(whole)["genome"]
    a = [json.loads(line)["best"] for line in (cut / "fitness.jsonl").read_text().splitlines()]
    b = [json.loads(line)["best"] for line in (whole / "fitness.jsonl").read_text().splitlines()]
    assert a == b and len(a) == 400


def test_replay_gives_the_trace_and_the_evaluations_fitness(tiny, tiny_run, tiny_champion):
    run = ares.Run(tiny_run)
    replay = run.replay(trial=1)
    assert replay["fitness"] == tiny_champion["trials"][1]["fitness"]
    trace = replay["trace"]
    assert {"step", "time", "x", "y", "heading", "ir1", "ir2"} <= set(trace)
    assert all(isinstance(v, np.ndarray) for v in trace.values())
    assert len(trace["x"]) == replay["steps"] + 1
    fresh = run.replay(trial=2, trials_seed=4)
    evaluated = run.experiment.evaluate(run.genome.reshape(1, -1), trials=3, trials_seed=4)
    assert fresh["fitness"] == evaluated.trial_fitness[0, 2]
    with pytest.raises(ares.ExperimentError, match="--trial 9"):
        run.replay(trial=9)


def test_a_bad_run_folder_raises(tmp_path):
    with pytest.raises(ares.ExperimentError, match="champion.json"):
        ares.Run(tmp_path)
