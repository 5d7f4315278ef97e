"""Start-up: ``import pinneck`` and ``pinneck --help`` load no heavy dependency (issue 14).

The timings are in benchmarks/bench_startup.py; these tests check the cause (what is
imported), which does not depend on the machine's load.
"""

import subprocess
import sys

import pytest

import pinneck

HEAVY = ("scipy", "matplotlib", "meshcat", "pandas", "pinocchio", "yourdfpy", "trimesh")


def _modules_after(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\n"
                          "print(' '.join(sorted(m.split('.')[0] for m in sys.modules)))"],
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_import_pinneck_loads_no_heavy_module():
    loaded = _modules_after("import pinneck")
    assert not loaded & set(HEAVY), loaded & set(HEAVY)


def test_help_loads_no_heavy_module():
    code = ("import contextlib, io\nfrom pinneck.apps.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n        main(['--help'])\n    except SystemExit:\n        pass")
    loaded = _modules_after(code)
    assert not loaded & set(HEAVY), loaded & set(HEAVY)


def test_help_lists_every_command():
    from pinneck.apps.cli import COMMANDS

    out = subprocess.run([sys.executable, "-m", "pinneck.apps.cli", "--help"], capture_output=True,
                         text=True, check=True).stdout
    for name in COMMANDS:
        assert f"    {name}" in out


def test_lazy_names_resolve_and_unknown_names_raise():
    for name in pinneck.__all__:
        assert getattr(pinneck, name) is not None
    assert "simulate" in dir(pinneck)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        pinneck.nope  # noqa: B018


def test_simulate_stays_the_function_after_its_module_is_imported():
    code = ("import pinneck.physics.simulate\nimport pinneck\n"
            "assert callable(pinneck.simulate), pinneck.simulate\nprint('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "ok", out.stderr
