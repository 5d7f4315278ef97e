"""Headless Chromium driven over the DevTools protocol on a pipe, for screenshots and tests.

``--remote-debugging-pipe`` takes NUL-separated JSON on file descriptors 3 and 4, so no Python
package and no browser download is needed: only a Chromium (Debian's ``chromium``). Used by
``viz/make_figures.py`` (the README's replay screenshot) and the browser tests.
"""

from __future__ import annotations

import base64
import fcntl
import io
import json
import os
import queue
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
         "--use-angle=swiftshader", "--no-first-run", "--no-default-browser-check",
         "--disable-extensions", "--mute-audio", "--window-size=900,700")


def find_chromium() -> str | None:
    """The Chromium executable (``$PINNECK_CHROMIUM`` first), or ``None``."""
    for name in (os.environ.get("PINNECK_CHROMIUM"), *BROWSERS):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


#: Put the pipe ends on file descriptors 3 and 4, where --remote-debugging-pipe expects them,
#: then exec the browser (a shell cannot: dash only redirects descriptors 0 to 9).
_LAUNCH = ("import os, sys; r, w = int(sys.argv[1]), int(sys.argv[2]); os.dup2(r, 3); "
           "os.dup2(w, 4); os.close(r); os.close(w); os.execv(sys.argv[3], sys.argv[3:])")


def _high_fd(fd: int) -> int:
    high = fcntl.fcntl(fd, fcntl.F_DUPFD, 10)
    os.close(fd)
    return high


class Browser:
    """A headless Chromium page driven over the DevTools protocol on a pipe.

    Args:
        executable: The Chromium executable (:func:`find_chromium`).
        profile: An empty folder for the browser profile.

    Attributes:
        errors: Console errors and uncaught exceptions seen by :meth:`drain`.
    """

    def __init__(self, executable: str, profile: Path) -> None:
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()
        # Move the child's ends above 9 so that the dup2 to 3 and 4 cannot clobber them.
        to_chrome_r, from_chrome_w = (_high_fd(fd) for fd in (to_chrome_r, from_chrome_w))
        self.proc = subprocess.Popen(
            [sys.executable, "-c", _LAUNCH, str(to_chrome_r), str(from_chrome_w), executable,
             *FLAGS, "--remote-debugging-pipe", f"--user-data-dir={profile}", "about:blank"],
            pass_fds=(to_chrome_r, from_chrome_w), stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._next = 0
        self._replies: dict[int, dict] = {}
        self._events: queue.Queue[dict] = queue.Queue()
        self._cond = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()
        page = next(t for t in self.call("Target.getTargets")["targetInfos"] if t["type"] == "page")
        self.session = self.call("Target.attachToTarget", targetId=page["targetId"],
                                 flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable", session=True)
        self.errors: list[str] = []

    def _read(self) -> None:
        buffer = b""
        while chunk := os.read(self._from_chrome, 1 << 20):
            buffer += chunk
            *messages, buffer = buffer.split(b"\0")
            for raw in messages:
                msg = json.loads(raw)
                if "id" in msg:
                    with self._cond:
                        self._replies[msg["id"]] = msg
                        self._cond.notify_all()
                else:
                    self._events.put(msg)

    def call(self, method: str, session: bool = False, timeout: float = 20.0,
             **params: object) -> dict:
        """Send one DevTools command (to the page when ``session``) and return its result."""
        self._next += 1
        msg = {"id": self._next, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        os.write(self._to_chrome, json.dumps(msg).encode() + b"\0")
        with self._cond:
            if not self._cond.wait_for(lambda: self._next in self._replies, timeout):
                raise TimeoutError(method)
            reply = self._replies.pop(self._next)
        if "error" in reply:
            raise RuntimeError(f"{method}: {reply['error']}")
        return reply.get("result", {})

    def drain(self, until: str | None = None, timeout: float = 20.0) -> None:
        """Collect console errors from the events; optionally wait for event ``until``."""
        end = time.monotonic() + timeout
        while True:
            try:
                event = self._events.get(timeout=0.05 if until is None else
                                         max(0.01, end - time.monotonic()))
            except queue.Empty:
                if until is None:
                    return
                raise TimeoutError(until) from None
            method, params = event.get("method"), event.get("params", {})
            if method == "Runtime.exceptionThrown":
                self.errors.append(json.dumps(params["exceptionDetails"])[:500])
            elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
                self.errors.append(json.dumps(params.get("args"))[:500])
            elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
                self.errors.append(params["entry"].get("text", "")[:500])
            if method == until:
                return

    def open(self, url: str) -> None:
        """Load ``url`` and wait for its load event."""
        self.call("Page.navigate", session=True, url=url)
        self.drain(until="Page.loadEventFired")

    def js(self, expression: str) -> object:
        """Evaluate a JavaScript expression in the page (promises awaited); return its value."""
        result = self.call("Runtime.evaluate", session=True, expression=expression,
                           returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_js(self, expression: str, timeout: float = 20.0) -> None:
        """Poll until ``expression`` is truthy (``TimeoutError`` after ``timeout`` [s])."""
        end = time.monotonic() + timeout
        while not self.js(expression):
            if time.monotonic() > end:
                raise TimeoutError(expression)
            time.sleep(0.1)

    def viewport(self, width: int, height: int) -> None:
        """Make the page ``width`` x ``height`` CSS pixels."""
        self.call("Emulation.setDeviceMetricsOverride", session=True, width=width,
                  height=height, deviceScaleFactor=1, mobile=False)

    def screenshot(self, path: Path | None = None) -> np.ndarray:
        """A PNG screenshot of the page (written to ``path`` if given) as RGB ints (h, w, 3)."""
        from PIL import Image

        data = base64.b64decode(self.call("Page.captureScreenshot", session=True,
                                          format="png")["data"])
        if path is not None:
            path.write_bytes(data)
        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"), dtype=int)

    def close(self) -> None:
        """Close the browser (killed if it does not exit within 10 s)."""
        try:
            self.call("Browser.close", timeout=5)
        except (TimeoutError, RuntimeError, OSError):
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._to_chrome)
