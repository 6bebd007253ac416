"""The report's 3D viewer (issue #34) in a real headless browser (Debian's chromium over
the DevTools protocol): the report of a small campaign loads with no console error and no
network request; clicking a cell of the map starts its best behaviour (the frame counter
advances, the canvas changes between two screenshots); the series cursor follows the
animation; scrubbing moves the frame; the comparison report plays the same cell of both
runs in step. Screenshots go to ``test-artifacts/report_motion*.png``.

Only the ``wsm`` binary is used (no Python extension), so this runs in any venv with
pytest and websocket-client.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest
import websocket  # websocket-client

from conftest import wsm_command

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "test-artifacts"


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("no chromium on PATH (scripts/test.sh installs Debian's `chromium` as root)")


def wsm(*args: str) -> None:
    subprocess.run([*wsm_command(), *args], cwd=ROOT, check=True, timeout=3600,
                   stdout=subprocess.DEVNULL)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """Scenario B on a 2 x 2 grid with a short timeline: the seed behaviour of every
    morphology (4 evaluations), then the 4 elites replayed for their motions."""
    chromium()
    reuse = os.environ.get("WSM_MOTION_RUN")  # a run directory made by this same command
    if reuse:
        return Path(reuse)
    out = tmp_path_factory.mktemp("motion") / "run"
    wsm("campaign", str(ROOT / "assets" / "scenario_b.toml"),
        "--set", "population.heights={min=1.60,max=1.85,count=2}",
        "--set", "population.bmis={min=20,max=28,count=2}",
        "--set", "timeline.hold=0.5", "--set", "timeline.transfer=0.5",
        "--set", "campaign.record=[]",
        "--evaluations", "4", "--out", str(out), "--quiet")
    return out


class Browser:
    """A headless chromium page over the DevTools protocol, recording console errors,
    exceptions and network requests."""

    def __init__(self) -> None:
        self.profile = tempfile.mkdtemp(prefix="wsm-chromium-")
        self.proc = subprocess.Popen(
            [chromium(), "--headless=new", "--no-sandbox", "--disable-gpu",
             "--no-first-run", "--disable-extensions", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--window-size=1280,1000",
             "--remote-debugging-port=0", f"--user-data-dir={self.profile}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = Path(self.profile) / "DevToolsActivePort"
        for _ in range(300):
            if port_file.exists() and port_file.read_text().strip():
                break
            time.sleep(0.1)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list") as r:
            pages = [t for t in json.load(r) if t["type"] == "page"]
        self.ws = websocket.create_connection(pages[0]["webSocketDebuggerUrl"], timeout=60,
                                             suppress_origin=True)
        self.next_id = 0
        self.events: list = []
        for domain in ("Runtime", "Log", "Network", "Page"):
            self.call(f"{domain}.enable")

    def call(self, method: str, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                assert "error" not in msg, (method, msg)
                return msg.get("result", {})
            self.events.append(msg)

    def wait_for(self, method: str, timeout: float = 30.0) -> None:
        end = time.time() + timeout
        while not any(e.get("method") == method for e in self.events):
            assert time.time() < end, f"no {method}"
            self.events.append(json.loads(self.ws.recv()))

    def js(self, expr: str):
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True,
                      awaitPromise=True)
        assert "exceptionDetails" not in r, r
        return r["result"].get("value")

    def errors(self) -> list:
        return [e for e in self.events
                if e.get("method") == "Runtime.exceptionThrown"
                or (e.get("method") == "Runtime.consoleAPICalled"
                    and e["params"]["type"] in ("error", "assert"))
                or (e.get("method") == "Log.entryAdded"
                    and e["params"]["entry"]["level"] == "error")]

    def open(self, page: Path) -> None:
        self.call("Page.navigate", url=page.as_uri())
        self.wait_for("Page.loadEventFired")
        time.sleep(0.3)

    def click(self, selector: str) -> None:
        self.js(f"document.querySelector('{selector}').scrollIntoView({{block: 'center'}})")
        box = self.js(f"""(() => {{ const r = document.querySelector('{selector}')
            .getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }})()""")
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", type=kind, x=box[0], y=box[1],
                      button="left", clickCount=1)

    def shot(self, selector: str) -> bytes:
        r = self.js(f"""(() => {{ const r = document.querySelector('{selector}')
            .getBoundingClientRect(); return [r.x + window.scrollX, r.y + window.scrollY,
            r.width, r.height]; }})()""")
        s = self.call("Page.captureScreenshot", format="png", captureBeyondViewport=True,
                      clip={"x": r[0], "y": r[1], "width": r[2], "height": r[3], "scale": 1})
        return base64.b64decode(s["data"])

    def close(self) -> None:
        self.ws.close()
        self.proc.kill()
        self.proc.wait()
        shutil.rmtree(self.profile, ignore_errors=True)


def test_clicking_a_cell_plays_its_best_behaviour(run_dir):
    report = run_dir / "report.html"
    assert (run_dir / "motions.json.gz").is_file()
    archive = json.loads((run_dir / "archive.json").read_text())
    b = Browser()
    try:
        b.open(report)
        assert b.errors() == []
        requests = [e["params"]["request"]["url"] for e in b.events
                    if e.get("method") == "Network.requestWillBeSent"]
        assert requests and all(u == report.as_uri() for u in requests), requests
        assert b.js("document.getElementById('motion-frame').textContent") == "frame – / –"
        assert b.js("window.wsmMotion.playing") is False
        # Every evaluated cell has a motion.
        cells = b.js("Object.keys(JSON.parse(document.getElementById('wsm-motion-data')"
                     ".textContent).runs[0].data.cells).map(Number).sort()")
        evaluated = [i for i, m in enumerate(archive["morphologies"])
                     if m["status"] != "not_evaluated"]
        assert cells == evaluated and len(cells) == 4
        b.click('#suitability-map .cell[data-index="3"]')
        time.sleep(1.0)
        assert b.js("window.wsmMotion.playing") is True
        assert b.js("window.wsmMotion.index") == 3
        f1 = b.js("window.wsmMotion.frame")
        c1 = b.js("Number(document.getElementById('motion-series').dataset.cursorT)")
        s1 = b.shot(".motion-canvas")
        time.sleep(0.8)
        f2 = b.js("window.wsmMotion.frame")
        c2 = b.js("Number(document.getElementById('motion-series').dataset.cursorT)")
        s2 = b.shot(".motion-canvas")
        assert f2 > f1, (f1, f2)
        assert s1 != s2, "the canvas did not change"
        text = b.js("document.getElementById('motion-frame').textContent")
        assert text.startswith("frame ") and text.endswith(f"/ {b.js('window.wsmMotion.frames')}")
        assert b.js("document.getElementById('motion-phase').textContent").startswith("phase: ")
        # The series cursor follows the clock, and is drawn where the clock says.
        assert c2 > c1 > 0, (c1, c2)
        b.click("#motion-play")  # pause
        assert b.js("window.wsmMotion.playing") is False
        t = b.js("window.wsmMotion.t")
        assert abs(b.js("Number(document.getElementById('motion-series').dataset.cursorT)")
                   - t) < 1e-3
        red = b.js(f"""(() => {{
            const c = document.getElementById('motion-series'), g = c.getContext('2d');
            const pw = c.width / 4, x0 = 34, x1 = pw - 8, d = window.wsmMotion.duration;
            const x = Math.round(x0 + (x1 - x0) * {t} / d), y = Math.round(c.height / 2);
            const p = g.getImageData(x - 1, y, 3, 1).data;
            return [p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]]; }})()""")
        assert any(red[i] > 180 and red[i + 1] < 90 and red[i + 2] < 90 for i in (0, 3, 6)), red
        # Scrubbing to the middle shows the middle frame.
        b.js("""(() => { const s = document.getElementById('motion-scrub'); s.value = 500;
            s.dispatchEvent(new Event('input')); })()""")
        n = b.js("window.wsmMotion.frames")
        assert abs(b.js("window.wsmMotion.frame") - (n - 1) / 2) <= 1.5
        b.click('button[data-preset="side"]')
        assert b.errors() == []
        ARTIFACTS.mkdir(exist_ok=True)
        (ARTIFACTS / "report_motion_view.png").write_bytes(b.shot("#motion"))
    finally:
        b.close()


def test_the_comparison_plays_both_runs_in_step(run_dir, tmp_path):
    out = tmp_path / "cmp.html"
    wsm("report", str(run_dir), str(run_dir), "--out", str(out))
    b = Browser()
    try:
        b.open(out)
        assert b.errors() == []
        assert b.js("document.querySelectorAll('.motion-canvas').length") == 2
        b.click('#map-B .cell[data-index="1"]')
        time.sleep(1.0)
        loaded = b.js("window.wsmMotion.views.map(v => v.cell ? v.cell.index : null)")
        assert loaded == [1, 1]
        assert b.js("window.wsmMotion.playing") is True
        t1 = b.js("window.wsmMotion.t")
        time.sleep(0.5)
        assert b.js("window.wsmMotion.t") > t1
        # The same run twice, one clock: both views show the same picture, not a blank one.
        b.click("#motion-play")
        pics = b.js("Array.from(document.querySelectorAll('.motion-canvas'))"
                    ".map(c => c.toDataURL())")
        assert pics[0] == pics[1]
        blank = b.js("""(() => { const c = document.createElement('canvas');
            c.width = 540; c.height = 480; return c.toDataURL(); })()""")
        assert pics[0] != blank
        ARTIFACTS.mkdir(exist_ok=True)
        (ARTIFACTS / "report_motion_comparison.png").write_bytes(b.shot("#motion"))
        assert b.errors() == []
    finally:
        b.close()
