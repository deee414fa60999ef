"""The result objects are the project's files: to_json() gives the bytes the command line writes,
from_json() reads them with its checks."""

import json
import subprocess

import pytest

import lt3b
from conftest import LT3B_EXE, SOURCE_DIR, STORED_APPROX


@pytest.mark.parametrize("path", [STORED_APPROX, SOURCE_DIR / "docs" / "10N" / "approx.json"])
def test_approx_file_round_trips_bit_for_bit(case10, path):
    text = path.read_text()
    result = lt3b.ApproxResult.from_json(case10, text, str(path))
    assert result.to_json() == text
    on_disk = json.loads(text)
    assert result.tf == on_disk["tf"]
    assert result.n_rev == on_disk["n_rev"]
    assert result.fourier == on_disk["fourier"]


def test_reintegrated_approx_reproduces_the_files_figures(stored_approx):
    # The file's law re-integrated by the code and tolerance that wrote it: the same operations.
    file_m_p_tolerance = 1e-15
    on_disk = json.loads(STORED_APPROX.read_text())
    traj = stored_approx.trajectory
    assert traj.t[0] == 0.0
    assert traj.t[-1] == pytest.approx(on_disk["tf"], abs=file_m_p_tolerance)
    assert traj.state.shape == (len(traj), 6)
    assert traj.thrust.shape == (len(traj), 3)
    # Always-on thrust: m(tf) = 1 - m_p, m_p as the file states it.
    assert 1.0 - traj.mass[-1] == pytest.approx(on_disk["m_p"], abs=file_m_p_tolerance)


@pytest.mark.parametrize(
    "path", [SOURCE_DIR / "docs" / "10N" / "indirect.json",
             SOURCE_DIR / "docs" / "10N-nrev7" / "indirect.json"])
def test_indirect_file_round_trips_bit_for_bit(case10, path):
    # Its re-integration meets the target: the committed extremals converged to 1e-9 LU.
    target_position_tolerance = 1e-9
    text = path.read_text()
    result = lt3b.IndirectResult.from_json(case10, text, str(path))
    assert result.to_json() == text
    assert result.converged
    end = result.trajectory.state[-1, :3]
    assert abs(end - case10.target[:3]).max() < target_position_tolerance


def test_guess_file_is_the_command_lines_byte_for_byte(tmp_path, case10, stored_guess):
    out = tmp_path / "guess.json"
    subprocess.run(
        [str(LT3B_EXE), "guess", "--case", "10N", "--from", str(STORED_APPROX), "--out", str(out)],
        check=True, capture_output=True)
    text = out.read_text()
    assert stored_guess.to_json() == text
    read = lt3b.CostateGuess.from_json(case10, text, str(out))
    assert read.to_json() == text
    assert list(read.lambda0) == json.loads(text)["lambda0"]
    assert read.n_rev == stored_guess.n_rev


def test_shooting_file_is_the_command_lines_but_for_wall_time(tmp_path, case10, extremal):
    guess = tmp_path / "guess.json"
    shot = tmp_path / "shot.json"
    subprocess.run([str(LT3B_EXE), "guess", "--case", "10N", "--from", str(STORED_APPROX),
                    "--out", str(guess)], check=True, capture_output=True)
    subprocess.run([str(LT3B_EXE), "shoot", "--case", "10N", "--guess", str(guess),
                    "--out", str(shot)], check=True, capture_output=True)
    ours = json.loads(extremal.to_json())
    theirs = json.loads(shot.read_text())
    for doc in (ours, theirs):
        doc.pop("wall_s")
        doc.pop("source")
    assert ours == theirs
