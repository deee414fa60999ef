"""Bad input raises lt3b.InputError, a ValueError, with the command line's one-line message."""

import json

import numpy as np
import pytest

import lt3b
from conftest import STORED_APPROX, cli_error


def test_input_error_is_a_value_error():
    assert issubclass(lt3b.InputError, ValueError)


def test_unknown_case_has_the_command_lines_message():
    with pytest.raises(ValueError) as error:
        lt3b.Case("11N")
    assert str(error.value) == cli_error("approx", "--case", "11N")
    assert str(error.value) == ("unknown built-in case '11N' (built-in cases: 10N, 5N, 2N; or "
                                "give the path of a .toml case file)")


def test_file_of_another_case_has_the_command_lines_message(tmp_path, case10):
    doc = json.loads(STORED_APPROX.read_text())
    doc["engine"]["tmax"] *= 2
    path = tmp_path / "other_engine.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(lt3b.InputError) as error:
        lt3b.ApproxResult.from_json(case10, path.read_text(), str(path))
    assert str(error.value) == f"{path}: engine does not match case 10N"
    assert str(error.value) == cli_error("shoot", "--case", "10N", "--from", str(path))


def test_approx_file_read_as_a_guess_names_the_kind(case10):
    with pytest.raises(ValueError, match='kind must be "costate_guess", got "approx"'):
        lt3b.CostateGuess.from_json(case10, STORED_APPROX.read_text(), "approx.json")


def test_malformed_json_names_the_source(case10):
    with pytest.raises(ValueError, match=r"^broken\.json: not valid JSON"):
        lt3b.ApproxResult.from_json(case10, '{"tf": ', "broken.json")


def test_wrong_state_size_names_the_argument(case10):
    with pytest.raises(ValueError) as error:
        lt3b.MinTimeSystem(case10).rhs(np.zeros(7))
    assert str(error.value) == ("y ([x, y, z, vx, vy, vz, m, lr, lv, lm]) must hold 14 numbers, "
                                "got 7")


def test_unknown_stepper_is_bad_input(case10):
    y0 = np.concatenate([case10.initial, [1.0]])
    with pytest.raises(ValueError, match="stepper must be 'rkf78' or 'dopri5', got 'euler'"):
        lt3b.propagate(lt3b.Cr3bpSystem(case10), y0, 0.1, stepper="euler")


def test_numerical_failure_is_a_status_not_an_exception(case10):
    # Full thrust for longer than the propellant lasts: the core refuses before the first step.
    y0 = np.concatenate([case10.initial, [1.0]])
    burnout = 1.0 / case10.engine.mass_flow
    result = lt3b.propagate(lt3b.Cr3bpSystem(case10), y0, 1.5 * burnout,
                            alpha=[1.0, 0.0, 0.0], u=1.0)
    assert not result.ok
    assert result.status == "propellant exhausted"
