"""The package's shape: the agreed root, no import cycle, no module over 400 lines, matplotlib
only under pinneck.apps.viz."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "pinneck"
#: The package root (docs/architecture.md): the concept groups, and what every layer shares.
ROOT = {"__init__.py", "__main__.py", "_version.py", "exceptions.py", "checks", "data",
        "occupant", "physics", "io", "analysis", "apps"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        parts = ("pinneck", *path.relative_to(SRC).with_suffix("").parts)
        out[".".join(parts).removesuffix(".__init__")] = path
    return out


def _module_level_imports(path: Path, modules: dict[str, Path]) -> set[str]:
    """pinneck modules imported when ``path`` is (not under TYPE_CHECKING, not in functions)."""
    deps: set[str] = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        for n in node.body if isinstance(node, ast.Try) else [node]:
            if isinstance(n, ast.ImportFrom) and n.module and n.module.startswith("pinneck"):
                subs = {f"{n.module}.{a.name}" for a in n.names} & set(modules)
                deps |= subs
                if len(subs) < len(n.names):  # names of the module itself
                    deps.add(n.module)
            elif isinstance(n, ast.Import):
                deps |= {a.name for a in n.names if a.name in modules}
    return deps


def test_no_import_cycle() -> None:
    modules = _modules()
    graph = {m: _module_level_imports(p, modules) - {m} for m, p in modules.items()}
    state: dict[str, int] = {}  # 1: on the stack, 2: done
    cycles: list[list[str]] = []

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for dep in sorted(graph[node]):
            if state.get(dep) == 1:
                cycles.append(stack[stack.index(dep):] + [dep])
            elif dep not in state:
                visit(dep, [*stack, dep])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, [" -> ".join(c) for c in cycles]


def test_no_module_over_400_lines() -> None:
    long = {str(p.relative_to(SRC)): n for p in SRC.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > 400}
    assert not long, long


def test_matplotlib_only_under_viz() -> None:
    users = [str(p.relative_to(SRC)) for p in SRC.rglob("*.py")
             if "matplotlib" in p.read_text() and p.relative_to(SRC).parts[:2] != ("apps", "viz")]
    assert not users, users


def test_package_root_holds_only_the_agreed_modules() -> None:
    """A new module goes into its concept group, not the root (the compiled core, _core, is
    built into the installed package, not the source tree)."""
    found = {p.name for p in SRC.iterdir() if p.name != "__pycache__"
             and not p.name.startswith("_core.")}
    assert found == ROOT, {"unexpected": sorted(found - ROOT), "missing": sorted(ROOT - found)}
    for group in ("occupant", "physics", "io", "analysis", "apps"):
        init = (SRC / group / "__init__.py").read_text()
        assert "import" not in init, f"{group}/__init__.py imports: groups stay light"
