"""Shared fixtures: the 10 N case, its stored approximate solution, and the paths of the tree.

ctest sets LT3B_SOURCE_DIR and LT3B_EXE (the lt3b its build made); run by hand, the defaults
assume python/tests in the source tree and the build in build/.
"""

import os
import pathlib
import subprocess

import pytest

import lt3b

SOURCE_DIR = pathlib.Path(
    os.environ.get("LT3B_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
LT3B_EXE = pathlib.Path(os.environ.get("LT3B_EXE", SOURCE_DIR / "build" / "app" / "lt3b"))
STORED_APPROX = SOURCE_DIR / "tests" / "data" / "10N_seed1_approx.json"


@pytest.fixture(scope="session")
def case10():
    return lt3b.Case("10N")


@pytest.fixture(scope="session")
def stored_approx(case10):
    return lt3b.ApproxResult.from_json(case10, STORED_APPROX.read_text(), str(STORED_APPROX))


@pytest.fixture(scope="session")
def stored_guess(case10, stored_approx):
    return lt3b.guess(case10, stored_approx)


@pytest.fixture(scope="session")
def extremal(case10, stored_guess):
    """The 10 N extremal shot from the stored approximate solution's costate guess."""
    return lt3b.shoot(case10, stored_guess)


@pytest.fixture(scope="session")
def unconstrained_extremal(case10, stored_guess):
    """The extremal of the problem without the bound (the paper's), shot from the stored
    approximate solution's guess: the one a solver of the unconstrained system
    (test_scipy_shooting.py) must land on."""
    return lt3b.shoot(case10, stored_guess, min_altitude_km="off")


@pytest.fixture(scope="session")
def cli_verify(tmp_path_factory):
    """The directory `lt3b verify --from` the stored approximate solution writes."""
    out = tmp_path_factory.mktemp("verify")
    subprocess.run([str(LT3B_EXE), "verify", "--case", "10N", "--from", str(STORED_APPROX),
                    "--quiet", "--no-plots", "--out", str(out)], check=True, capture_output=True)
    return out


@pytest.fixture(scope="session")
def verified(case10, stored_approx):
    """lt3b.verify from the stored approximate solution: the run of cli_verify."""
    return lt3b.verify(case10, stored_approx)


def cli_error(*arguments):
    """The one-line message of a command line that fails on bad input."""
    run = subprocess.run([str(LT3B_EXE), *arguments], capture_output=True, text=True)
    assert run.returncode == 2
    prefix = "lt3b: error: "
    assert run.stderr.startswith(prefix)
    return run.stderr[len(prefix):].rstrip("\n")
