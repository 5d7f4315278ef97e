"""Tests of pinneck.analysis.injury.tolerances: the TOML format, its validation, and the margins."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pinneck.analysis.injury import joint_load_margins, load_tolerances, parse_tolerances
from pinneck.exceptions import InputError

T = np.linspace(0.0, 0.1, 1001)


def test_default_table_has_cited_upper_neck_limits() -> None:
    table = load_tolerances()
    by_key = {(e.joint, e.component): e for e in table.entries}
    fz = by_key[("c1_head", "force_z")]
    # 49 CFR 571.208 S6.6(b)-(c): peak tension 4170 N, peak compression 4000 N (50th male)
    assert (fz.positive, fz.negative) == (4170.0, 4000.0)
    assert "571.208" in fz.source
    my = by_key[("c1_head", "moment_y")]
    assert (my.positive, my.negative) == (190.0, 57.0)  # Mertz & Patrick 1971
    assert all(e.source for e in table.entries)
    assert table.source == "pinneck/data/tolerances/default.toml"


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "tol.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_custom_table_with_generic_and_named_limits(tmp_path: Path) -> None:
    path = write(tmp_path, """
version = 1
[torso_c7.force_x]
positive = 1000
source = "test"
[c1_head.moment_y]
flexion = 100.0
extension = 50.0
source = "  test 2  "
note = "a note"
""")
    a, b = load_tolerances(path).entries
    assert (a.joint, a.component, a.positive, a.negative) == ("torso_c7", "force_x", 1000.0, None)
    assert a.labels() == ("anterior", "posterior")
    assert (b.positive, b.negative, b.source, b.note) == (100.0, 50.0, "test 2", "a note")


@pytest.mark.parametrize(("text", "message"), [
    ("version = 2\n[c1_head.force_z]\ntension = 1.0\nsource = 's'",
     r"tol.toml: version: found 2; allowed: 1"),
    ("[c1_head.force_w]\npositive = 1.0\nsource = 's'",
     r"tol.toml: c1_head.force_w: found 'force_w'; allowed: a component: force_x, force_y"),
    ("[Head.force_z]\npositive = 1.0\nsource = 's'",
     r"tol.toml: Head: found 'Head'; allowed: a joint name <lower>_<upper>"),
    ("c1_head = 3", r"tol.toml: c1_head: found 3; allowed: a table of load components"),
    ("[c1_head.force_z]\ntension = -5.0\nsource = 's'",
     r"tol.toml: c1_head.force_z.tension: found -5.0; allowed: a positive number \[N\]"),
    ("[c1_head.moment_y]\nflexion = '190'\nsource = 's'",
     r"tol.toml: c1_head.moment_y.flexion: found '190'; allowed: a positive number \[N·m\]"),
    ("[c1_head.force_z]\ntension = true\nsource = 's'",
     r"tol.toml: c1_head.force_z.tension: found True; allowed: a positive number"),
    ("[c1_head.force_x]\ntension = 1.0\nsource = 's'",
     r"tol.toml: c1_head.force_x.tension: found 'tension'; allowed: one of anterior, negative, "
     r"note, positive, posterior, source"),
    ("[c1_head.force_z]\ntension = 1.0", r"tol.toml: c1_head.force_z.source: found None; "
     r"allowed: a non-empty citation string"),
    ("[c1_head.force_z]\ntension = 1.0\nsource = ' '", r"c1_head.force_z.source: found ' '"),
    ("[c1_head.force_z]\ntension = 1.0\npositive = 2.0\nsource = 's'",
     r"c1_head.force_z.positive: found 2.0; allowed: one limit per direction \(positive repeats "
     r"positive\)"),
    ("[c1_head.force_z]\nsource = 's'",
     r"c1_head.force_z: found \{'source': 's'\}; allowed: at least one of tension, compression"),
    ("[c1_head.force_z]\ntension = 1.0\nsource = 's'\nnote = 3",
     r"c1_head.force_z.note: found 3; allowed: a string"),
    ("", r"tol.toml: found 'no entries'; allowed: at least one \[joint.component\] table"),
    ("[c1_head.force_z\n", r"tol.toml: found .*; allowed: valid TOML"),
])
def test_bad_tables_name_file_key_value_and_allowed(tmp_path: Path, text: str,
                                                    message: str) -> None:
    with pytest.raises(InputError, match=message) as info:
        load_tolerances(write(tmp_path, text))
    assert info.value.source.endswith("tol.toml")


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"nope.toml: found 'No such file or directory'; "
                       r"allowed: a readable TOML tolerance file"):
        load_tolerances(tmp_path / "nope.toml")


def test_margins_by_hand() -> None:
    table = parse_tolerances({"c1_head": {"force_z": {"tension": 4000.0, "compression": 2000.0,
                                                      "source": "s"},
                                          "moment_y": {"extension": 50.0, "source": "m"}},
                              "torso_c7": {"force_x": {"positive": 100.0, "source": "x"}}})
    fz = 3000.0 * np.sin(2 * np.pi * 10 * T)  # +3000 N at 25 ms, -3000 N at 75 ms
    my = np.full(T.size, 10.0)  # never in extension
    rows = joint_load_margins(T, {"c1_head": {"force_z": fz, "moment_y": my}}, table)
    got = {(r.joint, r.component, r.direction): r for r in rows}
    tension = got[("c1_head", "force_z", "tension")]
    assert (tension.peak, tension.time_s, tension.margin) == pytest.approx((3000.0, 0.025, 0.75))
    compression = got[("c1_head", "force_z", "compression")]
    assert (compression.peak, compression.time_s) == pytest.approx((3000.0, 0.075))
    assert compression.margin == pytest.approx(1.5)  # exceeded: 3000 / 2000
    assert got[("c1_head", "moment_y", "extension")].peak == 0.0  # no negative moment at all
    assert ("c1_head", "moment_y", "flexion") not in got  # no flexion limit: not checked
    missing = got[("torso_c7", "force_x", "anterior")]
    assert missing.status == "not computed: missing channel torso_c7.force.x"
    assert missing.peak is None and missing.margin is None
    assert tension.unit == "N" and got[("c1_head", "moment_y", "extension")].unit == "N·m"


def test_margins_bad_signal() -> None:
    table = parse_tolerances({"c1_head": {"force_z": {"tension": 1.0, "source": "s"}}})
    with pytest.raises(InputError, match=r"loads\['c1_head'\]\['force_z'\]: found 'array of "
                       r"shape \(3,\)'"):
        joint_load_margins(T, {"c1_head": {"force_z": np.zeros(3)}}, table)
