"""Shared fixtures: the 10 N case, its stored approximate solution, and the paths of the tree.

ctest sets LT3B_SOURCE_DIR and LT3B_BINARY_DIR; run by hand, the defaults assume python/tests in
the source tree and the build in build/.
"""

import os
import pathlib

import pytest

import lt3b

SOURCE_DIR = pathlib.Path(
    os.environ.get("LT3B_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("LT3B_BINARY_DIR", SOURCE_DIR / "build"))
LT3B_EXE = BINARY_DIR / "app" / "lt3b"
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
