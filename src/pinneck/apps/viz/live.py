"""The live viewer's server process: started bound to one address, ended with the command.

:func:`start_server` runs :mod:`pinneck.apps.viz.meshcat_server` (meshcat's bridge with its web
server bound to ``host``, loopback by default) in a child process; :func:`serving` is a
context manager that ends it when the block ends, on Ctrl-C (SIGINT) and on SIGTERM and
SIGHUP, which otherwise kill ``pinneck replay`` without running any clean-up. The server also
ends by itself when its parent is gone (it watches its parent id), so not even a SIGKILL of
``pinneck replay`` leaves it running.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

from pinneck.exceptions import PinneckError

#: Address the live viewer binds to unless ``--host`` says otherwise.
DEFAULT_HOST = "127.0.0.1"
_SCRIPT = Path(__file__).with_name("meshcat_server.py")


class ServerError(PinneckError, RuntimeError):
    """The viewer's server could not be started (the message has its output)."""


class Stopped(Exception):  # noqa: N818 - a signal, not an error
    """Raised in the main thread by SIGTERM, SIGHUP or SIGINT while the viewer is served."""


def start_server(host: str = DEFAULT_HOST) -> tuple[subprocess.Popen, str, str]:
    """Start the viewer's server bound to ``host``; return (process, zmq URL, web URL).

    Raises:
        ServerError: The server exited before printing its URLs.
    """
    env = dict(os.environ)
    proc = subprocess.Popen(
        [sys.executable, "-u", str(_SCRIPT), "--host", host, "--parent", str(os.getpid())],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, start_new_session=True)
    urls: dict[str, str] = {}
    stdout = proc.stdout
    if stdout is None:  # pragma: no cover - Popen was given stdout=PIPE
        raise ServerError("no output pipe from the meshcat server")
    while len(urls) < 2:
        line = stdout.readline().decode("utf-8", "replace").strip()
        if not line and proc.poll() is not None:
            err = proc.stderr.read().decode("utf-8", "replace") if proc.stderr else ""
            raise ServerError(f"the meshcat server for {host} exited with code "
                              f"{proc.returncode}: {' '.join(err.split())[-300:]}")
        for key in ("zmq_url", "web_url"):
            if line.startswith(key + "="):
                urls[key] = line[len(key) + 1:]
    return proc, urls["zmq_url"], urls["web_url"]


def stop_server(proc: subprocess.Popen, timeout: float = 5.0) -> None:
    """End the server process: SIGTERM, then SIGKILL after ``timeout`` seconds."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    for stream in (proc.stdout, proc.stderr):
        if stream is not None:
            stream.close()


def _raise_stopped(signum: int, frame: FrameType | None) -> None:
    raise Stopped(signal.Signals(signum).name)


@contextmanager
def serving(host: str = DEFAULT_HOST) -> Iterator[tuple[str, str]]:
    """Run the viewer's server for the duration of the block; yield (zmq URL, web URL).

    SIGTERM, SIGHUP and SIGINT raise :class:`Stopped` in the block (the previous handlers are
    put back afterwards); whatever ends the block, the server is stopped.
    """
    proc, zmq_url, web_url = start_server(host)
    # SIGINT too: a command started in the background of a script has SIGINT ignored, so
    # Python's own Ctrl-C handler is not installed and ``kill -INT`` would do nothing.
    old = {sig: signal.signal(sig, _raise_stopped)
           for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT)}
    try:
        yield zmq_url, web_url
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        stop_server(proc)
