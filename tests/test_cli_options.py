"""The options several sub-commands share (pinneck.apps.commands.options): one form each."""

import argparse

import pytest

from pinneck.apps.cli import build_parser
from pinneck.apps.commands import options


def _sub(name: str) -> argparse.ArgumentParser:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices[name]


def _action(command: str, flag: str) -> argparse.Action:
    return next(a for a in _sub(command)._actions if flag in a.option_strings)


def test_viewer_choices_are_those_the_viewers_accept():
    """The commands' --follow and --view values are the ones pinneck.apps.viz checks."""
    from pinneck.apps.viz.framing import VIEW_CHOICES
    from pinneck.apps.viz.motion import FOLLOW

    assert options.FOLLOW_CHOICES == FOLLOW
    assert options.VIEW_CHOICES == VIEW_CHOICES


def test_unloading_choices_are_every_branch_elastic_first():
    from pinneck.physics.tissue import Unloading

    for command in ("nbdl", "calibrate"):
        choices = _action(command, "--unloading").choices
        assert set(choices) == {u.value for u in Unloading}
        assert choices[0] == "elastic"
    assert _action("nbdl", "--unloading").default is None
    assert _action("calibrate", "--unloading").default == "elastic"


@pytest.mark.parametrize("flag, commands", [
    ("--quiet", ("run", "nbdl", "validate", "calibrate", "sweep")),
    ("--out", ("run", "nbdl", "validate", "calibrate", "scale", "sweep", "video")),
    ("--speed", ("replay", "report", "video")), ("--fps", ("replay", "report", "video")),
    ("--repeat", ("replay", "report")), ("--follow", ("replay", "report")),
    ("--view", ("replay", "video")),
])
def test_shared_option_has_one_form(flag, commands):
    """Every command that takes a shared option takes it with the same flags, type, metavar
    and choices (its help and default stay its own)."""
    forms = {(tuple(a.option_strings), a.type, a.metavar if flag != "--out" else None,
              a.choices, a.required, a.nargs)
             for a in (_action(c, flag) for c in commands)}
    assert len(forms) == 1, forms


def test_shared_options_parse():
    args = build_parser().parse_args(["replay", "DIR", "--follow", "torso", "--view", "frontal",
                                      "--speed", "0.2", "--fps", "30", "--repeat", "2"])
    assert (str(args.directory), args.follow, args.view, args.speed, args.fps, args.repeat) == (
        "DIR", "torso", "frontal", 0.2, 30.0, 2)
    args = build_parser().parse_args(["run", "s.toml", "-o", "out", "-q"])
    assert (str(args.out), args.quiet) == ("out", True)


def test_bad_choice_names_the_allowed_values(capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["report", "DIR", "--follow", "head"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--follow" in err and "'t1', 'torso', 'none'" in err
