"""lt3b.fuel: `lt3b fuel` on the runner (validation/fuel_run.h).

From the 10 N N_rev 5 family without the bound at 1.1 tf_min it reaches the command line's
committed result for that file (tests/data/10N_fuel.json, docs/10N/fuel/fuel.json); at tf = tf_min
the transfer is the minimum-time one, whose propellant is (tmax / c) tf_min in closed form; bad
input names the keyword, as the command line names its flag.
"""

import json

import pytest

import lt3b
from conftest import SOURCE_DIR, cli_error

START = SOURCE_DIR / "tests" / "data" / "10N_verify_indirect_unconstrained.json"
COMMITTED = SOURCE_DIR / "tests" / "data" / "10N_fuel.json"
# The committed result is converged with its end point within 1e-8 of the target (LU, VU) and
# lm(tf) within 1e-8: two converged solves of the one extremal agree to about that.
END_POINT = 1e-8
# The re-integration of a full-thrust arc: m_p = (tmax / c) tf_min to round-off.
ROUND_OFF = 1e-13


def test_the_committed_transfer_is_reached(case10, tmp_path):
    lines = []
    result = lt3b.fuel(case10, str(START), out=tmp_path, tf_ratio=1.1, plots=False,
                       progress=lines.append)
    committed = json.loads(COMMITTED.read_text())
    assert result.converged and result.status == "converged"
    (family,) = result.families
    assert family.n_rev == committed["n_rev"] == 5
    assert family.status == "converged"
    (point,) = family.points
    assert point["m_p"] == pytest.approx(committed["m_p"], abs=END_POINT)
    assert point["tf"] == pytest.approx(committed["tf"], rel=1e-12)
    assert len(point["switches"]) == len(committed["switches"])
    assert point["lambda0"] == pytest.approx(committed["lambda0"], rel=END_POINT)
    # The files hold the result's points.
    assert family.files == [str(tmp_path / name)
                            for name in ("fuel.json", "fuel_report.md", "fuel.csv")]
    assert json.loads((tmp_path / "fuel.json").read_text()) == point
    # Each accepted step of the homotopy is a line, the bang-bang Newton's last among them.
    steps = [line for line in lines if line.startswith("N_rev 5: fuel ")]
    assert any(" tf point " in line for line in steps)
    assert " bang-bang iteration " in steps[-1]


def test_at_the_minimum_time_the_propellant_is_full_thrusts(case10, tmp_path):
    start = lt3b.IndirectResult.from_json(case10, START.read_text(), str(START))
    result = lt3b.fuel(case10, start, out=tmp_path, tf_ratio=1.0, plots=False)
    assert result.converged
    (point,) = result.families[0].points
    engine = case10.engine
    assert point["m_p"] == pytest.approx(engine.tmax / engine.c * start.tf, abs=ROUND_OFF)
    assert point["source"] == str(START)


@pytest.mark.parametrize("keywords, flags, message", [
    (dict(tf_ratio=0.9), ["--tf-ratio", "0.9"],
     "{} must be >= 1 (no transfer is faster than the minimum time), got 0.9"),
    (dict(tf_days=0.0), ["--tf-days", "0"], "{} must be > 0, got 0"),
    (dict(sweep=(1.1, 1.2), sweep_points=1), ["--sweep", "1.1..1.2", "--sweep-points", "1"],
     "{} must be >= 2, got 1"),
])
def test_bad_input_names_the_keyword(case10, tmp_path, keywords, flags, message):
    out = tmp_path / "out"
    with pytest.raises(lt3b.InputError) as error:
        lt3b.fuel(case10, str(START), out=out, **keywords)
    keyword = "sweep_points" if "sweep_points" in keywords else next(iter(keywords))
    assert str(error.value) == message.format(keyword)
    flag = flags[-2]
    assert cli_error("fuel", "--case", "10N", "--from", str(START), *flags,
                     "--out", str(out)) == message.format(flag)
    assert not out.exists()


def test_the_start_is_given_once(case10, tmp_path):
    with pytest.raises(lt3b.InputError, match="^fuel needs a start: start or ladder$"):
        lt3b.fuel(case10, out=tmp_path, tf=2.0)
    with pytest.raises(lt3b.InputError,
                       match="^start and ladder both name the start: give one$"):
        lt3b.fuel(case10, str(START), out=tmp_path, ladder=tmp_path, tf=2.0)
