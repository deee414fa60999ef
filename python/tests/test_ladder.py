"""lt3b.ladder: `lt3b ladder` on the runner (validation/ladder.h).

From 10 N to 9 N with one family per level it reaches, at 10 N, the N_rev 5 extremal under the
200 km bound that `lt3b verify --case 10N` shoots from its approximate solution
(tests/data/10N_verify_indirect.json): two routes to one extremal. A rerun resumes from the files
and solves nothing again; bad input names the keyword, as the command line names its flag.
"""

import json

import pytest

import lt3b
from conftest import SOURCE_DIR, cli_error

VERIFIED = SOURCE_DIR / "tests" / "data" / "10N_verify_indirect.json"
BOUNDED = VERIFIED  # an extremal with a touch: no family to follow from
# Both extremals are converged to 1e-9 LU/VU at the end point; their tf agree to about that.
END_POINT = 1e-9


def test_ten_to_nine_newtons_reaches_the_verified_extremal_and_resumes(case10, tmp_path):
    lines = []
    result = lt3b.ladder(case10, (10.0, 9.0), out=tmp_path, points=2, families=1,
                         scan_nrev=(5, 5), progress=lines.append)
    assert result.stopped == [] and not result.timed_out
    assert [level["thrust_n"] for level in result.fastest] == [10.0, 9.0]
    rows = {(row["thrust_n"], row["n_rev"]): row for row in result.rows}
    assert all(row["converged"] for row in rows.values())
    verified = json.loads(VERIFIED.read_text())
    assert rows[(10.0, 5)]["tf"] == pytest.approx(verified["tf"], abs=END_POINT)
    assert rows[(10.0, 5)]["touches"] == len(verified["touches"])
    assert (9.0, 5) in rows
    # What the call returned is what it wrote, and the walk told its progress.
    assert json.loads((tmp_path / "ladder.json").read_text())["rows"] == result.rows
    assert any(line.startswith("level 9 N done") for line in lines)

    again = []
    resumed = lt3b.ladder(case10, (10.0, 9.0), out=tmp_path, points=2, families=1,
                          scan_nrev=(5, 5), progress=again.append)
    assert resumed.rows == result.rows
    assert not any("thrust continuation" in line for line in again)


@pytest.mark.parametrize("keywords, flags, message", [
    (dict(thrust_n=(10.0, 9.0), points=1), ["--thrust-n", "10..9", "--points", "1"],
     "{} must be >= 2, got 1"),
    (dict(thrust_n=(10.0, 9.0), families=0), ["--thrust-n", "10..9", "--families", "0"],
     "{} must be >= 1, got 0"),
    (dict(thrust_n=(5.0, 5.0)), ["--thrust-n", "5..5"], "{}: the range 5..5 is one point"),
    (dict(thrust_n=(20.0, 0.4)), ["--thrust-n", "20..0.4"],
     "{}: each end must be a thrust in (0.5, 50] N, got 0.4"),
])
def test_bad_input_names_the_keyword(case10, tmp_path, keywords, flags, message):
    out = tmp_path / "out"
    thrust_n = keywords.pop("thrust_n")
    with pytest.raises(lt3b.InputError) as error:
        lt3b.ladder(case10, thrust_n, out=out, **keywords)
    keyword = next(iter(keywords)) if keywords else "thrust_n"
    assert str(error.value) == message.format(keyword)
    assert cli_error("ladder", "--case", "10N", *flags, "--out", str(out)) == \
        message.format(flags[-2])
    assert not out.exists()


def test_a_start_with_touches_is_bad_input(case10, tmp_path):
    out = tmp_path / "out"
    with pytest.raises(lt3b.InputError) as error:
        lt3b.ladder(case10, (10.0, 4.0), out=out, start=BOUNDED)
    assert str(error.value) == (
        f"start: {BOUNDED} must be a converged extremal without touches (the family without the "
        "bound: the _unconstrained file beside a bounded one)")
    assert not out.exists()
