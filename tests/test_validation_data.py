"""Tests of the reference data loaders (pinneck.analysis.validation.nbdl_data, .panjabi_data).

Raw values are read independently of the loader: with the csv module, from the files found
through importlib.resources, and some are quoted from the file text. Expected facts about
the data come from data/nbdl/README.md and data/panjabi/README.md.
"""

from __future__ import annotations

import csv
import io
import math
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

from pinneck.analysis.validation import (
    NBDL_CHANNELS,
    NBDL_COLUMNS,
    PANJABI_LEVEL_JOINTS,
    PANJABI_LEVELS,
    PANJABI_PLANE_COMPONENTS,
    PANJABI_PLANES,
    NbdlTest,
    bundled_nbdl_subjects,
    load_nbdl,
    load_panjabi,
    nbdl_corridor,
    nbdl_data,
)
from pinneck.exceptions import InputError, NotFoundError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

NBDL_DIR = files("pinneck").joinpath("data", "nbdl")
PANJABI_DIR = files("pinneck").joinpath("data", "panjabi")
#: The subjects the README says are bundled (more may be added; none may be assumed away).
README_SUBJECTS = ("1635", "1636", "1637", "1638")
#: Unit factors to SI, written out here rather than taken from the module.
TO_SI = {"g": 9.80665, "mm": 1e-3, "deg": math.pi / 180, "rad/s^2": 1.0}
SI_NAMES = {
    "t1_ax_g": ("t1_acc_x", "g"),
    "t1_az_g": ("t1_acc_z", "g"),
    "t1_x_mm": ("t1_disp_x", "mm"),
    "t1_z_mm": ("t1_disp_z", "mm"),
    "t1_roty_deg": ("t1_rot_y", "deg"),
    "head_ax_g": ("head_acc_x", "g"),
    "head_az_g": ("head_acc_z", "g"),
    "head_x_mm": ("head_disp_x", "mm"),
    "head_z_mm": ("head_disp_z", "mm"),
    "head_roty_deg": ("head_rot_y", "deg"),
    "head_alphay_rad_s2": ("head_alpha_y", "rad/s^2"),
}


def raw_nbdl(subject: str) -> dict[str, np.ndarray]:
    """Columns of a bundled NBDL file, read with the csv module."""
    text = NBDL_DIR.joinpath(f"subject-{subject}.csv").read_text(encoding="utf-8")
    rows = list(csv.DictReader(io.StringIO(text)))
    return {name: np.array([float(row[name]) for row in rows]) for name in rows[0]}


def raw_nbdl_text(subject: str = "1635") -> str:
    return NBDL_DIR.joinpath(f"subject-{subject}.csv").read_text(encoding="utf-8")


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def edit_nbdl(transform) -> str:
    """Subject 1635's text with its lines transformed (list of lines in, list out)."""
    return "\n".join(transform(raw_nbdl_text().splitlines())) + "\n"


# ----------------------------------------------------------------------------- bundled NBDL


def test_bundled_subjects_include_the_readme_ones():
    subjects = bundled_nbdl_subjects()
    assert set(README_SUBJECTS) <= set(subjects)
    assert subjects == sorted(subjects, key=int)


@pytest.mark.parametrize("subject", README_SUBJECTS)
def test_load_bundled_subject_converts_every_column(subject):
    raw = raw_nbdl(subject)
    test = load_nbdl(subject)
    assert test.subject == subject
    assert test.source.endswith(f"subject-{subject}.csv")
    # README: one time base, 0 to 299 ms every 0.5 ms.
    assert test.time_s.shape == (599,)
    np.testing.assert_allclose(test.time_s, raw["time_ms"] * 1e-3, rtol=0, atol=1e-15)
    assert test.time_s[-1] == pytest.approx(0.299)
    assert test.dt_s == pytest.approx(0.0005)
    assert list(raw) == list(NBDL_COLUMNS)
    for column, (name, unit) in SI_NAMES.items():
        np.testing.assert_allclose(getattr(test, name), raw[column] * TO_SI[unit], rtol=1e-15)
        np.testing.assert_allclose(test.channel(name), raw[column] * TO_SI[unit], rtol=1e-15)


def test_single_values_quoted_from_the_file():
    # subject-1635.csv, line 3 (t = 0.5 ms): t1_ax_g = -0.000788, t1_x_mm = -0.00174042,
    # head_alphay_rad_s2 = -3.4359; line 4 (t = 1 ms): head_roty_deg = -5.72958e-05.
    test = load_nbdl("1635")
    assert test.time_s[1] == pytest.approx(0.5e-3, rel=1e-15)
    assert test.t1_acc_x[1] == pytest.approx(-0.000788 * 9.80665, rel=1e-15)
    assert test.t1_disp_x[1] == pytest.approx(-0.00174042e-3, rel=1e-15)
    assert test.head_alpha_y[1] == pytest.approx(-3.4359, rel=1e-15)
    assert test.head_rot_y[2] == pytest.approx(-5.72958e-05 * math.pi / 180, rel=1e-15)


@pytest.mark.parametrize("subject", README_SUBJECTS)
def test_si_values_match_the_readme_facts(subject):
    test = load_nbdl(subject)
    # README: head rotation peaks 78 to 94 deg.
    assert 78.0 <= math.degrees(test.head_rot_y.max()) <= 94.0
    # README: integrating t1_ax_g gives a velocity change of about -17 m/s.
    delta_v = float(np.sum((test.t1_acc_x[1:] + test.t1_acc_x[:-1]) / 2 * np.diff(test.time_s)))
    assert delta_v == pytest.approx(-17.0, abs=1.0)
    # README: T1 acceleration passes 1 g at about 51 ms.
    first = int(np.flatnonzero(np.abs(test.t1_acc_x) >= 9.80665)[0])
    assert 0.048 <= test.time_s[first] <= 0.055
    # README: the head moves forward and down, head_z goes negative.
    assert test.head_disp_z.min() < -0.1


def test_file_units_round_trip():
    raw = raw_nbdl("1636")
    test = load_nbdl("1636")
    columns = test.file_columns()
    assert list(columns) == list(NBDL_COLUMNS)
    for name, values in columns.items():
        np.testing.assert_allclose(values, raw[name], rtol=1e-14, atol=1e-300)
    # A simulated response in SI goes back to the file's units: 2 rad -> deg, 9.80665 m/s² -> g.
    assert test.to_file_units("head_rot_y", [2.0])[0] == pytest.approx(2.0 * 180 / math.pi)
    assert test.to_file_units("head_acc_x", np.array([9.80665]))[0] == pytest.approx(1.0)
    assert test.to_file_units("time_s", [0.25])[0] == pytest.approx(250.0)
    assert {c.name: c.file_unit for c in NBDL_CHANNELS}["head_disp_x"] == "mm"
    assert STANDARD_GRAVITY == 9.80665  # standard gravity, the g of the brief and of ISO 80000-3


def test_nbdl_test_is_frozen_and_read_only():
    test = load_nbdl("1637")
    with pytest.raises(AttributeError):
        test.subject = "x"  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        test.head_rot_y[0] = 1.0
    assert "1637" in repr(test)


def test_load_by_path_equals_bundled(tmp_path):
    path = write(tmp_path, "subject-1635.csv", raw_nbdl_text())
    bundled = load_nbdl("1635")
    for arg in (path, str(path)):
        test = load_nbdl(arg)
        assert test.subject == "1635"
        assert test.source == str(path)
        np.testing.assert_array_equal(test.head_rot_y, bundled.head_rot_y)
    assert load_nbdl(1635).subject == "1635"
    other = write(tmp_path, "volunteer_a.csv", raw_nbdl_text())
    assert load_nbdl(other).subject == "volunteer_a"


def test_columns_in_another_order_are_accepted(tmp_path):
    rows = list(csv.reader(io.StringIO(raw_nbdl_text())))
    order = list(reversed(range(len(rows[0]))))
    text = "\n".join(",".join(row[k] for k in order) for row in rows) + "\n"
    test = load_nbdl(write(tmp_path, "subject-9.csv", text))
    np.testing.assert_array_equal(test.t1_acc_z, load_nbdl("1635").t1_acc_z)


def test_discovery_does_not_assume_four_subjects(tmp_path, monkeypatch):
    for subject in ("1635", "1700", "99"):
        write(tmp_path, f"subject-{subject}.csv", raw_nbdl_text())
    write(tmp_path, "README.md", "not a subject")
    monkeypatch.setattr(nbdl_data, "_nbdl_dir", lambda: tmp_path)
    assert bundled_nbdl_subjects() == ["99", "1635", "1700"]
    assert load_nbdl("1700").subject == "1700"
    corridor = nbdl_corridor(bundled_nbdl_subjects(), "head_rot_y")
    assert corridor.subjects == ("99", "1635", "1700")


# ------------------------------------------------------------------------------ NBDL errors


def test_unknown_subject_lists_the_bundled_ones():
    with pytest.raises(NotFoundError) as info:
        load_nbdl("9999")
    assert str(info.value) == (
        "no bundled NBDL subject named '9999'; available: "
        + ", ".join(sorted(bundled_nbdl_subjects()))
    )


def test_missing_file(tmp_path):
    path = tmp_path / "nope.csv"
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value) == f"{path}: found 'no such file'; allowed: an existing CSV file"


def test_missing_column_names_file_and_column_and_lists_expected(tmp_path):
    def drop_head_az(lines):
        k = lines[0].split(",").index("head_az_g")
        return [",".join(c for i, c in enumerate(line.split(",")) if i != k) for line in lines]

    path = write(tmp_path, "subject-1.csv", edit_nbdl(drop_head_az))
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    error = info.value
    assert (error.source, error.key, error.value) == (str(path), "head_az_g", "missing")
    assert str(error) == (
        f"{path}: head_az_g: found 'missing'; allowed: the columns time_ms, t1_ax_g, t1_az_g, "
        "t1_x_mm, t1_z_mm, t1_roty_deg, head_ax_g, head_az_g, head_x_mm, head_z_mm, "
        "head_roty_deg, head_alphay_rad_s2"
    )


def test_unknown_and_repeated_columns(tmp_path):
    path = write(
        tmp_path, "a.csv", edit_nbdl(lambda ls: [ls[0].replace("head_ax_g", "head_ax")] + ls[1:])
    )
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value).startswith(
        f"{path}: head_ax: found 'an unknown column'; allowed: only the columns time_ms, "
    )
    path = write(
        tmp_path, "b.csv", edit_nbdl(lambda ls: [ls[0].replace("head_ax_g", "head_az_g")] + ls[1:])
    )
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value).startswith(f"{path}: head_az_g: found 'a repeated column'; allowed: ")


def _swap_lines_10_11(lines):  # times 4.0 and 4.5 ms: line 11 then holds 4.0 after 4.5
    lines[9], lines[10] = lines[10], lines[9]
    return lines


def _jitter_line_12(lines):  # line 12 holds t = 5.0 ms; make it 5.2 ms
    assert lines[11].startswith("5,")
    lines[11] = "5.2" + lines[11][1:]
    return lines


@pytest.mark.parametrize("edit, message", [
    (_swap_lines_10_11, "time_ms, line 11: found 4.0; allowed: strictly increasing times "
     "(time_ms, line 10: 4.5 ms)"),
    (_jitter_line_12, "time_ms, line 12: found 5.2; allowed: uniform time steps of 0.5 ms "
     "(±0.1%); the step from time_ms, line 11 is 0.7 ms: resample the record first"),
])
def test_unsorted_or_uneven_time(tmp_path, edit, message):
    path = write(tmp_path, "subject-1.csv", edit_nbdl(edit))
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value) == f"{path}: {message}"


@pytest.mark.parametrize("cell", ["abc", "", "nan", "inf"])
def test_non_numeric_cell(tmp_path, cell):
    # Line 5, column head_ax_g (7th column).
    def spoil(lines):
        cells = lines[4].split(",")
        cells[6] = cell
        lines[4] = ",".join(cells)
        return lines

    path = write(tmp_path, "subject-1.csv", edit_nbdl(spoil))
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value) == f"{path}: head_ax_g, line 5: found {cell!r}; allowed: a finite number"


def test_wrong_field_count_and_too_few_rows(tmp_path):
    path = write(tmp_path, "a.csv", edit_nbdl(lambda ls: ls[:3] + [ls[3] + ",1"] + ls[4:]))
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value) == f"{path}: line 4: found '13 fields'; allowed: 12 fields, one a column"
    path = write(tmp_path, "b.csv", edit_nbdl(lambda ls: ls[:2]))
    with pytest.raises(InputError) as info:
        load_nbdl(path)
    assert str(info.value) == f"{path}: rows: found 1; allowed: at least 2 data rows"


# ---------------------------------------------------------------------------- NBDL corridor


def test_corridor_of_the_bundled_subjects():
    tests = [load_nbdl(s) for s in README_SUBJECTS]
    corridor = nbdl_corridor(README_SUBJECTS, "head_rot_y")
    stack = np.stack([np.radians(raw_nbdl(s)["head_roty_deg"]) for s in README_SUBJECTS])
    assert corridor.subjects == README_SUBJECTS
    assert corridor.si_unit == "rad"
    np.testing.assert_allclose(corridor.time_s, tests[0].time_s)
    np.testing.assert_allclose(corridor.mean, stack.mean(axis=0), rtol=1e-14, atol=1e-18)
    np.testing.assert_allclose(corridor.sd, stack.std(axis=0, ddof=1), rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(corridor.minimum, stack.min(axis=0))
    np.testing.assert_array_equal(corridor.maximum, stack.max(axis=0))
    assert np.all(corridor.minimum <= corridor.mean) and np.all(corridor.mean <= corridor.maximum)
    # Tests as objects give the same corridor.
    again = nbdl_corridor(tests, "head_rot_y")
    np.testing.assert_array_equal(again.mean, corridor.mean)


def test_corridor_on_different_time_bases(tmp_path):
    # Subject 1636 sampled every 1 ms and cut at 200 ms: the common base runs 0 to 200 ms in
    # steps of 0.5 ms (the finest), and 1636 is interpolated linearly onto it.
    lines = raw_nbdl_text("1636").splitlines()
    coarse = [lines[0]] + lines[1:402:2]
    path = write(tmp_path, "subject-1636.csv", "\n".join(coarse) + "\n")
    corridor = nbdl_corridor(["1635", path], "head_acc_x")
    assert corridor.time_s[0] == 0.0
    assert corridor.time_s[-1] == pytest.approx(0.2)
    assert corridor.time_s.size == 401
    a = load_nbdl("1635").head_acc_x[:401]
    fine = load_nbdl("1636").head_acc_x[:401]
    b = np.interp(corridor.time_s, corridor.time_s[::2], fine[::2])
    np.testing.assert_allclose(corridor.mean, (a + b) / 2, rtol=1e-12, atol=1e-12)


def test_corridor_errors():
    with pytest.raises(InputError) as info:
        nbdl_corridor(["1635"], "head_rot_y")
    assert str(info.value) == "subjects: found 1; allowed: at least two tests"
    with pytest.raises(InputError) as info:
        nbdl_corridor(["1635", "1635"], "head_rot_y")
    assert str(info.value) == "subjects: found '1635'; allowed: each subject once"
    with pytest.raises(NotFoundError) as info:
        nbdl_corridor(README_SUBJECTS, "head_roty_deg")
    assert str(info.value).startswith("no NBDL channel named 'head_roty_deg'; available: ")
    assert "head_rot_y" in info.value.available


def test_unknown_channel_on_a_test():
    test = load_nbdl("1635")
    with pytest.raises(NotFoundError):
        test.channel("neck_force")
    assert isinstance(test, NbdlTest)


# ---------------------------------------------------------------------------------- Panjabi


def raw_panjabi(plane: str) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per-level (M [N·m], R [deg]) of a bundled Panjabi file, read with the csv module."""
    text = PANJABI_DIR.joinpath(f"{plane}.csv").read_text(encoding="utf-8")
    rows = list(csv.reader(io.StringIO(text), delimiter=";"))
    out = {}
    for c in range(0, len(rows[0]), 2):
        pairs = [(float(r[c]), float(r[c + 1])) for r in rows[2:] if len(r) > c and r[c]]
        out[rows[0][c]] = (np.array([m for m, _ in pairs]), np.array([r for _, r in pairs]))
    return out


@pytest.mark.parametrize("plane", PANJABI_PLANES)
def test_load_panjabi_converts_every_level(plane):
    raw = raw_panjabi(plane)
    curves = load_panjabi(plane)
    assert curves.plane == plane
    assert list(curves.levels) == list(PANJABI_LEVELS) == list(raw)
    for name, level in curves.levels.items():
        moment, rotation_deg = raw[name]
        assert level.level == name
        assert level.joint == PANJABI_LEVEL_JOINTS[name]
        np.testing.assert_array_equal(level.moment_nm, moment)
        np.testing.assert_allclose(level.rotation_rad, rotation_deg * math.pi / 180, rtol=1e-15)
        # README: rows run from +1 N·m down to -1 N·m.
        assert level.moment_nm[0] == pytest.approx(1.0, abs=0.05)
        assert level.moment_nm[-1] == pytest.approx(-1.0, abs=0.05)
        # The neutral-zone ends are the two rows nearest M = 0 (README).
        nearest = sorted(np.argsort(np.abs(moment), kind="stable")[:2])
        assert sorted(level.neutral_zone_rows) == nearest
        lower, upper = level.neutral_zone_rad
        assert lower < upper
        assert lower == level.rotation_rad[level.neutral_zone_rows[0]]
        assert upper == level.rotation_rad[level.neutral_zone_rows[1]]


def test_panjabi_values_quoted_from_the_files():
    # flexion-extension.csv, C0C1: lines 6 and 7 hold M = -0.005746363, R = 3.157176307 and
    # M = -0.003950198, R = -13.97736219: the neutral zone runs -13.977 to +3.157 deg.
    c0c1 = load_panjabi("flexion-extension").levels["C0C1"]
    assert c0c1.neutral_zone_rad == pytest.approx(
        (math.radians(-13.97736219), math.radians(3.157176307)), rel=1e-15
    )
    assert c0c1.rotation_rad[0] == pytest.approx(math.radians(6.862915512), rel=1e-15)
    # axial_rotation.csv, C1C2 has 9 rows (the only ragged column); three lie within
    # 0.004 N·m of zero (lines 6-8: R = 15.22682446, 0.237348265, -23.6699628 deg); the
    # neutral zone is the outer two, which are also the two nearest M = 0 (|M| = 0.001677852).
    c1c2 = load_panjabi("axial_rotation").levels["C1C2"]
    assert c1c2.moment_nm.size == 9
    assert c1c2.neutral_zone_rows == (5, 3)
    assert c1c2.neutral_zone_rad == pytest.approx(
        (math.radians(-23.6699628), math.radians(15.22682446)), rel=1e-15
    )
    assert all(
        lv.moment_nm.size == 8
        for k, lv in load_panjabi("axial_rotation").levels.items()
        if k != "C1C2"
    )


def test_panjabi_planes_map_to_components_and_joints():
    assert dict(PANJABI_PLANE_COMPONENTS) == {
        "flexion-extension": "ry",
        "lateral_bending": "rx",
        "axial_rotation": "rz",
    }
    # Level CiCj (C0 the head) is our joint between the vertebrae: c1_head, then c2_c1 ...
    assert dict(PANJABI_LEVEL_JOINTS) == {"C0C1": "c1_head", **{
        f"C{i}C{i + 1}": f"c{i + 1}_c{i}" for i in range(1, 7)}}
    flexion = load_panjabi("flexion-extension")
    assert (flexion.component, flexion.sign_known) == ("ry", True)
    assert flexion.joint("c2_c1") is flexion.levels["C1C2"]
    for plane, component in (("lateral_bending", "rx"), ("axial_rotation", "rz")):
        curves = load_panjabi(plane)
        assert (curves.component, curves.sign_known) == (component, False)
    # Flexion is positive: at +1 N·m (flexion) every level rotates positively.
    assert all(lv.rotation_rad[0] > 0 for lv in flexion.levels.values())


def test_panjabi_errors(tmp_path):
    with pytest.raises(NotFoundError) as info:
        load_panjabi("flexion")
    assert str(info.value) == (
        "no Panjabi plane named 'flexion'; available: axial_rotation, flexion-extension, "
        "lateral_bending"
    )
    with pytest.raises(NotFoundError) as info:
        load_panjabi("flexion-extension").joint("t1_c7")
    assert str(info.value).startswith("no joint measured in flexion-extension named 't1_c7'")

    text = PANJABI_DIR.joinpath("lateral_bending.csv").read_text(encoding="utf-8")
    lines = text.splitlines()

    def load(edited: list[str]):
        path = write(tmp_path, "plane.csv", "\n".join(edited) + "\n")
        with pytest.raises(InputError) as info:
            load_panjabi("lateral_bending", path=path)
        return str(info.value).removeprefix(f"{path}: ")

    assert load([lines[0].replace("C3C4", "C3C5", 1)] + lines[1:]) == (
        "column 7: found 'C3C5'; allowed: a level: C0C1, C1C2, C2C3, C3C4, C4C5, C5C6, C6C7"
    )
    assert load([lines[0], lines[1].replace("M;R", "R;M", 1)] + lines[2:]) == (
        "C0C1, line 2: found 'R;M'; allowed: M;R (moment [N·m], then rotation [deg])"
    )
    spoiled = lines[4].split(";")
    spoiled[3] = "2,64"
    assert load(lines[:4] + [";".join(spoiled)] + lines[5:]) == (
        "C1C2 R, line 5: found '2,64'; allowed: a finite number"
    )
    gap = lines[5].split(";")
    gap[0] = gap[1] = ""
    assert load(lines[:5] + [";".join(gap)] + lines[6:]) == (
        "C0C1, line 6: found 'an empty row'; allowed: no gap inside a curve"
    )
    half = lines[3].split(";")
    half[5] = ""
    assert load(lines[:3] + [";".join(half)] + lines[4:]) == (
        "C2C3 R, line 4: found ''; allowed: a moment and a rotation on every row of a curve"
    )
    # The rows near zero moment removed: no neutral zone left (lines 6 and 7).
    assert load(lines[:5] + lines[7:]) == (
        "C0C1: found '0 rows with |M| <= 0.05 N·m'; allowed: two or more rows near zero "
        "moment (the ends of the neutral zone)"
    )
