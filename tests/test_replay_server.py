"""The live replay's server: loopback only by default, and gone when ``pinneck replay`` ends.

Runs ``pinneck replay DIR`` on a real ``pinneck run`` output in a subprocess, reads the
listening sockets of its process tree (psutil, as ``ss -ltnp`` shows them), sends a signal and
checks that no process and no listener remains (issue 13).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

psutil = pytest.importorskip("psutil")
pytest.importorskip("meshcat")

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fuzzgen  # noqa: E402
from pinneck.apps.cli import main  # noqa: E402

SRC = Path(__file__).resolve().parents[1] / "src"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("replay")
    scenario = tmp / "s.toml"
    scenario.write_text(fuzzgen.to_toml(fuzzgen.base_scenario(t_end=0.02)))
    assert main(["run", str(scenario), "--out", str(tmp / "out"), "--no-plots", "--no-replay",
                 "-q"]) == 0
    return tmp / "out"


def _listeners(pids: set[int]) -> list[tuple[str, int, int]]:
    return [(c.laddr.ip, c.laddr.port, c.pid) for c in psutil.net_connections(kind="inet")
            if c.status == psutil.CONN_LISTEN and c.pid in pids]


def _start(args: list[str]) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    proc = subprocess.Popen([sys.executable, "-m", "pinneck.apps.cli", "replay", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
    deadline = time.monotonic() + 90.0
    assert proc.stdout is not None
    while time.monotonic() < deadline:
        line = proc.stdout.readline().decode()
        if "press Ctrl-C to stop" in line:
            return proc
        if not line and proc.poll() is not None:
            break
    proc.kill()
    pytest.fail("pinneck replay did not start its viewer")


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_replay_listens_on_loopback_only_and_ends_with_its_server(run_dir: Path,
                                                                   sig: signal.Signals) -> None:
    proc = _start([str(run_dir)])
    try:
        tree = {proc.pid} | {c.pid for c in psutil.Process(proc.pid).children(recursive=True)}
        found = _listeners(tree)
        assert len(found) >= 2, found  # the web server and the ZeroMQ socket
        assert {ip for ip, _, _ in found} <= {"127.0.0.1", "::1"}, found
        ports = {port for _, port, _ in found}
        proc.send_signal(sig)
        proc.wait(timeout=30)
        gone, alive = psutil.wait_procs([psutil.Process(p) for p in tree - {proc.pid}
                                         if psutil.pid_exists(p)], timeout=10)
        assert not alive, f"left running after {sig.name}: {alive}"
        left = [c for c in psutil.net_connections(kind="inet")
                if c.status == psutil.CONN_LISTEN and c.laddr.port in ports
                and c.pid in tree]
        assert not left, left
    finally:
        if proc.poll() is None:
            proc.kill()


def test_host_option_binds_where_asked(run_dir: Path) -> None:
    """``--host 0.0.0.0`` is the user's explicit choice: every listener is on it."""
    proc = _start([str(run_dir), "--host", "0.0.0.0"])
    try:
        tree = {proc.pid} | {c.pid for c in psutil.Process(proc.pid).children(recursive=True)}
        found = _listeners(tree)
        assert found and {ip for ip, _, _ in found} == {"0.0.0.0"}, found
    finally:
        proc.terminate()
        proc.wait(timeout=30)
