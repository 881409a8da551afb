"""Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe): no
websocket library, no port. One Browser per test class; each page gets its own tab.

    with Browser(chromium) as browser:
        page = browser.open("file:///tmp/x.html#test")   # waits for the load event
        page.evaluate("1 + 1")                           # -> 2
        png = page.screenshot(clip={"x": 0, "y": 0, "width": 800, "height": 600})  # PNG bytes

Every tab records console messages, uncaught exceptions, log entries and network requests
(page.console, page.exceptions, page.log, page.requests), so that a test can assert that a page
loads without errors and without touching the network. WebGL runs on SwiftShader through ANGLE
(--use-angle=swiftshader --enable-unsafe-swiftshader): the software GPU Debian's chromium ships.
"""

import base64
import fcntl
import json
import os
import select
import subprocess
import tempfile
import time

# Every host resolves to nothing and every proxy is unreachable: a page that tried the network
# would get an error (which the tests see), never a response.
OFFLINE_FLAGS = ["--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-default-browser-check", "--metrics-recording-only"]


class ProtocolError(RuntimeError):
    pass


class Browser:
    def __init__(self, chromium, width=1280, height=900, timeout=60):
        self.timeout = timeout
        self._profile = tempfile.TemporaryDirectory(prefix="chromium_cdp_")
        # A file, not a pipe: chromium's chatter on stderr must never block it.
        self._stderr = open(os.path.join(self._profile.name, "stderr.txt"), "w+b")
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()
        self._pages = {}
        # Chromium reads commands on fd 3 and writes replies on fd 4.
        self._proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--remote-debugging-pipe",
             "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
             "--no-first-run", "--force-device-scale-factor=1", "--mute-audio",
             "--window-size=%d,%d" % (width, height), "--user-data-dir=" + self._profile.name]
            + OFFLINE_FLAGS + ["about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self._stderr,
            pass_fds=(3, 4), preexec_fn=_pipe_fds(to_chrome_r, from_chrome_w))
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buffer = b""
        self._next_id = 0
        self._events = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self._proc is None:
            return
        try:
            self.send("Browser.close")
        except Exception:  # noqa: BLE001  (closing anyway)
            pass
        try:
            self._proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        for fd in (self._to_chrome, self._from_chrome):
            try:
                os.close(fd)
            except OSError:
                pass
        self._proc = None
        self._stderr.close()
        self._profile.cleanup()

    def stderr(self):
        """What chromium wrote to stderr so far."""
        self._stderr.seek(0)
        return self._stderr.read().decode(errors="replace")

    # -- the protocol ------------------------------------------------------------------------

    def _read_message(self, deadline):
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ProtocolError("chromium did not answer within %g s" % self.timeout)
            ready, _, _ = select.select([self._from_chrome], [], [], left)
            if not ready:
                continue
            chunk = os.read(self._from_chrome, 1 << 20)
            if not chunk:
                raise ProtocolError("chromium closed the pipe: " + self.stderr()[-2000:])
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        message = json.loads(message)
        if "method" in message:  # an event: recorded by its tab, queued for wait_event
            page = self._pages.get(message.get("sessionId"))
            if page is not None:
                page.record(message)
            self._events.append(message)
        return message

    def send(self, method, params=None, session=None, timeout=None):
        """Sends one command and returns its result."""
        self._next_id += 1
        command = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            command["sessionId"] = session
        os.write(self._to_chrome, json.dumps(command).encode() + b"\0")
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            message = self._read_message(deadline)
            if message.get("id") == self._next_id:
                if "error" in message:
                    raise ProtocolError("%s: %s" % (method, message["error"]))
                return message.get("result", {})

    def wait_event(self, predicate, timeout=None):
        """Waits for an event for which predicate(event) holds; forgets the events before it."""
        deadline = time.monotonic() + (timeout or self.timeout)
        seen = 0
        while True:
            for i in range(seen, len(self._events)):
                if predicate(self._events[i]):
                    event = self._events[i]
                    del self._events[:i + 1]
                    return event
            seen = len(self._events)
            self._read_message(deadline)

    def open(self, url, width=None, height=None):
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target,
                                                      "flatten": True})["sessionId"]
        page = Page(self, target, session)
        self._pages[session] = page
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.send(domain + ".enable", session=session)
        self.send("Network.emulateNetworkConditions",
                  {"offline": True, "latency": 0, "downloadThroughput": -1,
                   "uploadThroughput": -1}, session=session)
        if width and height:
            self.send("Emulation.setDeviceMetricsOverride",
                      {"width": width, "height": height, "deviceScaleFactor": 1,
                       "mobile": False}, session=session)
        self.send("Page.navigate", {"url": url}, session=session)
        self.wait_event(lambda e: e.get("sessionId") == session and
                        e.get("method") == "Page.loadEventFired")
        return page


class Page:
    def __init__(self, browser, target, session):
        self.browser = browser
        self.target = target
        self.session = session
        self.console = []     # (type, text) of console API calls
        self.exceptions = []  # uncaught exception descriptions
        self.log = []         # (level, text) of browser log entries
        self.requests = []    # URLs of every request the page made

    def record(self, event):
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in
                            params.get("args", []))
            self.console.append((params.get("type"), text))
        elif method == "Runtime.exceptionThrown":
            d = params.get("exceptionDetails", {})
            self.exceptions.append(d.get("exception", {}).get("description") or d.get("text"))
        elif method == "Log.entryAdded":
            entry = params.get("entry", {})
            self.log.append((entry.get("level"), entry.get("text")))
        elif method == "Network.requestWillBeSent":
            self.requests.append(params.get("request", {}).get("url"))

    def send(self, method, params=None, timeout=None):
        return self.browser.send(method, params, session=self.session, timeout=timeout)

    def evaluate(self, expression, await_promise=True):
        """The value of a JavaScript expression (JSON-serializable), raising on exceptions."""
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                           "awaitPromise": await_promise})
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise ProtocolError("%s: %s" % (expression[:200], d.get("exception", {}).get(
                "description") or d.get("text")))
        return r.get("result", {}).get("value")

    def screenshot(self, clip=None):
        """PNG bytes of the page (or of clip {x, y, width, height}, CSS pixels)."""
        params = {"format": "png", "captureBeyondViewport": False}
        if clip:
            params["clip"] = dict(clip, scale=1)
        return base64.b64decode(self.send("Page.captureScreenshot", params)["data"])

    def errors(self):
        """Console errors, uncaught exceptions and error log entries, as strings."""
        return ([t for kind, t in self.console if kind in ("error", "assert")] +
                [str(e) for e in self.exceptions] +
                [t for level, t in self.log if level == "error"])

    def close(self):
        self.browser.send("Target.closeTarget", {"targetId": self.target})


def _pipe_fds(read_end, write_end):
    """preexec_fn placing the pipe ends on fds 3 and 4 in the child (via fds >= 10, so that
    neither end is overwritten when it already is 3 or 4)."""
    def place():
        r = fcntl.fcntl(read_end, fcntl.F_DUPFD, 10)
        w = fcntl.fcntl(write_end, fcntl.F_DUPFD, 10)
        os.dup2(r, 3)
        os.dup2(w, 4)
    return place
