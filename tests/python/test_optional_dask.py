"""Dask stays optional: with `dask` and `distributed` not importable, `import wsm` and
`wsm.distributed` still import, a local evaluation runs, and `python -m wsm campaign`
stops before anything is written, saying what to install."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

#: Makes `import dask` and `import distributed` raise ImportError in the child.
NO_DASK = "import sys; sys.modules['dask'] = None; sys.modules['distributed'] = None; "


def _python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", NO_DASK + code], capture_output=True,
                          text=True, timeout=600)


def test_wsm_imports_and_evaluates_without_dask():
    r = _python(
        "import numpy as np, wsm, wsm.distributed\n"
        "s = wsm.Scenario.from_toml('scenario_b')\n"
        "g = np.full((1, 10), 0.5)\n"
        "r = wsm.evaluate_batch(s, g, np.array([0]), threads=1)\n"
        "print(len(r), 'distributed' in sys.modules and sys.modules['distributed'])\n"
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["1", "None"], r.stdout


def test_the_dask_front_end_says_what_to_install(tmp_path: Path):
    out = tmp_path / "run"
    r = _python(
        "import runpy\n"
        f"sys.argv = ['wsm', 'campaign', 'scenario_b', '--local-cluster', '1', '--out', "
        f"{str(out)!r}]\n"
        "runpy.run_module('wsm', run_name='__main__')\n"
    )
    assert r.returncode != 0
    assert "pip install 'wsm[dask]'" in r.stderr, r.stderr
    assert not out.exists(), "nothing is written before the cluster exists"
