"""Cases of the file kinds: scenario, integration, helmet, tissue, table, NBDL, URDF."""

from __future__ import annotations

import io
import random
import re
from collections.abc import Callable
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fuzzgen.mutate import (
    DATA,
    _csv_rows,
    _csv_text,
    _read_toml,
    base_scenario,
    mutate_bytes,
    mutate_dict,
    mutate_table,
    to_toml,
)

# ------------------------------------------------------------------ cases

@dataclass
class Case:
    """One malformed input: ``run(tmp)`` does the work; ``names`` must appear in an error."""

    kind: str
    label: str
    run: Callable[[Path], Any]
    names: tuple[str, ...] = ()
    out: str | None = None  # results folder a CLI case writes (must not exist after an error)


def _api_scenario(path: Path) -> Any:
    from pinneck.physics.scenario import load_scenario

    return load_scenario(path).run()


def _cli(argv: list[str]) -> Any:
    from pinneck.apps.cli import main

    err = io.StringIO()
    try:
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            code = main(argv)
    except SystemExit as exc:  # argparse
        code = exc.code if isinstance(exc.code, int) else 2
    return ("cli", int(code or 0), err.getvalue())


def _scenario_runner(use_cli: bool, out: Path) -> Callable[[Path], Any]:
    def run(path: Path) -> Any:
        if use_cli:
            return _cli(["run", str(path), "--out", str(out), "--no-plots", "--no-replay",
                         "-q"])
        return _api_scenario(path)
    return run


def _write_and_run(files: dict[str, bytes | str], main: str, use_cli: bool
                   ) -> Callable[[Path], Any]:
    def run(tmp: Path) -> Any:
        for name, content in files.items():
            p = tmp / name
            if isinstance(content, str):
                p.write_text(content)
            else:
                p.write_bytes(content)
        return _scenario_runner(use_cli, tmp / "out")(tmp / main)
    return run


def _case(kind: str, what: str, files: dict[str, bytes | str], blamed: str, cli: bool
          ) -> Case:
    """A case that writes ``files``, runs their scenario.toml and blames the file ``blamed``."""
    return Case(kind, what, _write_and_run(files, "scenario.toml", cli), (blamed,),
                "out" if cli else None)


def _beside_scenario(section: str, key: str, name: str, content: bytes | str
                     ) -> dict[str, bytes | str]:
    """The files of a scenario whose ``[section] key`` names the file ``name`` beside it."""
    scen = base_scenario()
    scen[section][key] = name
    return {name: content, "scenario.toml": to_toml(scen)}


def scenario_cases(rng: random.Random, n: int) -> list[Case]:
    cases = []
    for _ in range(n):
        cli = rng.random() < 0.5
        if rng.random() < 0.2:
            raw, what = mutate_bytes(rng, to_toml(base_scenario()).encode())
            files: dict[str, bytes | str] = {"scenario.toml": raw}
        else:
            data, what = mutate_dict(rng, base_scenario(), protect=(("name",),))
            files = {"scenario.toml": to_toml(data)}
        cases.append(_case("scenario", what, files, "scenario.toml", cli))
    return cases


def integration_cases(rng: random.Random, n: int) -> list[Case]:
    cases = []
    keys = ("t_end", "rtol", "atol", "dt_out", "max_step", "translation_limit",
            "rotation_limit", "method")
    pool: dict[str, tuple] = {
        "t_end": (1e6, 1e3, 100.0, 1e-9, 0.0, -1.0, float("inf"), float("nan"), "0.1", 30.0),
        "rtol": (1e300, 1.0, 10.0, 1e-20, 0.0, -1e-6, float("nan"), 0.5, 0.99),
        "atol": (1e3, 1e300, 1.0, 0.1, 1e-30, 0.0, -1.0, float("inf")),
        "dt_out": (1e-12, 1e-9, 1e-7, 0.0, 1.0, -1e-3, float("nan"), 0.5),
        "max_step": (1e-9, 1e-12, 1e-7, 0.0, -1.0, 1e300, float("nan"), 1e-5),
        "translation_limit": (1e-12, 1e300, 0.0, -1.0, 100.0),
        "rotation_limit": (1e-12, 1e300, 0.0, -1.0, 100.0),
        "method": ("bdf", "Euler", "", 5, "CVODE", "LSODA", "RK23"),
    }
    for _ in range(n):
        cli = rng.random() < 0.5
        data = base_scenario()
        k = rng.choice(keys)
        v = rng.choice(pool[k])
        data["integration"][k] = v
        if rng.random() < 0.3:  # a second one
            k2 = rng.choice(keys)
            data["integration"][k2] = rng.choice(pool[k2])
        cases.append(_case("integration", f"integration {data['integration']}"[:140],
                           {"scenario.toml": to_toml(data)}, "scenario.toml", cli))
    return cases


def helmet_cases(rng: random.Random, n: int) -> list[Case]:
    cases = []
    base = {"mass": 1.2, "radius": 0.125, "com_offset": [0.012, 0.0, 0.09],
            "inertia": [0.012, 0.012, 0.012], "inner_radius": 0.1, "merge": False}
    for _ in range(n):
        cli = rng.random() < 0.5
        helmet = dict(base)
        if rng.random() < 0.5:
            helmet.pop("inertia")
        data = base_scenario()
        data["model"]["helmet"] = helmet
        data, what = mutate_dict(rng, data, protect=(("name",), ("excitation",),
                                                      ("integration",), ("tissue",),
                                                      ("simulation",), ("model", "urdf"),
                                                      ("model", "lock")))
        cases.append(_case("helmet", what, {"scenario.toml": to_toml(data)}, "scenario.toml",
                           cli))
    return cases


def tissue_cases(rng: random.Random, n: int) -> list[Case]:
    base_path = DATA / "tissue" / "nbdl_calibrated.toml"
    base = _read_toml(base_path)
    cases = []
    for _ in range(n):
        cli = rng.random() < 0.5
        if rng.random() < 0.15:
            raw, what = mutate_bytes(rng, base_path.read_bytes())
            tissue: bytes | str = raw
        else:
            data, what = mutate_dict(rng, base)
            tissue = to_toml(data)
        files = _beside_scenario("tissue", "file", "tissue.toml", tissue)
        cases.append(_case("tissue", what, files, "tissue.toml", cli))
    return cases


def table_cases(rng: random.Random, n: int) -> list[Case]:
    header, body = _csv_rows(DATA / "pulses" / "fig_11_1_7.csv")
    cases = []
    for _ in range(n):
        cli = rng.random() < 0.5
        if rng.random() < 0.12:
            raw, what = mutate_bytes(rng, _csv_text(header, body).encode())
            table: bytes | str = raw
        else:
            table, what = mutate_table(rng, header, body)
        scen = base_scenario(t_end=0.03)
        scen["excitation"]["x"] = {"kind": "table", "file": "pulse.csv",
                                   "time_column": "time_ms", "time_unit": "ms",
                                   "column": "acc_x_m_s2", "unit": "m/s2"}
        if rng.random() < 0.25:
            scen["excitation"]["rotation"] = {"kind": "table", "file": "pulse.csv",
                                              "time_column": "time_ms", "time_unit": "ms",
                                              "column": "acc_x_m_s2", "unit": "deg",
                                              "axis": [0.0, 1.0, 0.0]}
        files = {"pulse.csv": table, "scenario.toml": to_toml(scen)}
        cases.append(_case("table", what, files, "pulse.csv", cli))
    return cases


def nbdl_cases(rng: random.Random, n: int) -> list[Case]:
    header, body = _csv_rows(DATA / "nbdl" / "subject-1635.csv", rows=61)  # 0 to 30 ms
    cases = []
    for _ in range(n):
        if rng.random() < 0.12:
            raw, what = mutate_bytes(rng, _csv_text(header, body).encode())
            content: bytes | str = raw
        else:
            content, what = mutate_table(rng, header, body)

        def run(tmp: Path, content: bytes | str = content) -> Any:
            p = tmp / "subject-9999.csv"
            if isinstance(content, str):
                p.write_text(content)
            else:
                p.write_bytes(content)
            return _cli(["nbdl", str(p), "--out", str(tmp / "out"), "-q"])
        cases.append(Case("nbdl", what, run, ("subject-9999.csv",), "out"))
    return cases


_NUMBER_ATTR = re.compile(r'(xyz|value|ixx|iyy|izz|ixy|rpy)="([^"]*)"')


def urdf_cases(rng: random.Random, n: int) -> list[Case]:
    text = (DATA / "urdf" / "head_neck.urdf").read_text()
    matches = list(_NUMBER_ATTR.finditer(text))
    cases = []
    for _ in range(n):
        cli = rng.random() < 0.5
        how = rng.random()
        if how < 0.15:
            raw, what = mutate_bytes(rng, text.encode())
            urdf: bytes | str = raw
        elif how < 0.25:
            tags = ["<inertial>", "</robot>", "<mass ", 'type="prismatic"', "<axis ",
                    'name="head"']
            tag = rng.choice(tags)
            urdf = text.replace(tag, rng.choice(["", "<bogus>", tag + tag]), 1)
            what = f"edited {tag}"
        else:
            m = rng.choice(matches)
            parts = m.group(2).split()
            i = rng.randrange(len(parts))
            val = rng.choice(["nan", "inf", "1e9", "-1e6", "1e300", "0", "-1", "abc", "",
                              "1e6", "1e-12", f"{float(parts[i]) * 1e3:g}"])
            parts[i] = val
            urdf = text[: m.start(2)] + " ".join(parts) + text[m.end(2):]
            what = f"{m.group(1)} near byte {m.start()} -> {val!r}"
        files = _beside_scenario("model", "urdf", "model.urdf", urdf)
        cases.append(_case("urdf", what, files, "model.urdf", cli))
    return cases


