"""Scenario files and the ``pinneck run`` command."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

import pinneck
import pinneck.analysis.validation
from pinneck.apps.cli import main
from pinneck.exceptions import InputError
from pinneck.physics.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
DEFAULT = EXAMPLES / "nbdl_15g_frontal.toml"

SMALL = {
    "name": "small",
    "model": {"urdf": "head_neck", "lock": "plane"},
    "excitation": {"x": {"kind": "half_sine", "peak_g": -10.0, "duration": 0.05}},
    "integration": {"t_end": 0.04, "rtol": 1e-4, "atol": 1e-6, "method": "BDF",
                    "dt_out": 0.002},
}


def test_the_default_example_parses() -> None:
    sc = pinneck.load_scenario(DEFAULT)
    assert sc.model.name == "head_neck"
    assert sc.motion.rotation.description["kind"] == "table"
    # T1 is the driven point: 0.20 m above the torso's reference point (Table 11.1.3).
    assert sc.motion.driven_point == pytest.approx((0.0, 0.0, 0.2))
    st = sc.motion.state(0.1)
    assert np.all(np.isfinite(st.a))


@pytest.mark.parametrize("path, value, key, words", [
    (("excitation", "x", "kind"), "sine", "excitation.x.kind", "half_sine"),
    (("excitation", "x", "peak_g"), "big", "excitation.x.peak_g", "finite number"),
    (("excitation", "x", "duration"), -0.1, "excitation.x.duration", "positive"),
    (("excitation", "x", "width"), 0.1, "excitation.x.width", "keys"),
    (("integration", "method"), "Euler", "integration.method", "RK45"),
    (("integration", "tend"), 0.1, "integration.tend", "t_end"),
    (("model", "lock"), "sideways", "model.lock", "plane"),
    (("model", "urdf"), "missing/model.urdf", "model.urdf", "existing file"),
    (("simulation", "gravity"), "yes", "simulation.gravity", "true or false"),
    (("tissue", "unloading"), "sticky", "tissue.unloading", "elastic"),
    (("tissue", "muscles"), "off", "tissue.muscles", "true"),
    (("excitation", "rotation", "axis"), [0, 0], "excitation.rotation.axis", "3 numbers"),
    (("excitations",), {}, "excitations", "keys"),
])
def test_bad_values_name_file_key_value_and_what_is_allowed(path: tuple, value: object,
                                                             key: str, words: str) -> None:
    data = copy.deepcopy(SMALL)
    node = data
    for part in path[:-1]:
        node = node.setdefault(part, {})
    node[path[-1]] = value
    with pytest.raises(InputError) as info:
        scenario_from_dict(data, source="my.toml", base=EXAMPLES)
    err = info.value
    assert err.source == "my.toml"
    assert err.key == key
    assert words in str(err)
    # The value found: the bad value itself, or the unknown key's name.
    assert repr(value) in str(err) or repr(key.split(".")[-1]) in str(err)


def test_muscles_can_be_switched_off() -> None:
    """The default set has postural muscles; ``[tissue] muscles = false`` drops them only."""
    on = scenario_from_dict(SMALL, source="on.toml")
    off = scenario_from_dict({**SMALL, "tissue": {"muscles": False}}, source="off.toml")
    assert on.tissue.muscles is not None
    assert off.tissue.muscles is None
    assert off.tissue.joints == on.tissue.joints
    assert "muscles.moment.y" not in off.run().names
    assert np.abs(on.run()["muscles.moment.y"]).max() > 0.0


def test_missing_table_column_lists_the_columns(tmp_path: Path) -> None:
    csv = tmp_path / "pulse.csv"
    csv.write_text("t,acc\n0,0\n0.01,-5\n0.02,-10\n0.03,0\n")
    data = copy.deepcopy(SMALL)
    data["excitation"]["x"] = {"kind": "table", "file": "pulse.csv", "time_column": "t",
                               "column": "ax", "unit": "g"}
    with pytest.raises(InputError) as info:
        scenario_from_dict(data, source="s.toml", base=tmp_path)
    assert info.value.key == "excitation.x.column"
    assert "t, acc" in str(info.value)


def test_table_pulse_with_units(tmp_path: Path) -> None:
    csv = tmp_path / "pulse.csv"
    csv.write_text("time_ms,ax_g\n0,0\n10,-5\n20,-10\n30,-5\n40,0\n")
    data = copy.deepcopy(SMALL)
    data["excitation"]["x"] = {"kind": "table", "file": "pulse.csv", "time_column": "time_ms",
                               "time_unit": "ms", "column": "ax_g", "unit": "g"}
    sc = scenario_from_dict(data, source="s.toml", base=tmp_path)
    assert sc.motion.translation[0].acc(0.02) == pytest.approx(-10.0 * 9.80665)


def test_cli_run_writes_results(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    scenario = tmp_path / "small.toml"
    lines = ['name = "small"', "[model]", 'urdf = "head_neck"', 'lock = "plane"',
             "[excitation.x]", 'kind = "half_sine"', "peak_g = -10.0", "duration = 0.05",
             "[integration]", "t_end = 0.04", "rtol = 1e-4", "atol = 1e-6",
             'method = "BDF"', "dt_out = 0.002"]
    scenario.write_text("\n".join(lines) + "\n")
    assert tomllib.loads(scenario.read_text())["integration"]["t_end"] == 0.04
    out = tmp_path / "out"
    assert main(["run", str(scenario), "--out", str(out), "--quiet", "--no-replay",
                 "--no-plots"]) == 0
    result = pinneck.Result.load(out)
    assert result.time_s[-1] == pytest.approx(0.04)
    assert result.meta["scenario"]["name"] == "small"


def test_cli_reports_bad_input_without_traceback(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture) -> None:
    scenario = tmp_path / "bad.toml"
    scenario.write_text('[integration]\nmethod = "Euler"\n')
    assert main(["run", str(scenario), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "bad.toml: integration.method: found 'Euler'" in err
    assert "Traceback" not in err


def test_every_command_has_complete_help(capsys: pytest.CaptureFixture) -> None:
    from pinneck.apps.cli import COMMANDS, build_parser

    parser = build_parser()
    for name in COMMANDS:
        with pytest.raises(SystemExit) as info:
            parser.parse_args([name, "--help"])
        assert info.value.code == 0
        text = capsys.readouterr().out
        assert f"pinneck {name}" in text
        assert len(text) > 200  # a description, not just a usage line


def test_table_excitation_filter(tmp_path) -> None:
    """cfc = 10 on a table low-pass filters it with the SAE J211/1 phaseless filter
    (signals.cfc_filter, the function pinneck nbdl's T1 drive uses); a bad class is named."""
    from pinneck.analysis.signals import cfc_filter

    table = {"kind": "table", "file": "pinneck:nbdl/subject-1635.csv", "time_column": "time_ms",
             "time_unit": "ms", "column": "t1_az_g", "unit": "g"}
    raw = scenario_from_dict({**SMALL, "excitation": {"z": table}})
    filtered = scenario_from_dict({**SMALL, "excitation": {"z": {**table, "cfc": 10}}})
    test = pinneck.analysis.validation.load_nbdl("1635")
    t = np.asarray(test.time_s)
    expected = cfc_filter(t, np.asarray(test.t1_acc_z), 10.0)
    at = t[10:-10:7]
    got = np.array([filtered.motion.translation[2].acc(float(x)) for x in at])
    np.testing.assert_allclose(got, expected[10:-10:7], rtol=1e-9, atol=1e-9)
    peak_raw = max(abs(raw.motion.translation[2].acc(float(x))) for x in t[1:-1])
    assert peak_raw / 9.80665 > 100.0 > float(np.abs(got).max()) / 9.80665  # the 108 g spike
    assert filtered.motion.describe()["translation"]["z"]["cfc_hz"] == 10.0
    for bad, allowed in ((-1, "a positive filter class"), ("ten", "a finite number"),
                         (True, "a finite number")):
        with pytest.raises(InputError, match=rf"excitation.z.cfc: found .*; allowed: {allowed}"):
            scenario_from_dict({**SMALL, "excitation": {"z": {**table, "cfc": bad}}})
