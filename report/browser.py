"""Headless Chromium for the report: check a page in a real browser, print it to PDF.

* :func:`inspect_page` opens a file in headless Chromium and, through the Chrome
  DevTools protocol (CDP) over ``--remote-debugging-pipe`` (file descriptors 3
  and 4, NUL-separated JSON: no websocket library, no network port), waits for
  the load event and returns a :class:`PageCheck`: every ``<img>`` with its
  ``naturalWidth``, the ids of the ``<section>`` elements, every formula with
  whether its content is clipped (on screen, or on paper with ``media="print"``),
  and every console error, uncaught exception and browser log error.
* :func:`print_pdf` prints a page with ``--print-to-pdf`` (``riser report --pdf``).

The browser is Debian's ``chromium`` (``/usr/bin/chromium``; the project's
``make browser`` installs it where missing).  Every run gets a new empty
``--user-data-dir`` and flags that keep it off the network (no component
updates, sync, QUIC or background requests).
"""
from __future__ import annotations

import dataclasses
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

#: Where Debian installs the browser; :func:`find_chromium` also looks on PATH.
CHROMIUM_PATHS = ("/usr/bin/chromium", "/usr/bin/chromium-browser")

#: Flags of every headless run: no sandbox or GPU (a container as root), and nothing that reaches the
#: network on its own (background updates, sync, QUIC), so the page's offline check means what it says.
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--no-default-browser-check", "--mute-audio")

#: Seconds to wait for the page to load (a report with many PNGs takes a few).
LOAD_TIMEOUT = 90.0

#: CSS pixels across the printed page: A4 landscape (297 mm) less the two 10 mm
#: margins of report.css's ``@page``, at 96 px per inch.  ``media="print"`` lays
#: the page out at this width, as ``--print-to-pdf`` does.
PRINT_WIDTH = round((297 - 2 * 10) / 25.4 * 96)

#: Window size of a screen check when none is given (a laptop's browser window).
SCREEN_SIZE = (1280, 900)


class BrowserError(RuntimeError):
    """Chromium is missing, failed to start, or did not answer in time."""


def find_chromium() -> str | None:
    """Path of a Chromium binary, or None."""
    for path in CHROMIUM_PATHS:
        if os.access(path, os.X_OK):
            return path
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _require_chromium() -> str:
    path = find_chromium()
    if path is None:
        raise BrowserError("chromium not found: run `make browser` (apt-get install -y chromium, as root)")
    return path


@dataclasses.dataclass(frozen=True)
class PageCheck:
    """What the browser saw.

    Attributes
    ----------
    url : str
    title : str
    images : list of dict
        ``{"alt", "natural_width", "complete"}`` per ``<img>``.
    sections : list of str
        ids of the ``<section>`` elements, in page order.
    errors : list of str
        Console errors, uncaught exceptions, log entries of level error.
    load_time : float
        Seconds from navigation to the load event.
    formulas : list of dict
        One per formula (``.formula`` element): ``{"eq", "role", "scroll_width",
        "client_width", "overflow_x", "clipped", "reason"}``.  ``eq`` is the ledger
        number of its row, ``role`` the column (``printed (seed)``, ``derived``,
        ``exact``); ``clipped`` is true when part of its content cannot be seen
        (:data:`_PAGE_FACTS` says how that is decided) and ``reason`` says where.
    media : str
        ``"screen"`` or ``"print"``: the CSS media the page was laid out for.
    width : int
        Width of the layout viewport [CSS px].
    """

    url: str
    title: str
    images: list
    sections: list
    errors: list
    load_time: float
    formulas: list = dataclasses.field(default_factory=list)
    media: str = "screen"
    width: int = 0

    @property
    def broken_images(self) -> list:
        return [i for i in self.images if not (i["complete"] and i["natural_width"] > 0)]

    @property
    def clipped_formulas(self) -> list:
        """Equation numbers (with the column when not the formula's only one) of the
        formulas whose content is clipped, in page order, each once."""
        return clipped_labels(self.formulas)


def clipped_labels(formulas: list) -> list:
    """``"II.82 derived"``-style labels of the clipped formulas, in order, each once."""
    out: list[str] = []
    for f in formulas:
        if f.get("clipped"):
            label = f"{f.get('eq') or '?'} {f.get('role') or 'formula'}".strip()
            if label not in out:
                out.append(label)
    return out


class _Pipe:
    """CDP over Chromium's debugging pipe: we write fd 3 of the child, read its fd 4."""

    def __init__(self, binary: str, user_data_dir: str):
        to_child_r, self._w = os.pipe()
        self._r, from_child_w = os.pipe()

        def child_fds():  # runs in the child before exec: put the pipes on fds 3 and 4
            # dup2 clears close-on-exec on the copies; every other descriptor Python
            # opened is non-inheritable and closes at exec (hence close_fds=False).
            # First move both above 4, so that dup2 to 3 cannot clobber the other.
            r, w = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10), fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)

        self.proc = subprocess.Popen(
            [binary, *FLAGS, "--remote-debugging-pipe", f"--user-data-dir={user_data_dir}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
            close_fds=False, preexec_fn=child_fds)
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        self._next = 0
        self.events: list[dict] = []

    def send(self, method: str, params: dict | None = None, session: str | None = None) -> int:
        self._next += 1
        msg: dict[str, Any] = {"id": self._next, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        return self._next

    def _read_message(self, deadline: float) -> dict:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError("chromium did not answer in time")
            ready, _, _ = select.select([self._r], [], [], left)
            if ready:
                chunk = os.read(self._r, 1 << 20)
                if not chunk:
                    raise BrowserError(f"chromium closed the pipe: {self._stderr_tail()}")
                self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, params: dict | None = None, session: str | None = None,
             timeout: float = 30.0) -> dict:
        """Send and wait for the answer (events that arrive meanwhile are kept)."""
        mid = self.send(method, params, session)
        deadline = time.monotonic() + timeout
        while True:
            msg = self._read_message(deadline)
            if msg.get("id") == mid:
                if "error" in msg:
                    raise BrowserError(f"{method}: {msg['error'].get('message')}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def wait_event(self, method: str, timeout: float) -> dict:
        deadline = time.monotonic() + timeout
        for i, ev in enumerate(self.events):
            if ev.get("method") == method:
                return self.events.pop(i)
        while True:
            msg = self._read_message(deadline)
            if msg.get("method") == method:
                return msg
            if "method" in msg:
                self.events.append(msg)

    def _stderr_tail(self) -> str:
        try:
            self.proc.kill()
            _, err = self.proc.communicate(timeout=5)
        except (subprocess.TimeoutExpired, OSError):
            return ""
        return (err or b"").decode(errors="replace").strip()[-500:]

    def close(self) -> None:
        try:
            self.send("Browser.close")
        except OSError:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(timeout=10)
        for fd in (self._r, self._w):
            try:
                os.close(fd)
            except OSError:
                pass
        if self.proc.stderr:
            self.proc.stderr.close()


#: What the page says about itself, as one JSON string.  A formula is clipped when
#: its content is larger than the part of it one can see: wider (scrollWidth >
#: clientWidth) or higher than its own box where that box does not scroll, or
#: reaching past the visible box of a container (an ancestor that hides or scrolls
#: its overflow, the table cell it stands in, or the page).  On screen a box with
#: overflow auto or scroll can be scrolled, so only hidden/clip hides content; on
#: paper nothing scrolls, so any overflow other than visible does.
_PAGE_FACTS = """(() => {
  const print = matchMedia('print').matches;
  const hides = v => print ? v !== 'visible' : (v === 'hidden' || v === 'clip');
  const page = document.documentElement;
  const formulas = Array.from(document.querySelectorAll('.formula')).map(el => {
    const row = el.closest('[id^="eq-"]');
    const cell = el.closest('td, th');
    const role = el.closest('.exact') ? 'exact' : (cell && cell.dataset.label) || '';
    const cs = getComputedStyle(el);
    const box = el.getBoundingClientRect();
    let reason = '';
    if (el.scrollWidth > el.clientWidth + 1 && hides(cs.overflowX))
      reason = `content ${el.scrollWidth} px wide in a box of ${el.clientWidth} px with overflow-x ${cs.overflowX}`;
    else if (el.scrollHeight > el.clientHeight + 1 && hides(cs.overflowY))
      reason = `content ${el.scrollHeight} px high in a box of ${el.clientHeight} px with overflow-y ${cs.overflowY}`;
    // Where the content ends: a box that does not show its overflow keeps it inside.
    const right = cs.overflowX === 'visible' ? box.left + el.scrollWidth : box.right;
    for (let a = el.parentElement; a && !reason; a = a.parentElement) {
      const isCell = a === cell, isPage = a === page;
      if (!(isCell || isPage || hides(getComputedStyle(a).overflowX))) continue;
      const visible = isPage ? page.clientWidth : a.getBoundingClientRect().left + a.clientLeft + a.clientWidth;
      if (right > visible + 1)
        reason = `content reaches ${Math.round(right)} px, past the visible edge of ` +
                 `${isPage ? 'the page' : '<' + a.tagName.toLowerCase() + (a.className ? ' class=' + a.className : '') + '>'} ` +
                 `at ${Math.round(visible)} px`;
    }
    return {eq: row ? row.id.slice(3) : '', role, scroll_width: el.scrollWidth, client_width: el.clientWidth,
            overflow_x: cs.overflowX, clipped: reason !== '', reason};
  });
  return JSON.stringify({
    title: document.title,
    images: Array.from(document.images).map(i => ({alt: i.alt, natural_width: i.naturalWidth, complete: i.complete})),
    sections: Array.from(document.querySelectorAll('section')).map(s => s.id),
    formulas, media: print ? 'print' : 'screen', width: page.clientWidth
  });
})()"""


def _errors(events: list[dict]) -> list[str]:
    out = []
    for ev in events:
        method, p = ev.get("method"), ev.get("params", {})
        if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append("console: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            out.append("exception: " + str(d.get("exception", {}).get("description", d.get("text", ""))))
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            out.append(f"log ({e.get('source')}): {e.get('text')} {e.get('url', '')}".strip())
    return out


def inspect_page(path: str | Path, timeout: float = LOAD_TIMEOUT, media: str = "screen",
                 width: int | None = None) -> PageCheck:
    """Open ``path`` in headless Chromium and report images, sections, formulas and errors.

    Parameters
    ----------
    path : path
        The HTML file.
    timeout : float
        Seconds to wait for the load event.
    media : {"screen", "print"}
        The CSS media to lay the page out for; ``"print"`` is what ``riser report
        --pdf`` prints (the formulas' check then counts scrolling boxes as clipped).
    width : int, optional
        Viewport width [CSS px]; default :data:`SCREEN_SIZE` on screen and
        :data:`PRINT_WIDTH` in print.

    Raises
    ------
    BrowserError
        Chromium missing, or no load event within ``timeout`` seconds.
    ValueError
        For another ``media``.
    """
    if media not in ("screen", "print"):
        raise ValueError(f"media must be 'screen' or 'print', not {media!r}")
    width = width or (PRINT_WIDTH if media == "print" else SCREEN_SIZE[0])
    binary = _require_chromium()
    url = Path(path).resolve().as_uri()
    with tempfile.TemporaryDirectory(prefix="riser-chromium-") as profile:
        pipe = _Pipe(binary, profile)
        try:
            target = pipe.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            session = pipe.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page.enable", "Runtime.enable", "Log.enable"):
                pipe.call(domain, session=session)
            # Layout depends on the viewport and the media: fix both before loading.
            pipe.call("Emulation.setDeviceMetricsOverride",
                      {"width": width, "height": SCREEN_SIZE[1], "deviceScaleFactor": 1, "mobile": False},
                      session=session)
            pipe.call("Emulation.setEmulatedMedia", {"media": media}, session=session)
            t0 = time.monotonic()
            nav = pipe.call("Page.navigate", {"url": url}, session=session)
            if nav.get("errorText"):
                raise BrowserError(f"navigation to {url} failed: {nav['errorText']}")
            pipe.wait_event("Page.loadEventFired", timeout)
            load_time = time.monotonic() - t0
            facts = json.loads(pipe.call("Runtime.evaluate", {"expression": _PAGE_FACTS, "returnByValue": True},
                                         session=session)["result"]["value"])
            # Collect what arrived up to now (console messages are sent as they happen).
            pipe.call("Runtime.evaluate", {"expression": "1", "returnByValue": True}, session=session)
            errors = _errors(pipe.events)
        finally:
            pipe.close()
    return PageCheck(url, facts["title"], facts["images"], facts["sections"], errors, load_time,
                     facts["formulas"], facts["media"], facts["width"])


def print_pdf(path: str | Path, pdf: str | Path, timeout: float = 180.0) -> Path:
    """Print the page at ``path`` to ``pdf`` with headless Chromium (``--print-to-pdf``).

    Raises
    ------
    BrowserError
        Chromium missing, failed, timed out, or wrote no PDF.
    """
    binary = _require_chromium()
    pdf = Path(pdf).resolve()
    pdf.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="riser-chromium-") as profile:
        cmd = [binary, *FLAGS, f"--user-data-dir={profile}", "--no-pdf-header-footer",
               f"--print-to-pdf={pdf}", Path(path).resolve().as_uri()]
        try:
            res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            raise BrowserError(f"chromium did not print {path} within {timeout:g} s") from None
    if res.returncode != 0 or not pdf.is_file() or pdf.stat().st_size == 0:
        raise BrowserError(f"chromium could not print {path} (exit {res.returncode}): {res.stderr.strip()[-300:]}")
    return pdf


def screenshot(path: str | Path, png: str | Path, width: int = 1400, height: int = 2400,
               timeout: float = 120.0) -> Path:
    """A PNG screenshot of the page (for looking at the report as a person would)."""
    binary = _require_chromium()
    png = Path(png).resolve()
    with tempfile.TemporaryDirectory(prefix="riser-chromium-") as profile:
        subprocess.run([binary, *FLAGS, f"--user-data-dir={profile}", f"--window-size={width},{height}",
                        f"--screenshot={png}", Path(path).resolve().as_uri()],
                       capture_output=True, timeout=timeout, stdin=subprocess.DEVNULL, check=False)
    return png
