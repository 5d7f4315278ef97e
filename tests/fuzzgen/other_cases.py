"""Cases of the Python API, the command line and results folders read back."""

from __future__ import annotations

import random
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from fuzzgen.file_cases import Case, _cli
from fuzzgen.mutate import _csv_rows, base_scenario, mutate_bytes, mutate_table, to_toml


def api_cases(rng: random.Random, n: int) -> list[Case]:
    import pinneck
    from pinneck.analysis.validation import load_nbdl
    from pinneck.occupant.helmet import add_helmet
    from pinneck.physics import excitation as ex
    from pinneck.physics.scenario import scenario_from_dict
    from pinneck.physics.simulate import IntegrationOptions

    def motion() -> Any:
        return ex.TorsoMotion((ex.HalfSine(-147.0, 0.1, 0.0), ex.ZeroProfile(),
                               ex.ZeroProfile()))

    nasty = (None, 5, 1e300, float("nan"), -1.0, "", "x" * 300, [], {}, b"\xff", object(),
             np.array([np.nan]), Path("/nonexistent/x.urdf"), "head_neck_missing", True)
    calls: list[tuple[str, str, Callable[[Any], Any]]] = [
        ("load_model", "name_or_path", lambda v: pinneck.load_model(v)),
        ("load_model", "lock", lambda v: pinneck.load_model("head_neck", lock=v)),
        ("load_tissue", "name_or_path", lambda v: pinneck.load_tissue(v)),
        ("load_scenario", "path", lambda v: pinneck.load_scenario(v)),
        ("scenario_from_dict", "data", lambda v: scenario_from_dict(v)),
        ("IntegrationOptions", "t_end", lambda v: IntegrationOptions(t_end=v)),
        ("IntegrationOptions", "rtol", lambda v: IntegrationOptions(rtol=v)),
        ("IntegrationOptions", "method", lambda v: IntegrationOptions(method=v)),
        ("HalfSine", "peak", lambda v: ex.HalfSine(v, 0.1, 0.0)),
        ("HalfSine", "duration", lambda v: ex.HalfSine(-100.0, v, 0.0)),
        ("delta_v_pulse", "delta_v", lambda v: ex.delta_v_pulse(v, duration=0.1)),
        ("acceleration_table", "acc", lambda v: ex.acceleration_table(
            np.linspace(0, 0.1, 11), v)),
        ("TorsoMotion", "driven_point", lambda v: ex.TorsoMotion(
            (ex.ZeroProfile(),) * 3, driven_point=v)),
        ("simulate", "neck", lambda v: pinneck.simulate(
            v, pinneck.load_tissue("placeholder"), motion(),
            options=IntegrationOptions(t_end=0.01))),
        ("simulate", "tissue", lambda v: pinneck.simulate(
            pinneck.load_model("head_neck"), v, motion(),
            options=IntegrationOptions(t_end=0.01))),
        ("simulate", "motion", lambda v: pinneck.simulate(
            pinneck.load_model("head_neck"), pinneck.load_tissue("placeholder"), v,
            options=IntegrationOptions(t_end=0.01))),
        ("simulate", "options", lambda v: pinneck.simulate(
            pinneck.load_model("head_neck"), pinneck.load_tissue("placeholder"), motion(),
            options=v)),
        ("simulate", "initial_velocity", lambda v: pinneck.simulate(
            pinneck.load_model("head_neck"), pinneck.load_tissue("placeholder"), motion(),
            options=IntegrationOptions(t_end=0.01), initial_velocity=v)),
        ("load_nbdl", "path_or_subject", lambda v: load_nbdl(v)),
        ("add_helmet", "mass", lambda v: add_helmet(
            "head_neck", Path(tempfile.mkdtemp()) / "h.urdf", mass=v)),
        ("add_helmet", "com_offset", lambda v: add_helmet(
            "head_neck", Path(tempfile.mkdtemp()) / "h.urdf", mass=1.0, com_offset=v)),
    ]
    # Words an error may name the argument by (the argument, or the key it is stored as).
    also = {"name_or_path": ("urdf", "file", "tissue", "bundled"), "data": ("excitation",),
            "acc": ("acceleration",), "path": ("scenario", "file"),
            "path_or_subject": ("NBDL", "nbdl", "file"), "peak": ("pulse",),
            "duration": ("pulse",), "delta_v": ("pulse",)}
    cases = []
    for _ in range(n):
        func, arg, call = rng.choice(calls)
        value = rng.choice(nasty)

        def run(tmp: Path, call: Callable = call, value: Any = value) -> Any:
            return call(value)
        cases.append(Case("api", f"{func}({arg}={value!r:.60})", run,
                          (arg, *also.get(arg, ()))))
    return cases


def results_cases(rng: random.Random, n: int) -> list[Case]:
    """A results folder read back (replay, injury, plot, report) with one file broken."""
    cases = []
    for _ in range(n):
        target = rng.choice(["channels.csv", "channels.csv", "meta.json", "model.urdf"])
        how = rng.random()
        command = rng.choice([["injury"], ["replay", "--html", "r.html"], ["plot", "--out", "p"],
                              ["report", "--out", "rep"]])
        state = rng.random()

        def run(tmp: Path, target: str = target, how: float = how, command: list = command,
                state: float = state) -> Any:
            r = random.Random(state)
            scen = tmp / "s.toml"
            scen.write_text(to_toml(base_scenario()))
            res = tmp / "res"
            code = _cli(["run", str(scen), "--out", str(res), "--no-plots", "--no-replay",
                         "-q"])[1]
            if code != 0:
                raise RuntimeError("the base run failed")
            path = res / target
            raw = path.read_bytes()
            if how < 0.3:
                new, _ = mutate_bytes(r, raw)
            elif target == "channels.csv":
                header, body = _csv_rows(path)
                new = mutate_table(r, header, body)[0].encode()
            else:
                text = raw.decode()
                at = r.randrange(len(text))
                new = (text[:at] + r.choice(["nan", "}", "\"", "<", "1e999", ""]) +
                       text[at + 1:]).encode()
            path.write_bytes(new)
            out = _cli([command[0], str(res), *[str(tmp / c) if c in ("r.html", "p", "rep")
                                                  else c for c in command[1:]]])
            return out + ((target,),)
        cases.append(Case("results", f"{target} broken, pinneck {command[0]}", run, (target,)))
    return cases


def _cli_cases(rng: random.Random, n: int) -> list[Case]:
    """Command-line cases: one argv per case, chosen when the case runs (it needs tmp)."""
    cases = []
    for k in range(n):
        pick = rng.random()

        def run(tmp: Path, pick: float = pick) -> Any:
            av, names = _cli_argv(tmp, pick)
            return _cli(av) + (names,)
        cases.append(Case("cli", f"cli #{k}", run, (), "out"))
    return cases


def _cli_argv(tmp: Path, pick: float) -> tuple[list[str], tuple[str, ...]]:
    out = str(tmp / "out")
    good = tmp / "s.toml"
    good.write_text(to_toml(base_scenario()))
    (tmp / "adir").mkdir(exist_ok=True)
    (tmp / "afile").write_text("x")
    choices: list[tuple[list[str], tuple[str, ...]]] = [
        (["run", str(tmp / "missing.toml"), "--out", out], ("missing.toml",)),
        (["run", str(tmp / "adir"), "--out", out], ("adir",)),
        (["run", str(good), "--out", str(tmp / "afile")], ("afile",)),
        (["run", str(good), "--out", str(tmp / "afile" / "sub")], ("afile",)),
        (["run", str(good)], ()),
        (["run", str(tmp / ("x" * 300 + ".toml")), "--out", out], ("xxxx",)),
        (["nbdl", "99999", "--out", out], ("99999",)),
        (["nbdl", "1635", "--out", out, "--tissue", "nope"], ("nope",)),
        (["nbdl", "1635", "--out", out, "--lock", "sideways"], ("sideways",)),
        (["nbdl", str(tmp / "afile"), "--out", out], ("afile",)),
        (["replay", str(tmp / "adir"), "--html", str(tmp / "r.html")], ("adir",)),
        (["replay", str(tmp / "missing"), "--html", str(tmp / "r.html")], ("missing",)),
        (["injury", str(tmp / "adir")], ("adir",)),
        (["plot", str(tmp / "missing")], ("missing",)),
        (["report", str(tmp / "adir"), "--out", str(tmp / "rep")], ("adir",)),
        (["sweep", str(tmp / "afile"), "--out", out], ("afile",)),
        (["run", str(good), "--out", out, "--bogus"], ()),
        (["fly"], ()),
        (["run", "\udcff.toml", "--out", out], ()),
        (["nbdl", "1635", "--out", out, "--method", "Euler"], ()),
    ]
    return choices[int(pick * len(choices)) % len(choices)]


