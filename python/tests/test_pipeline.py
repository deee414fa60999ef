"""verify and shoot from the stored 10 N approximate solution give the command line's numbers."""

import json

import pytest

import lt3b

# One code path, one input: the numbers agree to round-off in the last digits of the file.
SAME_RUN_TF_TOLERANCE = 1e-12


def test_verify_gives_the_command_lines_report(verified, cli_verify):
    result = verified
    ours = json.loads(result.report_json())
    theirs = json.loads((cli_verify / "report.json").read_text())
    assert ours["indirect"]["tf"] == pytest.approx(theirs["indirect"]["tf"],
                                                   rel=SAME_RUN_TF_TOLERANCE)
    for report in (ours, theirs):
        for side in ("approx", "indirect"):
            report[side].pop("wall_s")
    assert ours == theirs
    assert "indirect" in result.report_text()


def test_shoot_from_the_approx_gives_the_command_lines_extremal(case10, stored_approx, cli_verify):
    result = lt3b.shoot(case10, stored_approx)
    cli = json.loads((cli_verify / "indirect.json").read_text())
    assert result.converged
    assert result.tf == pytest.approx(cli["tf"], rel=SAME_RUN_TF_TOLERANCE)
    assert result.n_rev == cli["n_rev"]


def test_shoot_from_the_guess_lands_on_the_extremal_of_shoot_from_the_approx(
        case10, stored_approx, extremal):
    from_approx = lt3b.shoot(case10, stored_approx)
    assert extremal.converged
    assert extremal.tf == pytest.approx(from_approx.tf, rel=SAME_RUN_TF_TOLERANCE)
