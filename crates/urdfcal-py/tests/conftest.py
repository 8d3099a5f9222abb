"""Shared fixtures: the repository's paths, the CLI binary, simulated data files."""

import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
DATA = REPO / "crates" / "urdfcal" / "tests" / "data"
BAXTER = REPO / "crates" / "urdfcal" / "robots" / "baxter.urdf"


def cli_path():
    """The `urdfcal` binary: $URDFCAL_CLI, else target/debug/urdfcal (built by
    `cargo test --workspace`, which .ci/run runs before pytest)."""
    env = os.environ.get("URDFCAL_CLI")
    if env:
        return pathlib.Path(env)
    return REPO / "target" / "debug" / "urdfcal"


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI; returns the CompletedProcess (text)."""
    path = cli_path()
    if not path.exists():
        if os.environ.get("URDFCAL_CLI"):
            pytest.fail(f"URDFCAL_CLI={path} does not exist")
        pytest.skip(f"{path} not built (run cargo build -p urdfcal-cli)")

    def run(*args, check=True):
        r = subprocess.run([str(path), "--quiet", *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"urdfcal {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r

    return run


@pytest.fixture(scope="session")
def sim_dir(tmp_path_factory, cli):
    """`urdfcal simulate` (the paper's Baxter arm, 60 + 40 poses, seed 3) into a folder."""
    d = tmp_path_factory.mktemp("sim")
    cli("simulate", "--out", d / "sim", "--n-identify", 60, "--n-validate", 40, "--seed", 3)
    return d / "sim"


@pytest.fixture()
def work(tmp_path, sim_dir):
    """A fresh copy of the simulated files."""
    d = tmp_path / "data"
    shutil.copytree(sim_dir, d)
    return d
