"""Shared fixtures: the dog-teeth geometry and energy (strike law, meshing sequence) and a headless browser.

The browser (``devtools`` fixture) is chromium driven through the Chrome
DevTools Protocol over ``--remote-debugging-pipe`` (file descriptors 3 and 4,
NUL-terminated JSON messages), so the report tests need nothing but the
standard library and Debian's ``chromium`` package; a test asking for it is
skipped when ``/usr/bin/chromium`` is absent.
"""

import base64
import fcntl
import json
import math
import os
import select
import subprocess
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from exu_synchro.physics.dog_teeth import DogToothGeometry

CHROMIUM = Path("/usr/bin/chromium")
TIMEOUT_S = 60.0

#: sleeve + fork mass of the dog-teeth tests [kg] (seed 000 Table 1 sleeve mass)
SLEEVE_MASS_KG = 1.5


@pytest.fixture(scope="session")
def geometry():
    """``geometry(tip_angle_deg, backlash)``: 30 dog teeth at R_im = 40 mm (a passenger-car dog clutch)."""

    def make(tip_angle_deg, backlash=0.5e-3):
        return DogToothGeometry.from_tooth_count(30, 0.04, math.radians(tip_angle_deg), backlash)

    return make


@pytest.fixture(scope="session")
def kinetic_energy():
    """``kinetic_energy(sleeve_speed, gear_speed, inertia, mass=1.5)`` of sleeve + gear [J]."""

    def energy(sleeve_speed, gear_speed, inertia, mass=SLEEVE_MASS_KG):
        return 0.5 * mass * sleeve_speed**2 + 0.5 * inertia * gear_speed**2

    return energy


class DevToolsPipe:
    """A minimal Chrome DevTools Protocol client over chromium's ``--remote-debugging-pipe``.

    Chromium reads commands from its fd 3 and writes replies and events to
    its fd 4, one JSON object per message, each terminated by a NUL byte.
    """

    def __init__(self, profile: Path):
        commands_read, self._commands = os.pipe()
        self._replies, replies_write = os.pipe()

        def wire_descriptors():  # in the child before exec: the pipe ends become fds 3 and 4
            high_read = fcntl.fcntl(commands_read, fcntl.F_DUPFD, 10)  # out of the way of 3 and 4 first
            high_write = fcntl.fcntl(replies_write, fcntl.F_DUPFD, 10)
            os.dup2(high_read, 3)  # dup2 clears close-on-exec: these two survive the exec,
            os.dup2(high_write, 4)  # every other descriptor Python made is non-inheritable (PEP 446)

        self.process = subprocess.Popen(
            [
                str(CHROMIUM),
                "--headless",
                "--remote-debugging-pipe",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--no-default-browser-check",
                "--disable-extensions",
                "--hide-scrollbars",
                f"--user-data-dir={profile}",
                "about:blank",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            close_fds=False,
            preexec_fn=wire_descriptors,
        )
        os.close(commands_read)
        os.close(replies_write)
        self._buffer = b""
        self._next_id = 0
        self.events = []

    def send(self, method: str, params=None, session=None) -> dict:
        """Send a command and wait for its reply (events arriving meanwhile are kept in ``events``)."""
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._commands, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._receive()
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str) -> dict:
        """Wait for an event (already received ones count)."""
        for event in self.events:
            if event.get("method") == method:
                return event
        while True:
            event = self._receive()
            self.events.append(event)
            if event.get("method") == method:
                return event

    def _receive(self) -> dict:
        deadline = time.monotonic() + TIMEOUT_S
        while b"\0" not in self._buffer:
            remaining = deadline - time.monotonic()
            ready, _, _ = select.select([self._replies], [], [], max(0.0, remaining))
            if not ready:
                raise TimeoutError(f"chromium sent nothing for {TIMEOUT_S:.0f} s")
            chunk = os.read(self._replies, 1 << 20)
            if not chunk:
                raise ConnectionError("chromium closed the DevTools pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def close(self):
        try:
            self.send("Browser.close")
        except (OSError, RuntimeError, TimeoutError, ConnectionError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._commands)
        os.close(self._replies)


WIDTHS_SCRIPT = "({scrollWidth: document.documentElement.scrollWidth, innerWidth: window.innerWidth})"
IMAGES_SCRIPT = (
    "Promise.all(Array.from(document.images).map(img => img.decode().then(() => true, () => false)"
    ".then(decoded => ({file: img.dataset.file || img.src.slice(0, 40), complete: img.complete, decoded: decoded, "
    "naturalWidth: img.naturalWidth, naturalHeight: img.naturalHeight, "
    "shownWidth: img.getBoundingClientRect().width, dataUri: img.src.startsWith('data:image/png;base64,')}))))"
)


def inspect_page(page: Path, profile: Path, screenshots: Path = None, width: int = 1280) -> dict:
    """Open ``page`` headless at ``width`` CSS pixels.

    Returns the DevTools events, the state of every <img>, the page's ``scrollWidth`` and the window's
    ``innerWidth`` (a page wider than the window scrolls sideways) and the screenshot paths.
    """
    browser = DevToolsPipe(profile)
    try:
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime", "Log", "Page", "Network"):
            browser.send(f"{domain}.enable", session=session)
        browser.send(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False},
            session=session,
        )
        browser.send("Page.navigate", {"url": page.as_uri()}, session=session)
        browser.wait_for("Page.loadEventFired")
        images = browser.send(
            "Runtime.evaluate",
            {"expression": IMAGES_SCRIPT, "awaitPromise": True, "returnByValue": True},
            session=session,
        )["result"]["value"]
        widths = browser.send(
            "Runtime.evaluate",
            {"expression": WIDTHS_SCRIPT, "returnByValue": True},
            session=session,
        )["result"]["value"]
        kept = {}
        if screenshots is not None:
            screenshots.mkdir(parents=True, exist_ok=True)
            size = browser.send("Page.getLayoutMetrics", session=session)["cssContentSize"]
            shots = {
                "report_top.png": {"format": "png"},
                "report_full_page.png": {
                    "format": "png",
                    "captureBeyondViewport": True,
                    "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 0.5},
                },
            }
            for name, params in shots.items():
                kept[name] = screenshots / name
                kept[name].write_bytes(
                    base64.b64decode(browser.send("Page.captureScreenshot", params, session=session)["data"])
                )
        return {"events": list(browser.events), "images": images, "screenshots": kept, **widths}
    finally:
        browser.close()


def page_problems(events) -> list:
    """Console errors and warnings, uncaught exceptions, browser log errors and failed loads."""
    problems = []
    for event in events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.exceptionThrown":
            problems.append(params["exceptionDetails"].get("text"))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert", "warning"):
            problems.append(" ".join(str(arg.get("value", arg.get("description"))) for arg in params["args"]))
        elif method == "Log.entryAdded" and params["entry"]["level"] in ("error", "warning"):
            problems.append(params["entry"]["text"])
        elif method == "Network.loadingFailed":
            problems.append(f"failed to load: {params.get('errorText')}")
    return problems


def requested_urls(events) -> list:
    """Every URL the page asked for."""
    return [event["params"]["request"]["url"] for event in events if event.get("method") == "Network.requestWillBeSent"]


@pytest.fixture(scope="session")
def devtools():
    """The browser helpers ``inspect_page``, ``page_problems`` and ``requested_urls``; skips without chromium."""
    if not CHROMIUM.is_file():
        pytest.skip(f"headless chromium not installed ({CHROMIUM} is absent; CI installs Debian's chromium package)")
    return SimpleNamespace(inspect_page=inspect_page, page_problems=page_problems, requested_urls=requested_urls)


@pytest.fixture
def forking(monkeypatch) -> list[int]:
    """The pids of the processes the test forks; forked even though the suite's other tests left idle threads
    behind (tqdm's monitor, Dask's): the children here only draw and write files."""
    pids = []
    fork = os.fork

    def recorded():
        pid = fork()
        if pid:
            pids.append(pid)
        return pid

    monkeypatch.setattr("exu_synchro.report.figure_worker._can_fork", lambda: True)
    monkeypatch.setattr(os, "fork", recorded)
    return pids
