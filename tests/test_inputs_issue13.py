"""Each bad input of issue 13 gets one clean error naming file, key or line, found and allowed.

The cases are the ones the issue lists (a foreign traceback, a hang or a silent absurd result
before); the bounds they hit are in pinneck.checks.limits (docs/inputs.md).
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np
import pytest

import pinneck
from pinneck.analysis.validation import load_nbdl
from pinneck.apps.cli import main
from pinneck.exceptions import InputError, ModelError
from pinneck.physics.simulate import IntegrationOptions

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fuzzgen  # noqa: E402

DATA = Path(pinneck.__file__).resolve().parent / "data"
URDF = (DATA / "urdf" / "head_neck.urdf").read_text()


def _scenario(tmp: Path, **sections: dict) -> Path:
    data = fuzzgen.base_scenario()
    for name, table in sections.items():
        data[name] = {**data.get(name, {}), **table}
    path = tmp / "scen.toml"
    path.write_text(fuzzgen.to_toml(data))
    return path


def _error(path: Path) -> InputError:
    with pytest.raises(InputError) as info:
        pinneck.load_scenario(path).run()
    return info.value


def test_binary_toml_names_file_and_line(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    path = tmp_path / "scen.toml"
    path.write_bytes(b'name = "x"\n\xff\xfe\x00garbage\n')
    err = _error(path)
    assert err.source == str(path) and err.line == 2
    assert "UTF-8" in str(err)
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    out = capsys.readouterr().err
    assert out.count("\n") == 1 and "Traceback" not in out and "scen.toml: line 2" in out


@pytest.mark.parametrize("key, value, limit", [
    ("t_end", 1e6, "max_t_end"),        # was: MemoryError 7.45 GiB, or minutes of running
    ("dt_out", 1e-12, "max_samples"),   # was: MemoryError 447 GiB
    ("max_step", 1e-9, "max_steps"),    # was: a hang
])
def test_run_size_is_bounded_with_the_limit_named(tmp_path: Path, key: str, value: float,
                                                   limit: str) -> None:
    err = _error(_scenario(tmp_path, integration={key: value}))
    assert err.source.endswith("scen.toml") and err.key == f"integration.{key}"
    assert limit in str(err) and f"[integration] {limit} = " in str(err)


@pytest.mark.parametrize("key, value", [("atol", 1e3), ("rtol", 1e300), ("rtol", 0.5)])
def test_loose_tolerances_are_refused(tmp_path: Path, key: str, value: float) -> None:
    """atol = 1e3 and rtol = 1e300 ran and gave 1.2e6 rad/s² (a silent absurd result)."""
    err = _error(_scenario(tmp_path, integration={key: value}))
    assert err.key == f"integration.{key}" and "docs/inputs.md" in str(err)


def test_budget_stops_a_run_with_the_limit_named(head_neck: pinneck.NeckModel,
                                                  tissue: pinneck.TissueSet) -> None:
    from pinneck.exceptions import BudgetError

    motion = pinneck.TorsoMotion((pinneck.HalfSine(-150.0, 0.1), pinneck.ZeroProfile(),
                                  pinneck.ZeroProfile()))
    with pytest.raises(BudgetError) as info:
        pinneck.simulate(head_neck, tissue, motion,
                         options=IntegrationOptions(t_end=0.05, max_steps=10))
    assert info.value.limit == "max_steps" and 0.0 < info.value.time < 0.05
    assert "max_steps = 10" in str(info.value) and "IntegrationOptions(max_steps=" in str(
        info.value)


@pytest.mark.parametrize("urdf", [5, "x" * 300 + ".urdf"])
def test_bad_model_names_name_the_scenario_key(tmp_path: Path, urdf: object) -> None:
    """A non-string model.urdf (TypeError from pathlib) or a 300-character name (OSError)."""
    err = _error(_scenario(tmp_path, model={"urdf": urdf}))
    assert err.source.endswith("scen.toml") and err.key == "model.urdf"


def test_unknown_bundled_names_name_the_scenario_key(tmp_path: Path) -> None:
    err = _error(_scenario(tmp_path, model={"urdf": "head_nek"}))
    assert err.key == "model.urdf" and "head_neck_jaw" in str(err)
    err = _error(_scenario(tmp_path, tissue={"file": "nbdl_calibrate"}))
    assert err.key == "tissue.file" and "nbdl_calibrated" in str(err)


def _urdf_with(tmp: Path, old: str, new: str, after: str = "") -> Path:
    i = URDF.index(after) if after else 0
    j = URDF.index(old, i)
    (tmp / "model.urdf").write_text(URDF[:j] + new + URDF[j + len(old):])
    return _scenario(tmp, model={"urdf": "model.urdf"})


@pytest.mark.parametrize("old, new, after, words", [
    ('<origin xyz="0 0 0.2"', '<origin xyz="0 nan 0.2"', "", "3 finite numbers"),
    ('<origin xyz="0 0 0.2"', '<origin xyz="0 0 1e9"', "", "at most 1 m"),
    ('<mass value="4.38"/>', '<mass value="4.38e6"/>', "", "0.001 to 150 kg"),
])
def test_urdf_values_name_file_line_and_link(tmp_path: Path, old: str, new: str, after: str,
                                              words: str) -> None:
    """NaN origin (solve_ivp's "array must not contain infs or NaNs"), a 1e9 m origin and a
    1e6 kg head (hangs, or 48 s before a divergence error)."""
    err = _error(_urdf_with(tmp_path, old, new, after))
    assert isinstance(err, ModelError)
    assert err.source.endswith("model.urdf") and err.line is not None and err.link
    line = (tmp_path / "model.urdf").read_text().splitlines()[err.line - 1]
    assert new.split()[-1].strip('/>"') in line
    assert words in str(err)


@pytest.mark.parametrize("helmet, key", [
    ({"mass": 1.2, "com_offset": [1e300, 0.0, 0.0]}, "model.helmet.com_offset"),
    ({"mass": 1.2, "com_offset": [1e6, 0.0, 0.0]}, "model.helmet.com_offset"),
    ({"mass": 1.2, "inertia": [0.01, 0.01, 0.05]}, "model.helmet.inertia"),
    ({"mass": 1.2, "inertia": ["a", "b", "c"]}, "model.helmet.inertia"),
])
def test_helmet_errors_name_the_scenario_and_key(tmp_path: Path, helmet: dict,
                                                 key: str) -> None:
    err = _error(_scenario(tmp_path, model={"helmet": helmet}))
    assert err.source.endswith("scen.toml") and err.key == key


def test_pulse_peak_beyond_200_g_is_refused(tmp_path: Path) -> None:
    data = fuzzgen.base_scenario()
    data["excitation"]["x"]["peak_g"] = 1e300
    path = tmp_path / "scen.toml"
    path.write_text(fuzzgen.to_toml(data))
    err = _error(path)
    assert err.key == "excitation.x.peak" and "200 g" in str(err)
    with pytest.raises(InputError, match="200 g"):
        pinneck.HalfSine(1e300, 0.1)


def test_scalar_provenance_names_the_tissue_file(tmp_path: Path) -> None:
    text = (DATA / "tissue" / "nbdl_calibrated.toml").read_text()
    start = text.index("\n[provenance]")
    end = text.index("\n[muscles]")
    (tmp_path / "t.toml").write_text('provenance = "fit"\n' + text[:start] + text[end:])
    err = _error(_scenario(tmp_path, tissue={"file": "t.toml"}))
    assert err.source.endswith("t.toml") and err.key == "provenance"


def test_empty_scenario_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "scen.toml"
    path.write_text("# nothing\n")
    err = _error(path)
    assert err.key == "excitation" and "empty" in str(err)


def _nbdl(tmp: Path, edit: object) -> Path:
    lines = (DATA / "nbdl" / "subject-1635.csv").read_text().splitlines()[:121]
    rows = [line.split(",") for line in lines[1:]]
    edit(rows)  # type: ignore[operator]
    path = tmp / "subject-9999.csv"
    path.write_text("\n".join([lines[0]] + [",".join(r) for r in rows]) + "\n")
    return path


def test_nbdl_late_start_and_seconds_under_time_ms(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture) -> None:
    def late(rows: list) -> None:
        for r in rows:
            r[0] = f"{float(r[0]) + 50:g}"

    def seconds(rows: list) -> None:
        for r in rows:
            r[0] = f"{float(r[0]) * 1e-3:.12g}"

    for edit, line, words in ((late, 2, "first time of 0 ms"), (seconds, 3, "in s, not ms")):
        path = _nbdl(tmp_path, edit)
        with pytest.raises(InputError) as info:
            load_nbdl(path)
        err = info.value
        assert err.source == str(path) and err.key == "time_ms" and err.line == line
        assert words in str(err)
        out = tmp_path / "out"
        assert main(["nbdl", str(path), "--out", str(out), "-q"]) == 2
        assert not out.exists()  # nothing written: channels.csv used to be written first
        assert "subject-9999.csv" in capsys.readouterr().err


def test_table_errors_count_file_lines(tmp_path: Path) -> None:
    """Table time errors counted rows from 0 ("row 489" for line 490)."""
    lines = (DATA / "pulses" / "fig_11_1_7.csv").read_text().splitlines()
    lines[9], lines[10] = lines[10], lines[9]  # file lines 10 and 11 swapped
    (tmp_path / "pulse.csv").write_text("\n".join(lines) + "\n")
    x = {"kind": "table", "file": "pulse.csv", "time_column": "time_ms", "time_unit": "ms",
         "column": "acc_x_m_s2", "unit": "m/s2"}
    data = fuzzgen.base_scenario()
    data["excitation"]["x"] = x
    path = tmp_path / "scen.toml"
    path.write_text(fuzzgen.to_toml(data))
    err = _error(path)
    assert err.source.endswith("pulse.csv") and err.key == "time_ms" and err.line == 11
    (tmp_path / "pulse.csv").write_text("time_ms,acc_x_m_s2\n0,1\n1,2,3,4\n2,3\n3,4\n")
    err = _error(path)
    assert err.source.endswith("pulse.csv") and "\n" not in str(err)


def test_results_folder_is_checked_before_the_run(tmp_path: Path) -> None:
    scen = _scenario(tmp_path)
    (tmp_path / "afile").write_text("x")
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    for out in (tmp_path / "afile", tmp_path / "afile" / "sub", other):
        assert main(["run", str(scen), "--out", str(out), "-q"]) == 2
    assert (other / "notes.txt").read_text() == "keep me"


def test_results_are_replaced_whole(tmp_path: Path) -> None:
    scen = _scenario(tmp_path)
    out = tmp_path / "out"
    for _ in range(2):
        assert main(["run", str(scen), "--out", str(out), "-q", "--no-plots",
                     "--no-replay"]) == 0
    assert (out / "channels.csv").is_file() and (out / "meta.json").is_file()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.")]


def test_simulate_argument_types_are_named(head_neck: pinneck.NeckModel,
                                           tissue: pinneck.TissueSet) -> None:
    motion = pinneck.TorsoMotion()
    for kwargs, key in ((dict(neck="head_neck"), "neck"), (dict(tissue=None), "tissue"),
                        (dict(motion=np.zeros(3)), "motion"), (dict(options={}), "options")):
        args = {"neck": head_neck, "tissue": tissue, "motion": motion, "options": None}
        args.update(copy.copy(kwargs))
        with pytest.raises(InputError) as info:
            pinneck.simulate(args.pop("neck"), args.pop("tissue"), args.pop("motion"), **args)
        assert info.value.source == "simulate" and info.value.key == key
