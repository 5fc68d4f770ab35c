"""Shared fixtures: the test data, the `ares` command, small run folders made with it."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

DATA = pathlib.Path(__file__).parent / "data"
REPO = pathlib.Path(__file__).resolve().parents[2]


def ares_bin() -> str:
    """The `ares` command: $ARES_BIN, else the repository's release or debug build."""
    env = os.environ.get("ARES_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        candidate = REPO / "target" / profile / "ares"
        if candidate.exists():
            return str(candidate)
    found = shutil.which("ares")
    if found:
        return found
    pytest.fail("no `ares` command: build it (cargo build --release) or set ARES_BIN")


def run_ares(*args) -> subprocess.CompletedProcess:
    """Runs `ares ARGS`, failing the test with its stderr if it fails."""
    done = subprocess.run([ares_bin(), *map(str, args)], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.fail(f"ares {' '.join(map(str, args))} failed:\n{done.stderr}")
    return done


@pytest.fixture(scope="session")
def tiny() -> pathlib.Path:
    """The small experiment file."""
    return DATA / "tiny.toml"


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory, tiny) -> pathlib.Path:
    """A run folder of the small experiment, evolved by the `ares` command."""
    out = tmp_path_factory.mktemp("runs") / "tiny"
    run_ares("evolve", tiny, "-o", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def tiny_champion(tiny_run) -> dict:
    """The small run's champion file, parsed."""
    return json.loads((tiny_run / "champion.json").read_text())
