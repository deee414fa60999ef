"""lt3b.halo: the halo orbit of `lt3b halo`, the same file, and an orbit that closes under an
integration of its own."""

import json
import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import lt3b
from conftest import LT3B_EXE


def ballistic(mu):
    """The CR3BP without thrust in the synodic frame, written out here (METHOD.md section 2)."""
    def f(t, s):
        x, y, z, vx, vy, vz = s
        r1 = np.sqrt((x + mu) ** 2 + y ** 2 + z ** 2)
        r2 = np.sqrt((x - 1 + mu) ** 2 + y ** 2 + z ** 2)
        a1, a2 = (1 - mu) / r1 ** 3, mu / r2 ** 3
        return [vx, vy, vz,
                x + 2 * vy - a1 * (x + mu) - a2 * (x - 1 + mu),
                y - 2 * vx - a1 * y - a2 * y,
                -a1 * z - a2 * z]
    return f


def test_the_cases_halo_is_the_command_lines_file(case10, tmp_path):
    out = tmp_path / "halo.json"
    subprocess.run([str(LT3B_EXE), "halo", "--case", "10N", "--out", str(out)], check=True,
                   capture_output=True)
    result = lt3b.halo(case10)
    assert result.usable
    assert result.to_json() == out.read_text()
    assert result.document["lagrange"] == "L1" and result.document["branch"] == "south"
    assert result.document["mu_source"] == "case"
    back = lt3b.HaloResult.from_json(out.read_text(), str(out))
    assert back.to_json() == out.read_text()
    broken = json.loads(out.read_text())
    broken["initial"][1] = 1e-3
    with pytest.raises(lt3b.InputError, match=r"halo.json: initial must be a y = 0 crossing"):
        lt3b.HaloResult.from_json(json.dumps(broken))


def test_richardsons_l2_north_halo_closes_after_one_period():
    # Richardson's classes: about L2 the northern branch has its larger |z| half a period from
    # the reference crossing, so z there is positive.
    result = lt3b.halo(az_km=15000.0, lagrange="L2", branch="north")
    assert result.usable, result.failure
    doc = result.document
    assert doc["lagrange"] == "L2" and doc["branch"] == "north"
    assert doc["richardson"]["az_km"] == 15000.0
    # One period under scipy's DOP853 at 1e-12 returns to the start: the corrector's RKF78 and
    # the file's DOPRI5 both put the return near 1e-12; DOP853 at 1e-12 over this unstable orbit
    # (stability index ~900) keeps its own error under 1e-8.
    run = solve_ivp(ballistic(doc["mu"]), (0.0, doc["period"]), doc["initial"], method="DOP853",
                    rtol=1e-12, atol=1e-12, dense_output=True)
    assert np.max(np.abs(run.y[:, -1] - doc["initial"])) < 1e-8
    half = run.sol(0.5 * doc["period"])
    assert half[1] == pytest.approx(0.0, abs=1e-8)  # the other y = 0 crossing
    assert half[2] > 0.0


def test_a_correction_that_does_not_converge_is_a_status_not_a_file():
    result = lt3b.halo(az_km=10000.0, max_iterations=1)
    assert not result.usable
    assert "did not converge after 1 iteration" in result.correction
    assert result.document is None
    with pytest.raises(lt3b.InputError, match="halo: no file"):
        result.to_json()


@pytest.mark.parametrize("kwargs, message", [
    ({"lagrange": "L2"}, "lagrange and branch build Richardson's guess and need az_km"),
    ({"az_km": 15000.0, "lagrange": "L3"}, "lagrange must be L1 or L2"),
    ({"az_km": 15000.0, "branch": "east"}, "branch must be"),
    ({"az_km": 15000.0, "hold": "y0"}, "hold must be z0 or x0, got 'y0'"),
    ({"az_km": 15000.0, "mu": 0.7}, r"mu must be in \(0, 0.5\], got 0.7"),
    ({"az_km": 15000.0, "max_iterations": -1}, r"max_iterations must be in \[0, 1000\], got -1"),
    ({"az_km": 1e7}, "az_km must be in"),
    ({}, "halo needs case"),
])
def test_bad_input_names_the_keyword(kwargs, message):
    with pytest.raises(lt3b.InputError, match=message):
        lt3b.halo(**kwargs)
