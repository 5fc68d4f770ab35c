"""The Python example of README.md runs as written, from the repository's root."""

import os
import re

from conftest import REPO


def test_the_readmes_python_example_runs(capsys):
    readme = (REPO / "README.md").read_text()
    section = readme.split("## Python", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(code.strip().splitlines()) <= 12
    here = os.getcwd()
    os.chdir(REPO)
    try:
        scope: dict = {}
        exec(compile(code, "README.md", "exec"), scope)
    finally:
        os.chdir(here)
    result, env = scope["result"], scope["env"]
    assert result.fitness.shape == (20,) and result.trial_fitness.shape == (20, 4)
    assert env.observation_space.shape == (4,)
    assert "[" in capsys.readouterr().out
