"""approx's order and min_altitude_km, and shoot's and verify's min_altitude_km: the command
line's --order and --min-altitude-km, with its checks and messages; and the touches and the
unconstrained extremal of a bounded result, as the files hold them."""

import json
import subprocess

import pytest

import lt3b
from conftest import LT3B_EXE, SOURCE_DIR, STORED_APPROX, cli_error

# The bound is a hard line for the solver: a touch converges within 1e-6 km of it
# (ShootingSolver::Options::touch_altitude_tolerance_km).
TOUCH_ALTITUDE_TOLERANCE_KM = 1e-6
# Two routes into the pipeline (from the guess, from the approximate solution) land on one
# extremal to round-off (test_pipeline.py).
SAME_EXTREMAL_TF_TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def small_case_path(tmp_path_factory):
    """The 10 N case with a swarm of 6 particles over 3 iterations: a whole run in about a
    second, with everything but the swarm's size as the case has it."""
    text = (SOURCE_DIR / "cases" / "10N.toml").read_text()
    for old, new in (("swarm_size = 60", "swarm_size = 6"), ("iterations = 500", "iterations = 3")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path_factory.mktemp("case") / "10N_small.toml"
    path.write_text(text)
    return path


def without_wall_time(text):
    doc = json.loads(text)
    doc.pop("wall_s")
    return doc


@pytest.mark.parametrize("python_value, cli_value", [
    ((3, 4), "3,4"),
    (None, None),
])
@pytest.mark.parametrize("altitude, cli_altitude", [
    ("off", "off"),
    (150, "150"),
    (None, None),
])
def test_approx_overrides_are_the_command_lines(tmp_path, small_case_path, python_value,
                                                cli_value, altitude, cli_altitude):
    out = tmp_path / "approx.json"
    command = [str(LT3B_EXE), "approx", "--case", str(small_case_path), "--no-polish",
               "--threads", "1", "--quiet", "--out", str(out)]
    if cli_value is not None:
        command += ["--order", cli_value]
    if cli_altitude is not None:
        command += ["--min-altitude-km", cli_altitude]
    subprocess.run(command, check=True, capture_output=True)
    case = lt3b.Case(str(small_case_path))
    result = lt3b.approx(case, order=python_value, min_altitude_km=altitude, polish=False,
                         threads=1)
    assert without_wall_time(result.to_json()) == without_wall_time(out.read_text())
    doc = result.to_dict()
    orders = python_value if python_value is not None else case.order
    assert doc["order"] == list(orders)
    # Order N has the constant term and N harmonics (eq. 24).
    assert len(doc["fourier"]["a"]) == orders[0] + 1
    assert len(doc["fourier"]["c"]) == orders[1] + 1
    required = {"off": None, 150: 150.0, None: case.min_altitude_km}[altitude]
    assert doc["required_min_altitude_km"] == required


# (keyword, Python value, flag, command-line text): each gives the flag's message, the keyword
# named instead of the flag.
BAD_OVERRIDES = [
    ("order", (5, 61), "--order", "5,61"),
    ("order_cap", (5, 7), "--order-cap", "5,7"),
    ("order_cap", (20, 61), "--order-cap", "20,61"),
    ("order_cap", "none", "--order-cap", "none"),
    ("order", (-1, 8), "--order", "-1,8"),
    ("min_altitude_km", -5.0, "--min-altitude-km", "-5"),
    ("min_altitude_km", float("inf"), "--min-altitude-km", "inf"),
    ("min_altitude_km", "nan", "--min-altitude-km", "nan"),
    ("min_altitude_km", "high", "--min-altitude-km", "high"),
    ("min_altitude_km", 500, "--min-altitude-km", "500"),
]


@pytest.mark.parametrize("keyword, value, flag, text", BAD_OVERRIDES)
def test_bad_override_has_the_command_lines_message(case10, keyword, value, flag, text):
    # flag=text: CLI11 would take a leading minus for an option of its own.
    expected = cli_error("approx", "--case", "10N", f"{flag}={text}").replace(flag, keyword, 1)
    with pytest.raises(lt3b.InputError) as error:
        lt3b.approx(case10, **{keyword: value})
    assert str(error.value) == expected


@pytest.mark.parametrize("call", ["shoot", "verify"])
def test_bad_altitude_is_refused_before_shooting(case10, stored_approx, call):
    expected = cli_error("approx", "--case", "10N", "--min-altitude-km=-5").replace(
        "--min-altitude-km", "min_altitude_km", 1)
    with pytest.raises(lt3b.InputError) as error:
        getattr(lt3b, call)(case10, stored_approx, min_altitude_km=-5)
    assert str(error.value) == expected


def test_bounded_extremal_touches_the_bound_and_keeps_the_unconstrained_one(
        case10, verified, cli_verify, unconstrained_extremal):
    bounded = verified.indirect
    cli = json.loads((cli_verify / "indirect.json").read_text())
    assert bounded.converged
    assert bounded.touches == cli["touches"]
    assert len(bounded.touches) >= 1
    for touch in bounded.touches:
        assert touch["altitude_km"] == pytest.approx(case10.min_altitude_km,
                                                     abs=TOUCH_ALTITUDE_TOLERANCE_KM)
        assert 0.0 < touch["t"] < bounded.tf
        assert touch["nu"] > 0.0
    free = bounded.unconstrained
    assert free is not None
    ours = without_wall_time(free.to_json())
    theirs = without_wall_time((cli_verify / "indirect_unconstrained.json").read_text())
    # verify names its own approx.json as the source, the module the file it read.
    assert ours.pop("source") == verified.approx.source
    assert theirs.pop("source") == "approx.json"
    assert ours == theirs
    assert free.touches == []
    assert free.unconstrained is None
    # Below the bound without it, and faster: a bound can only cost time.
    assert free.to_dict()["min_altitude_km"]["earth"] < case10.min_altitude_km
    assert free.tf < bounded.tf
    assert free.tf == pytest.approx(unconstrained_extremal.tf, rel=SAME_EXTREMAL_TF_TOLERANCE)


def test_shoot_without_the_bound_has_no_touches(case10, unconstrained_extremal):
    assert unconstrained_extremal.converged
    assert unconstrained_extremal.touches == []
    assert unconstrained_extremal.unconstrained is None
    assert "altitude" not in unconstrained_extremal.method


def test_a_result_read_back_has_its_touches_but_no_unconstrained(case10, verified):
    text = verified.indirect.to_json()
    read = lt3b.IndirectResult.from_json(case10, text, "indirect.json")
    assert read.to_json() == text
    assert read.touches == verified.indirect.touches
    assert read.unconstrained is None


def test_verify_without_the_bound_gives_the_command_lines_report(tmp_path, case10,
                                                                 stored_approx):
    subprocess.run([str(LT3B_EXE), "verify", "--case", "10N", "--from", str(STORED_APPROX),
                    "--min-altitude-km", "off", "--quiet", "--no-plots", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    result = lt3b.verify(case10, stored_approx, min_altitude_km="off")
    ours = json.loads(result.report_json())
    theirs = json.loads((tmp_path / "report.json").read_text())
    for report in (ours, theirs):
        for side in ("approx", "indirect"):
            report[side].pop("wall_s")
    assert ours == theirs
    assert not (tmp_path / "indirect_unconstrained.json").exists()
    assert result.indirect.touches == []
    assert result.indirect.unconstrained is None
