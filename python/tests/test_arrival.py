"""arrival='halo': the insertion phase free on the target's halo, as --arrival halo on the command
line (shooting/README.md and approx/README.md, "The free insertion phase")."""

import json

import pytest

import lt3b
from conftest import SOURCE_DIR

HALO_DOCS = SOURCE_DIR / "docs" / "10N" / "halo-arrival"
# "converged" for the free phase: the end point and the transversality to 1e-9 on the
# re-integration (shooting/README.md).
TRANSVERSALITY = 1e-9


def read_approx(case, path):
    return lt3b.ApproxResult.from_json(case, path.read_text(), str(path))


def test_free_phase_from_the_n_rev_3_guide_is_the_command_lines_extremal(case10):
    """From the committed N_rev 3 guide of the 10 N scan, as `lt3b shoot --arrival halo` did for
    docs/10N/halo-arrival/nrev4.json: the same extremal, stationary in the phase, and not slower
    than the fixed-point one it was freed from."""
    guide = read_approx(case10, SOURCE_DIR / "docs" / "10N" / "scan_n3_approx.json")
    result = lt3b.shoot(case10, guide, arrival="halo")
    cli = json.loads((HALO_DOCS / "nrev4.json").read_text())
    assert result.converged
    assert result.arrival["kind"] == "halo"
    assert result.arrival["tau"] == pytest.approx(cli["arrival"]["tau"], abs=1e-9)
    assert result.tf == pytest.approx(cli["tf"], rel=1e-12)
    assert abs(result.reintegration["transversality"]) < TRANSVERSALITY
    assert result.tf < result.to_dict()["fixed_point"]["tf"]


def test_a_free_phase_approximate_solution_reads_back_with_its_phase(case10):
    path = HALO_DOCS / "approx" / "approx.json"
    approx = read_approx(case10, path)
    stored = json.loads(path.read_text())["arrival"]
    assert approx.arrival == stored
    assert approx.arrival["kind"] == "halo"
    assert 0 < approx.arrival["tau"] < approx.arrival["halo_period"]


def test_an_unknown_arrival_names_the_keyword(case10, stored_approx):
    with pytest.raises(ValueError, match=r"^arrival must be point or halo, got 'orbit'$"):
        lt3b.shoot(case10, stored_approx, arrival="orbit")
    with pytest.raises(ValueError, match=r"^arrival must be point or halo, got 'orbit'$"):
        lt3b.approx(case10, arrival="orbit")
