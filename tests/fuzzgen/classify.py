"""The classes a case ends in, and running one case in a forked child with a time bound."""

from __future__ import annotations

import multiprocessing as mp
import os
import re
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from fuzzgen.file_cases import Case

GOOD = ("error", "stopped", "harmless")
CLASSES = ("error", "stopped", "harmless", "vague", "dirty", "foreign", "hang", "absurd")
#: Beyond these a result is absurd for a human head and neck: 2000 g linear acceleration of any
#: body (a fatal head impact peaks near 200-300 g), 1e6 rad/s² angular acceleration (injury
#: tolerances are of order 1e4), 1e3 rad/s angular velocity.
ABSURD_ACC = 2000 * 9.80665
ABSURD_ANGACC = 1e6
ABSURD_ANGVEL = 1e3

# ------------------------------------------------------------------ classifying

def _absurd(channels: dict[str, np.ndarray]) -> str | None:
    for name, x in channels.items():
        x = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(x)):
            return f"{name} not finite"
        peak = float(np.max(np.abs(x))) if x.size else 0.0
        if ".angacc." in name and peak > ABSURD_ANGACC:
            return f"{name} peaks at {peak:.3g} rad/s²"
        if ".acc." in name and peak > ABSURD_ACC:
            return f"{name} peaks at {peak:.3g} m/s²"
        if ".angvel." in name and peak > ABSURD_ANGVEL:
            return f"{name} peaks at {peak:.3g} rad/s"
    return None


def _names_file_and_field(msg: str, exc: BaseException | None, names: tuple[str, ...]) -> bool:
    """Whether an error names the file (or argument) and a field (key, line, or the name)."""
    from pinneck.exceptions import NotFoundError

    key = getattr(exc, "key", None) if exc is not None else None
    line = getattr(exc, "line", None) if exc is not None else None
    source = str(getattr(exc, "source", ""))
    # The file named may be another one the case points to (a path value: /etc/passwd).
    other_file = bool(source) and Path(source).is_file() and source in msg
    if names and not any(n[:40] in msg for n in names) and not other_file:
        return False
    if isinstance(exc, NotFoundError):  # the name looked up is the field
        return True
    if exc is not None and not (key or line or getattr(exc, "link", None)):
        return bool(re.search(r"line \d+|--[a-z]|: [a-z_]+[.:]", msg))
    return True


def classify(case: Case, tmp: Path, value: Any, exc: BaseException | None) -> tuple[str, str]:
    """The class of a finished case (see the module docstring) and a one-line reason."""
    from pinneck.exceptions import IntegrationError, PinneckError

    out = tmp / case.out if case.out else None
    wrote = bool(out and (out / "channels.csv").exists())
    if exc is not None:
        msg = str(exc)
        if isinstance(exc, IntegrationError):
            return ("dirty" if wrote else "stopped"), msg[:200]
        if isinstance(exc, PinneckError):
            if wrote:
                return "dirty", msg[:200]
            ok = _names_file_and_field(msg, exc, case.names)
            return ("error" if ok else "vague"), msg[:200]
        tb = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)[-3:])
        return "foreign", f"{type(exc).__name__}: {msg[:150]} | {tb[-300:]}".replace("\n", " ")
    if isinstance(value, tuple) and value and value[0] == "cli":
        code, err = value[1], value[2]
        names = value[3] if len(value) > 3 else case.names
        if "Traceback" in err:
            return "foreign", err.strip().splitlines()[-1][:200]
        if code != 0:
            if wrote:
                return "dirty", err.strip()[:200]
            lines = [ln for ln in err.strip().splitlines() if ln.strip()]
            if "integration" in err and ("diverged" in err or "budget" in err
                                         or "failed" in err):
                return "stopped", err.strip()[:200]
            if not lines:
                return "vague", f"exit {code}, nothing on stderr"
            last = lines[-1]
            if names and not any(n[:40] in err for n in names):
                return "vague", last[:200]
            return "error", last[:200]
        if out is not None and (out / "channels.csv").exists():
            from pinneck.io.results import Result

            why = _absurd(Result.load(out).channels)
            if why:
                return "absurd", why
        return "harmless", "exit 0"
    channels = getattr(value, "channels", None)
    if channels is not None:
        why = _absurd(channels)
        if why:
            return "absurd", why
    return "harmless", type(value).__name__


def _child(case: Case, tmp: str, conn: Any) -> None:
    os.chdir(tmp)
    value, exc = None, None
    try:
        value = case.run(Path(tmp))
    except BaseException as e:  # noqa: BLE001 - every exception is data here
        exc = e
    try:
        cls, why = classify(case, Path(tmp), value, exc)
    except BaseException as e:  # noqa: BLE001
        cls, why = "foreign", f"while classifying: {type(e).__name__}: {e}"[:200]
    conn.send((cls, why))
    conn.close()


def run_case(case: Case, timeout: float) -> tuple[str, str, float]:
    """Run one case in a forked child; return (class, reason, wall time [s])."""
    ctx = mp.get_context("fork")
    with tempfile.TemporaryDirectory(prefix="pinneck-fuzz-") as tmp:
        parent, child = ctx.Pipe(duplex=False)
        start = time.perf_counter()
        proc = ctx.Process(target=_child, args=(case, tmp, child))
        proc.start()
        child.close()
        got = parent.poll(timeout)
        wall = time.perf_counter() - start
        if not got:
            proc.kill()
            proc.join()
            return "hang", f"no end within {timeout:g} s", wall
        try:
            cls, why = parent.recv()
        except EOFError:
            cls, why = "foreign", f"child died (exit code {proc.exitcode})"
        proc.join(5)
        if proc.is_alive():
            proc.kill()
            proc.join()
        return cls, why, wall


def warm_up() -> None:
    """Import what the children use, once, in the parent (forked children inherit it)."""
    import pinneck  # noqa: F401
    import pinneck.apps.cli  # noqa: F401
    import pinneck.physics.scenario  # noqa: F401
    from pinneck.apps.cli import build_parser

    build_parser()
    _ = sys.modules
