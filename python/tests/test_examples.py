"""Each example of python/examples runs (with a small budget) and prints figures that hold."""

import re
import subprocess
import sys

from conftest import REPO

EXAMPLES = REPO / "python" / "examples"


def run_example(name, *args):
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        cwd=REPO, capture_output=True, text=True, timeout=600,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def numbers(text, key):
    return [float(m) for m in re.findall(rf"{key} (-?[0-9.]+)", text)]


def test_pycma_evolves_the_obstacle_avoidance_brain():
    out = run_example("cma_obstacle_avoidance.py", "--evaluations", "60", "--trials", "2",
                      "--fresh-trials", "4", "--seed", "2")
    (best,), (fresh,) = numbers(out, "best"), numbers(out, "fresh")
    assert numbers(out, "evaluations") == [60.0]
    assert 0.0 < best <= 1.0 and 0.0 <= fresh <= 1.0


def test_pyribs_map_elites_fills_cells_of_the_descriptor_grid():
    out = run_example("pyribs_map_elites.py", "--iterations", "3", "--batch", "10",
                      "--trials", "1")
    cells = re.search(r"cells (\d+)/100", out)
    assert cells and 1 <= int(cells.group(1)) <= 30, out


def test_the_random_agent_runs_its_episodes():
    out = run_example("gym_random_agent.py", "--episodes", "2")
    returns, fitness = numbers(out, "return"), numbers(out, "fitness")
    assert len(returns) == 2 and all(abs(r - f) < 1e-6 for r, f in zip(returns, fitness))
