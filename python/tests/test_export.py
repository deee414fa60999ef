"""lt3b.export and lt3b.ephemeris: `lt3b export` and `lt3b ephemeris` on the same inputs.

The OEM is parsed by its grammar (CCSDS 502.0-B-2 KVN: header, metadata, data) and its end points
set against the maps of the case's states computed here from python3-erfa's Moon (the frame of
ephemeris/frame.h written out again); the ephemeris result is the command line's file field by
field, and scripts/check_ephemeris_transfer.py re-integrates it with scipy from its numbers.
"""

import datetime
import json
import re
import subprocess
import sys

import erfa
import numpy as np
import pytest

import lt3b
from conftest import LT3B_EXE, SOURCE_DIR, STORED_APPROX, cli_error

EPOCH = "2027-01-15T00:00:00"
INDIRECT = SOURCE_DIR / "docs" / "10N" / "indirect.json"
# 10 N's N_rev 4 family without the bound: the command line's own ephemeris test takes it.
NREV4 = SOURCE_DIR / "tests" / "data" / "10N_scan_n3_indirect.json"
AU_KM = erfa.DAU / 1e3
# The data lines print 16 significant digits ("% .15e"): 1e-12 km at the departure's 6778 km;
# the maps here and in lt3b differ by rounding (a few 1e-16 of the Moon's 4e5 km through the
# rotation), below this.
PRINTED_KM = 1e-9
PRINTED_KMS = 1e-12
# The committed extremal's re-integration meets the target to 1e-9 LU (test_files.py); the OEM's
# last line is the fixed map (L = lu_km) of that end point.
CONVERGED_LU = 1e-9


def moon_km(jd1, jd2, s):
    return erfa.moon98(jd1, jd2 + s / erfa.DAYSEC)[0] * AU_KM


def mapped_km(case, epoch, synodic, t, pulsating=False):
    """ephemeris/frame.h's map of a synodic state at t TU after epoch: [r km, v km/s] in GCRS."""
    date, time = epoch.split("T")
    y, mo, d = (int(x) for x in date.split("-"))
    h, mi, sec = time.split(":")
    jd1, jd2 = erfa.dtf2d("TDB", y, mo, d, int(h), int(mi), float(sec))
    s, step = t * case.units.tu_s, 1800.0
    r = [moon_km(jd1, jd2, s + k * step) for k in (-2, -1, 0, 1, 2)]
    v = (8 * (r[3] - r[1]) - (r[4] - r[0])) / (12 * step)
    a = (16 * (r[3] + r[1]) - (r[4] + r[0]) - 30 * r[2]) / (12 * step * step)
    dist = np.linalg.norm(r[2])
    x = r[2] / dist
    hv = np.cross(r[2], v)
    z = hv / np.linalg.norm(hv)
    axes = np.column_stack([x, np.cross(z, x), z])
    omega = np.linalg.norm(hv) / dist**2 * z + dist * np.dot(a, z) / np.linalg.norm(hv) * x
    length, rate = (dist, np.dot(r[2], v) / dist) if pulsating else (case.units.lu_km, 0.0)
    q = np.array(synodic[:3]) + np.array([case.mu, 0.0, 0.0])
    w = axes.T @ omega
    position = length * axes @ q
    velocity = axes @ (rate * q + length * np.cross(w, q)
                       + (length / case.units.tu_s) * np.array(synodic[3:]))
    return np.concatenate([position, velocity])


def parse_oem(text):
    """The OEM's header, metadata (key -> value), data lines (epoch, state) and comments per
    section; fails on anything out of the standard's order."""
    lines = [line for line in text.split("\n") if line.strip()]
    assert lines[0] == "CCSDS_OEM_VERS = 2.0"
    sections = {"header": {}, "metadata": {}, "data": []}
    comments = {"header": [], "metadata": [], "data": []}
    section = "header"
    for line in lines[1:]:
        if line == "META_START":
            assert section == "header"
            section = "metadata"
            continue
        if line == "META_STOP":
            assert section == "metadata"
            section = "data"
            continue
        if line.startswith("COMMENT"):
            # Comments only at the start of a section.
            already = sections[section]
            assert not already, f"COMMENT after the start of the {section}: {line}"
            comments[section].append(line[len("COMMENT "):])
            continue
        if section == "data":
            fields = line.split()
            assert len(fields) == 7, line
            sections["data"].append((fields[0], np.array([float(f) for f in fields[1:]])))
        else:
            key, sep, value = line.partition(" = ")
            assert sep and re.fullmatch(r"[A-Z_]+", key), line
            sections[section][key] = value
    assert section == "data"
    return sections, comments


def tdb_seconds(text, start):
    fmt = "%Y-%m-%dT%H:%M:%S.%f"
    return (datetime.datetime.strptime(text, fmt) - datetime.datetime.strptime(start, fmt)
            ).total_seconds()


@pytest.fixture(scope="module")
def indirect10(case10):
    return lt3b.IndirectResult.from_json(case10, INDIRECT.read_text(), str(INDIRECT))


def test_oem_of_an_extremal_starts_at_the_mapped_departure_and_ends_at_the_target(
        case10, indirect10):
    result = lt3b.export(case10, indirect10, EPOCH, step_s=300.0)
    sections, comments = parse_oem(result.text)
    meta = sections["metadata"]
    assert sections["header"]["ORIGINATOR"] == "lt3b"
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d", sections["header"]["CREATION_DATE"])
    assert meta["REF_FRAME"] == "EME2000"
    assert meta["CENTER_NAME"] == "EARTH"
    assert meta["TIME_SYSTEM"] == "TDB"
    data = sections["data"]
    assert result.kind == "indirect"
    assert result.data_lines == len(data)
    assert (meta["START_TIME"], meta["STOP_TIME"]) == (data[0][0], data[-1][0])
    assert (result.start_time, result.stop_time) == (data[0][0], data[-1][0])
    # One mass-and-thrust comment per data line, at the same epoch.
    assert [c.split()[0] for c in comments["data"][1:]] == [d[0] for d in data]

    # Every step_s, and the end at tf.
    times = np.array([tdb_seconds(d[0], data[0][0]) for d in data])
    assert data[0][0].startswith(EPOCH)
    assert np.all(np.abs(np.diff(times[:-1]) - 300.0) < 1e-5)
    tf_s = indirect10.tf * case10.units.tu_s
    assert times[-1] == pytest.approx(tf_s, abs=1e-5)  # the epochs print microseconds
    assert result.tf == indirect10.tf

    departure = mapped_km(case10, EPOCH, case10.initial, 0.0)
    assert np.abs(data[0][1][:3] - departure[:3]).max() < PRINTED_KM
    assert np.abs(data[0][1][3:] - departure[3:]).max() < PRINTED_KMS
    arrival = mapped_km(case10, EPOCH, case10.target, indirect10.tf)
    assert np.linalg.norm(data[-1][1][:3] - arrival[:3]) < CONVERGED_LU * case10.units.lu_km


def test_oem_is_the_command_lines_byte_for_byte(tmp_path, case10):
    out = tmp_path / "approx.oem"
    subprocess.run([str(LT3B_EXE), "export", "--from", str(STORED_APPROX), "--epoch", EPOCH,
                    "--format", "oem", "--case", "10N", "--out", str(out)],
                   check=True, capture_output=True)
    theirs = out.read_text()
    created = re.search(r"^CREATION_DATE = (.*)$", theirs, re.M).group(1)
    ours = lt3b.export(case10, STORED_APPROX, EPOCH, creation_date=created)
    assert ours.kind == "approx"
    assert ours.text == theirs


def test_bad_export_input_has_the_command_lines_message(tmp_path, case10, indirect10):
    base = ["export", "--from", str(INDIRECT), "--format", "oem", "--out",
            str(tmp_path / "x.oem")]
    expected = cli_error(*base, "--epoch", "2027-02-30T00:00:00").replace("--epoch", "epoch", 1)
    with pytest.raises(lt3b.InputError) as error:
        lt3b.export(case10, indirect10, "2027-02-30T00:00:00")
    assert str(error.value) == expected
    expected = cli_error(*base, "--epoch", EPOCH, "--step-s=-1").replace("--step-s", "step_s", 1)
    with pytest.raises(lt3b.InputError) as error:
        lt3b.export(case10, indirect10, EPOCH, step_s=-1.0)
    assert str(error.value) == expected
    assert not (tmp_path / "x.oem").exists()


@pytest.fixture(scope="module")
def cli_ephemeris(tmp_path_factory):
    out = tmp_path_factory.mktemp("ephemeris")
    subprocess.run([str(LT3B_EXE), "ephemeris", "--from", str(NREV4), "--epoch", EPOCH,
                    "--out", str(out)], check=True, capture_output=True)
    return out


@pytest.fixture(scope="module")
def ephemeris_n4(case10):
    return lt3b.ephemeris(case10, NREV4, EPOCH)


def without_wall_time(document):
    if isinstance(document, dict):
        return {k: without_wall_time(v) for k, v in document.items() if k != "wall_s"}
    if isinstance(document, list):
        return [without_wall_time(v) for v in document]
    return document


def test_ephemeris_is_the_command_lines_file_field_by_field(ephemeris_n4, cli_ephemeris):
    theirs = json.loads((cli_ephemeris / "ephemeris.json").read_text())
    ours = ephemeris_n4.to_dict()
    assert ephemeris_n4.converged and theirs["converged"]
    assert without_wall_time(ours) == without_wall_time(theirs)
    # The report is the file's but for its wall times.
    wall = re.compile(r"\d+\.\d+ s\b")
    assert (wall.sub("<s>", ephemeris_n4.report_markdown())
            == wall.sub("<s>", (cli_ephemeris / "ephemeris.md").read_text()))
    assert ephemeris_n4.tf == theirs["tf"]
    assert ephemeris_n4.source == str(NREV4)


def test_ephemeris_from_a_result_is_the_one_from_its_file(case10, ephemeris_n4):
    read = lt3b.IndirectResult.from_json(case10, NREV4.read_text(), str(NREV4))
    again = lt3b.ephemeris(case10, read, EPOCH)
    assert without_wall_time(again.to_dict()) == without_wall_time(ephemeris_n4.to_dict())


def test_ephemeris_file_passes_the_independent_reintegration(tmp_path, ephemeris_n4):
    path = tmp_path / "ephemeris.json"
    path.write_text(ephemeris_n4.to_json())
    run = subprocess.run([sys.executable, str(SOURCE_DIR / "scripts" /
                                              "check_ephemeris_transfer.py"), str(path)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "PASS" in run.stdout


def test_ephemeris_trajectory_and_its_oem_end_at_the_mapped_target(case10, ephemeris_n4):
    doc = ephemeris_n4.to_dict()
    lu, tu = case10.units.lu_km, case10.units.tu_s
    end = ephemeris_n4.trajectory.state[-1]
    arrival = mapped_km(case10, EPOCH, case10.target, ephemeris_n4.tf, pulsating=True)
    assert np.linalg.norm(end[:3] * lu - arrival[:3]) < CONVERGED_LU * lu
    assert np.linalg.norm(end[3:] * lu / tu - arrival[3:]) < CONVERGED_LU * lu / tu
    oem = lt3b.export(case10, ephemeris_n4, doc["epoch"], step_s=600.0)
    data = parse_oem(oem.text)[0]["data"]
    assert oem.kind == "ephemeris"
    departure = mapped_km(case10, EPOCH, case10.initial, 0.0)
    assert np.abs(data[0][1][:3] - departure[:3]).max() < PRINTED_KM
    assert np.linalg.norm(data[-1][1][:3] - arrival[:3]) < CONVERGED_LU * lu


def test_bad_ephemeris_input_names_the_field(case10):
    bounded = SOURCE_DIR / "tests" / "data" / "10N_verify_indirect.json"
    expected = cli_error("ephemeris", "--from", str(bounded), "--epoch", EPOCH, "--out",
                         "/nonexistent/never")
    with pytest.raises(lt3b.InputError) as error:
        lt3b.ephemeris(case10, bounded, EPOCH)
    assert str(error.value) == expected
