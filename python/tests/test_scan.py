"""scan(): the command line's scan from Python, and scan.json read back."""

import json

import pytest

import lt3b
from conftest import SOURCE_DIR

COMMITTED_SCAN = SOURCE_DIR / "docs" / "10N" / "scan.json"
# One code path, one input (the guide's swarm is seeded): the numbers agree to round-off.
SAME_RUN_TF_TOLERANCE = 1e-12


def test_scan_json_round_trips_bit_for_bit():
    text = COMMITTED_SCAN.read_text()
    assert lt3b.ScanResult.from_json(text, str(COMMITTED_SCAN)).to_json() == text


def test_one_count_gives_the_command_lines_family_and_its_bounded_extremal(case10):
    """docs/10N/scan.json is `lt3b scan --case 10N --nrev 3..8`; its N_rev 5 row is this guide."""
    lines = []
    result = lt3b.scan(case10, (5, 5), rotation=False, progress=lines.append)
    committed = json.loads(COMMITTED_SCAN.read_text())
    theirs = next(f for f in committed["families"] if f["n_rev"] == 5)
    (ours,) = result.families
    assert ours["n_rev"] == 5
    assert ours["tf"] == pytest.approx(theirs["tf"], rel=SAME_RUN_TF_TOLERANCE)
    assert ours["bounded"]["tf"] == pytest.approx(theirs["bounded"]["tf"],
                                                  rel=SAME_RUN_TF_TOLERANCE)
    assert ours["bounded"]["touches"] == theirs["bounded"]["touches"] == 1
    assert result.fastest_feasible_n_rev == 5
    assert set(result.files) == {"scan_n5_approx.json", "scan_n5_indirect.json",
                                 "scan_n5_indirect_unconstrained.json"}
    bounded = json.loads(result.files["scan_n5_indirect.json"])
    assert bounded["tf"] == ours["bounded"]["tf"]
    assert json.loads(result.to_json()) == result.to_dict()
    assert "fastest converged extremal" in result.report_text()
    assert any(line.startswith("swarm") for line in lines)


def test_a_reversed_range_is_a_value_error(case10):
    with pytest.raises(ValueError, match=r"^nrev: the range must be A\.\.B"):
        lt3b.scan(case10, (8, 3))
