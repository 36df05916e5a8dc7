#!/usr/bin/env python3
"""The browser test of a run's view.html, in headless Chromium (standard library only).

Drives Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe), opens
RUN_DIR/view.html at t = 0 and at t = 5 s (view.html?t=...), and fails when

* the page logs any console error or throws (or never reports itself ready), or asks for
  anything over the network,
* the tool point is not drawn where the run puts it: the tool position of RUN_DIR/run.csv
  (written by the simulation from the library's forward kinematics) at the shown frame's
  time, projected with the page's own camera matrices, must land on a pixel of the tool's
  colour, in a dot of that colour centred within 2 px of it,
* the frames at t = 0 and t = 5 s do not differ (the robot moved),
* Play does not advance the time, or the timeline does not seek.

Usage: check_view.py RUN_DIR [--screenshots DIR] [--chromium PATH]
The screenshots are written as view_t0.png and view_t5.png (into RUN_DIR by default).
"""

import argparse
import base64
import csv
import fcntl
import json
import os
import select
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

WIDTH, HEIGHT = 1280, 900
TOOL_COLOUR = (255, 0, 255)
COLOUR_TOL = 24
TIMEOUT = 60.0
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
    "--hide-scrollbars",
    "--mute-audio",
]


class Failure(Exception):
    """A check failed: the message says which and with what numbers."""


class Browser:
    """Chromium with the DevTools protocol on fds 3 (commands) and 4 (replies)."""

    def __init__(self, exe, profile):
        cmd_r, self.cmd_w = os.pipe()
        self.res_r, res_w = os.pipe()

        def child():
            # move the child's ends out of the way, then onto 3 and 4
            a = fcntl.fcntl(cmd_r, fcntl.F_DUPFD, 100)
            b = fcntl.fcntl(res_w, fcntl.F_DUPFD, 100)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.log = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            [exe, *FLAGS, "--remote-debugging-pipe", f"--user-data-dir={profile}",
             f"--window-size={WIDTH},{HEIGHT}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log,
            preexec_fn=child, close_fds=False)
        os.close(cmd_r)
        os.close(res_w)
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise Failure("Chromium did not answer in time")
            ready, _, _ = select.select([self.res_r], [], [], left)
            if ready:
                chunk = os.read(self.res_r, 1 << 20)
                if not chunk:
                    raise Failure("Chromium closed the DevTools pipe:\n" + self.output())
                self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None, timeout=TIMEOUT):
        """Sends a command and returns its result; events that arrive meanwhile are kept."""
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise Failure(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_event(self, method, timeout=TIMEOUT):
        """Waits for an event of `method` (returns its params)."""
        deadline = time.monotonic() + timeout
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method:
                    return self.events.pop(i).get("params", {})
            self.events.append(self._read_message(deadline))

    def output(self):
        self.log.seek(0)
        return self.log.read().decode(errors="replace")[-4000:]

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:  # noqa: BLE001 - closing anyway
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def console_errors(events):
    """The console errors and uncaught exceptions among the events."""
    errors = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            errors.append("console.error: " + " ".join(
                str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            errors.append("exception: " + str(d.get("exception", {}).get("description", d.get("text"))))
        elif m == "Network.requestWillBeSent":
            url = p.get("request", {}).get("url", "")
            if not url.startswith(("file:", "data:", "blob:", "about:")):
                errors.append(f"network request (the page must need none): {url}")
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            entry = p["entry"]
            errors.append(f"log ({entry.get('source')}): {entry.get('text')} {entry.get('url', '')}")
    return errors


def decode_png(data):
    """(width, height, rows of RGB triples) of an 8-bit RGB or RGBA PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise Failure("the screenshot is not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                raise Failure(f"unexpected PNG format (depth {depth}, colour type {colour})")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(bytes(line) if channels == 3 else bytes(
            v for k, v in enumerate(line) if k % 4 != 3))
        prev = line
    return width, height, rows


def pixel(rows, x, y):
    r = rows[y]
    return tuple(r[3 * x:3 * x + 3])


def is_tool(rgb):
    return all(abs(a - b) <= COLOUR_TOL for a, b in zip(rgb, TOOL_COLOUR))


def project(view, proj, p):
    """NDC of world point p by column-major 4x4 matrices (three.js `elements`)."""
    def mul(m, v):
        return [sum(m[c * 4 + r] * v[c] for c in range(4)) for r in range(4)]
    clip = mul(proj, mul(view, [p[0], p[1], p[2], 1.0]))
    if clip[3] <= 0:
        raise Failure(f"the tool {p} is behind the page's camera")
    return clip[0] / clip[3], clip[1] / clip[3]


def csv_tool_at(run_csv, t):
    """The tool position (m) of the run.csv row at time t (cm in the file)."""
    with open(run_csv, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        it, ix, iy, iz = (header.index(c) for c in ("t", "x", "y", "z"))
        best = None
        for row in reader:
            dt = abs(float(row[it]) - t)
            if best is None or dt < best[0]:
                best = (dt, [float(row[ix]) / 100, float(row[iy]) / 100, float(row[iz]) / 100])
    if best is None or best[0] > 1e-6:
        raise Failure(f"run.csv has no row at t = {t}")
    return best[1]


def shoot(browser, session, url):
    """Loads url; returns (the page's exported state, PNG bytes, console errors)."""
    browser.events.clear()
    browser.send("Page.navigate", {"url": url}, session)
    browser.wait_event("Page.loadEventFired")
    state = None
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline:
        r = browser.send("Runtime.evaluate", {
            "expression": "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() =>"
                          " r(window.cgaView && window.cgaView.ready ? JSON.stringify(window.cgaView)"
                          " : ''))))",
            "awaitPromise": True, "returnByValue": True}, session)
        value = r.get("result", {}).get("value")
        if value:
            state = json.loads(value)
            break
        time.sleep(0.1)
    shot = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png"}, session)["data"])
    errors = console_errors(browser.events)
    if state is None:
        errors.append("the page never reported itself ready (window.cgaView.ready)")
    return state, shot, errors


def check_frame(name, state, png, run_csv):
    """The tool pixel check of one screenshot; returns the tool's pixel and the decoded rows."""
    if "view" not in state:
        raise Failure(f"{name}: the page drew no 3-D view (no WebGL?)")
    width, height, rows = decode_png(png)
    p = csv_tool_at(run_csv, state["frameTime"])
    drift = max(abs(a - b) for a, b in zip(p, state["tool"]))
    if drift > 2e-5:
        raise Failure(f"{name}: the page's tool {state['tool']} is not run.csv's {p} (by {drift} m)")
    nx, ny = project(state["view"], state["projection"], p)
    left, top, w, h = state["canvas"]
    px, py = left + (nx + 1) / 2 * w, top + (1 - ny) / 2 * h
    xi, yi = int(round(px)), int(round(py))
    if not (0 <= xi < width and 0 <= yi < height):
        raise Failure(f"{name}: the tool projects outside the screenshot ({px:.1f}, {py:.1f})")
    rgb = pixel(rows, xi, yi)
    if not is_tool(rgb):
        raise Failure(f"{name}: the pixel at the projected tool ({xi}, {yi}) is {rgb}, "
                      f"not the tool's colour {TOOL_COLOUR}")
    # the tool's dot: the tool-coloured pixels connected to that one
    blob, todo, seen = [], [(xi, yi)], {(xi, yi)}
    while todo and len(blob) < 20000:
        x, y = todo.pop()
        blob.append((x, y))
        for q in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            if q not in seen and 0 <= q[0] < width and 0 <= q[1] < height and is_tool(pixel(rows, *q)):
                seen.add(q)
                todo.append(q)
    cx = sum(x for x, _ in blob) / len(blob)
    cy = sum(y for _, y in blob) / len(blob)
    off = ((cx - px) ** 2 + (cy - py) ** 2) ** 0.5
    print(f"{name}: t = {state['frameTime']} s, tool {[round(v, 5) for v in p]} m -> pixel "
          f"({px:.1f}, {py:.1f}) of colour {rgb}, in a dot of {len(blob)} tool-coloured pixels "
          f"centred {off:.2f} px away")
    if len(blob) >= 20000:
        raise Failure(f"{name}: the tool's colour covers the view around the tool, not a dot")
    if off > 2.0:
        raise Failure(f"{name}: the tool's dot is centred {off:.1f} px from the projected tool")
    return (px, py), rows, state["canvas"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--screenshots", help="folder for view_t0.png and view_t5.png (default: RUN_DIR)")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    args = ap.parse_args()
    page = os.path.abspath(os.path.join(args.run_dir, "view.html"))
    run_csv = os.path.join(args.run_dir, "run.csv")
    for f in (page, run_csv):
        if not os.path.isfile(f):
            raise Failure(f"{f} is missing: run `cga-arm simulate --out {args.run_dir}` first")
    shots = args.screenshots or args.run_dir
    os.makedirs(shots, exist_ok=True)
    size = os.path.getsize(page)
    print(f"{page}: {size / 1e6:.2f} MB")
    if size >= 5e6:
        raise Failure(f"view.html is {size / 1e6:.2f} MB, not under 5 MB")
    with tempfile.TemporaryDirectory(prefix="cga-view-chromium-") as profile:
        browser = Browser(args.chromium, profile)
        try:
            target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
            session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                browser.send(domain + ".enable", {}, session)
            browser.send("Emulation.setDeviceMetricsOverride", {
                "width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False}, session)
            frames = []
            for t in (0, 5):
                state, png, errors = shoot(browser, session, f"file://{page}?t={t}")
                if errors:
                    raise Failure(f"t = {t}: the page logged errors:\n  " + "\n  ".join(errors))
                out = os.path.join(shots, f"view_t{t}.png")
                with open(out, "wb") as f:
                    f.write(png)
                print(f"wrote {out}")
                frames.append(check_frame(f"t = {t} s", state, png, run_csv))
            # the controls: Play advances the time, the timeline seeks, no error meanwhile
            browser.events.clear()
            played = browser.send("Runtime.evaluate", {
                "expression": "new Promise(r => { const t0 = window.cgaView.t;"
                              " document.getElementById('play').click();"
                              " setTimeout(() => { const t1 = window.cgaView.t;"
                              " document.getElementById('play').click();"
                              " const s = document.getElementById('timeline');"
                              " s.value = '0'; s.dispatchEvent(new Event('input'));"
                              " requestAnimationFrame(() => requestAnimationFrame(() =>"
                              " r([t0, t1, window.cgaView.t]))); }, 600); })",
                "awaitPromise": True, "returnByValue": True}, session)["result"]["value"]
            errors = console_errors(browser.events)
            print(f"Play for 0.6 s: t {played[0]:.3f} -> {played[1]:.3f} s; timeline to 0: t = {played[2]:.3f} s")
            if errors:
                raise Failure("the controls logged errors:\n  " + "\n  ".join(errors))
            if not (played[1] > played[0] + 0.1 and played[2] == 0):
                raise Failure(f"Play or the timeline did not move the time: {played}")
        finally:
            browser.close()
    (p0, rows0, canvas), (p5, rows5, _) = frames
    left, top, w, h = (int(round(v)) for v in canvas)
    changed = sum(1 for y in range(top, min(top + h, len(rows0))) for x in range(left, left + w)
                  if max(abs(a - b) for a, b in zip(pixel(rows0, x, y), pixel(rows5, x, y))) > 24)
    moved = ((p0[0] - p5[0]) ** 2 + (p0[1] - p5[1]) ** 2) ** 0.5
    print(f"t = 0 vs t = 5 s: {changed} pixels of the 3-D view differ; the tool moved {moved:.1f} px")
    if changed < 200 or moved < 2:
        raise Failure("the frames at t = 0 and t = 5 s do not differ: the robot did not move")
    print("view.html: browser test passed")


if __name__ == "__main__":
    try:
        main()
    except Failure as e:
        print(f"view.html browser test FAILED: {e}", file=sys.stderr)
        sys.exit(1)
