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


@pytest.fixture(scope="session")
def case10_unconstrained(tmp_path_factory):
    """The 10 N case without the altitude bound (the paper's problem, min_altitude_km = "off")."""
    text = (SOURCE_DIR / "cases" / "10N.toml").read_text()
    assert "min_altitude_km = 200.0" in text
    path = tmp_path_factory.mktemp("case") / "10N.toml"
    path.write_text(text.replace("min_altitude_km = 200.0", 'min_altitude_km = "off"'))
    return lt3b.Case(str(path))


@pytest.fixture(scope="session")
def unconstrained_extremal(case10_unconstrained):
    """The extremal of the problem without the bound, shot from the stored approximate solution's
    guess: the one a solver of the unconstrained system (test_scipy_shooting.py) must land on."""
    approx = lt3b.ApproxResult.from_json(case10_unconstrained, STORED_APPROX.read_text(),
                                         str(STORED_APPROX))
    return lt3b.shoot(case10_unconstrained, lt3b.guess(case10_unconstrained, approx))

