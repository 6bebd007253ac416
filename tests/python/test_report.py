"""The campaign report (``report.html``) in a real headless browser (Debian's chromium,
driven over the DevTools protocol): it loads with no console error and no network
request, its map has one cell per morphology with the right colour class, hovering a cell
shows that morphology's numbers, and the curves and parameter maps are there. A screenshot
is written to ``test-artifacts/report.png``.
"""

from __future__ import annotations

import base64
import json
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest
import websocket  # websocket-client

import wsm
from conftest import wsm_command

ROOT = Path(__file__).resolve().parents[2]
SHORT_B = ROOT / "tests" / "scenarios" / "short_b.toml"
ARTIFACTS = ROOT / "test-artifacts"


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    # scripts/test.sh installs Debian's chromium when it runs as root; elsewhere the
    # browser test cannot run (the report's structure is still tested by tests/it/campaign.rs).
    pytest.skip("no chromium on PATH (scripts/test.sh installs Debian's `chromium` as root)")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A real campaign by the CLI: the short scenario (scenario B's workstation, a 3.4 s
    activity, a 2 x 2 grid), its seed behaviour on every morphology (4 evaluations) and the
    recording of the middle morphology's best one."""
    base = tmp_path_factory.mktemp("report")
    d = wsm.Scenario.from_toml(SHORT_B).to_dict()
    d["campaign"]["record"] = ["middle"]
    scen = base / "small_b.toml"
    scen.write_text(wsm.Scenario.from_dict(d).to_toml())
    out = base / "run"
    subprocess.run([*wsm_command(), "campaign", str(scen), "--evaluations", "4", "--out", str(out),
                    "--quiet"], cwd=ROOT, check=True, timeout=3600,
                   stdout=subprocess.DEVNULL)
    return out


class Browser:
    """A headless chromium page over the DevTools protocol, recording console errors,
    exceptions and network requests."""

    def __init__(self) -> None:
        self.profile = tempfile.mkdtemp(prefix="wsm-chromium-")
        self.proc = subprocess.Popen(
            [chromium(), "--headless=new", "--no-sandbox", "--disable-gpu",
             "--no-first-run", "--disable-extensions", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--window-size=1200,1600",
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
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True)
        assert "exceptionDetails" not in r, r
        return r["result"].get("value")

    def close(self) -> None:
        self.ws.close()
        self.proc.kill()
        self.proc.wait()
        shutil.rmtree(self.profile, ignore_errors=True)


def test_the_report_in_a_browser(run_dir):
    report = run_dir / "report.html"
    assert report.is_file()
    archive = json.loads((run_dir / "archive.json").read_text())
    morphs = archive["morphologies"]
    b = Browser()
    try:
        b.call("Page.navigate", url=report.as_uri())
        b.wait_for("Page.loadEventFired")
        time.sleep(0.3)
        # No console error, no uncaught exception, no request but the file itself.
        errors = [e for e in b.events
                  if e.get("method") == "Runtime.exceptionThrown"
                  or (e.get("method") == "Runtime.consoleAPICalled"
                      and e["params"]["type"] in ("error", "assert"))
                  or (e.get("method") == "Log.entryAdded"
                      and e["params"]["entry"]["level"] == "error")]
        assert errors == []
        requests = [e["params"]["request"]["url"] for e in b.events
                    if e.get("method") == "Network.requestWillBeSent"]
        assert requests and all(u == report.as_uri() for u in requests), requests
        # One cell per morphology, coloured by its verdict.
        cells = b.js("""Array.from(document.querySelectorAll('#suitability-map .cell'))
            .map(c => [c.getAttribute('class'), Number(c.dataset.height),
                       Number(c.dataset.bmi), c.getAttribute('fill')])""")
        assert len(cells) == len(morphs) == 4
        for (cls, h, bmi, fill), m in zip(cells, morphs):
            assert cls.split() == ["cell", m["status"].replace("_", "-")]
            assert (h, bmi) == (m["height_m"], m["bmi"])
            assert fill.startswith("#") and len(fill) == 7
        # Hovering a cell shows its morphology's numbers.
        for i, m in enumerate(morphs):
            box = b.js(f"""(() => {{ const r = document.querySelectorAll('.cell')[{i}]
                .getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }})()""")
            b.call("Input.dispatchMouseEvent", type="mouseMoved", x=box[0], y=box[1])
            text = b.js("document.getElementById('details').innerText")
            assert m["status"] in text
            assert str(round(m["f_suit"] * 1e4) / 1e4).rstrip("0").rstrip(".") in text
            for name in archive["parameter_names"]:
                assert name in text
        # Curves, parameter maps, workstation views, recordings.
        assert b.js("document.querySelectorAll('#fail-rate polyline').length") == 1
        assert b.js("document.querySelectorAll('#mean-f-suit polyline').length") == 1
        assert b.js("document.querySelectorAll('.parameter-map').length") == 10
        assert b.js("document.querySelectorAll('#workstation svg .hole').length") == 4
        links = b.js("Array.from(document.querySelectorAll('#recordings a'))"
                     ".map(a => a.getAttribute('href'))")
        assert links == ["best_middle.mcap"] and (run_dir / links[0]).is_file()
        for plot in ("back-flexion", "com-margin", "lumbar", "reba"):
            n = b.js(f"document.querySelectorAll('#best_middle-{plot} polyline').length")
            assert n == 1, plot
        summary = b.js("document.getElementById('summary').innerText")
        n_suit = sum(m["status"] == "suitable" for m in morphs)
        assert f"{n_suit} of 4" in summary
        ARTIFACTS.mkdir(exist_ok=True)
        shot = b.call("Page.captureScreenshot", format="png", captureBeyondViewport=True)
        png = base64.b64decode(shot["data"])
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        (ARTIFACTS / "report.png").write_bytes(png)
    finally:
        b.close()


def test_write_report_elsewhere(run_dir, tmp_path):
    """``wsm.write_report`` (and ``wsm report``) write the same page anywhere; the
    recording is still linked and nothing is fetched from outside."""
    out = tmp_path / "elsewhere.html"
    assert wsm.write_report(run_dir, out) == str(out)
    html = out.read_text()
    assert html.count('<rect class="cell ') == 4
    assert "best_middle.mcap" in html
    assert "http://" not in html.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in html
    cli = tmp_path / "cli.html"
    subprocess.run([*wsm_command(), "report", str(run_dir), "--out", str(cli)], cwd=ROOT, check=True,
                   timeout=3600, stdout=subprocess.DEVNULL)
    assert cli.read_text() == html
    with pytest.raises(ValueError, match="archive.json"):
        wsm.write_report(tmp_path / "no_such_run")
