"""The README stays in step with the code: every command, file and link it names exists."""

from __future__ import annotations

import re
from pathlib import Path

from pinneck.apps.cli import COMMANDS

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_every_command_is_documented_in_the_readme() -> None:
    for name in COMMANDS:
        assert f"`pinneck {name}" in README, name


def test_every_documented_command_exists() -> None:
    for name in re.findall(r"`pinneck ([a-z]+)", README):
        assert name in COMMANDS, name


def test_links_and_example_files_exist() -> None:
    for target in re.findall(r"\]\(([^)#]+)\)", README):
        if not target.startswith("http"):
            assert (ROOT / target).exists(), target
    for path in re.findall(r"\b((?:examples|benchmarks|docs)/[\w./-]+\.(?:toml|py|md))", README):
        assert (ROOT / path).exists(), path


def test_readme_test_command_is_what_ci_runs() -> None:
    assert "\npytest\n" in README
    assert "\npytest\n" in (ROOT / ".ci" / "run").read_text()
