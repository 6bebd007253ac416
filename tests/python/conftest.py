"""Shared pytest helpers: the short scenario of the plumbing tests and the one small
campaign several modules compare against (computed once per session), a registry of the
largest relative errors against Pinocchio, printed in the terminal summary (so that
scripts/test.sh logs them), and the ``full`` marker of the full test tier."""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Dict, List, Tuple

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Scenario B with a 3.4 s activity on a 2 x 2 grid (heights 1.60, 1.85 m; BMIs 20, 28),
#: no recordings (tests/scenarios/short_b.toml; tests/it/short.rs checks it against B).
SHORT_B = ROOT / "tests" / "scenarios" / "short_b.toml"
#: MTME with small batches, so that a 12-evaluation campaign has an initialisation batch
#: and two variation batches (bandit, tournaments, mutations), not one truncated batch.
SMALL_MTME = {"algorithm": "mtme", "batch_size": 4, "init_batch_size": 4}
SMALL_BUDGET, SMALL_SEED = 12, 7


def rust_command(env: str, target: List[str]) -> List[str]:
    """The command line of a binary of the Rust workspace: the path in the environment
    variable ``env`` (scripts/test.sh sets it to the binary its `cargo test` built, so that
    nothing is compiled again), else ``cargo run --release`` of ``target``."""
    path = os.environ.get(env)
    if path:
        assert Path(path).is_file(), f"{env}={path}: no such file"
        return [path]
    cargo = shutil.which("cargo")
    assert cargo, f"cargo is needed to build {' '.join(target)} (or set {env})"
    return [cargo, "run", "--release", "--locked", "--quiet", *target, "--"]


def wsm_command() -> List[str]:
    """The `wsm` command-line tool: $WSM_BIN, else `cargo run --release --bin wsm --`."""
    return rust_command("WSM_BIN", ["--bin", "wsm"])


def pytest_addoption(parser):
    parser.addoption("--full", action="store_true", default=False,
                     help="also run the tests marked `full` (the full tier of scripts/test.sh)")


def pytest_configure(config):
    config.addinivalue_line("markers", "full: a long study, run by `scripts/test.sh --full`")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--full"):
        return
    skip = pytest.mark.skip(reason="full tier: run with --full (scripts/test.sh --full)")
    for item in items:
        if "full" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def small_scenario():
    """The short scenario without the seed behaviours that every campaign evaluates first
    (so that the batches are the optimiser's; see test_api's test_seeds_are_asked_first)."""
    import wsm

    d = wsm.Scenario.from_toml(SHORT_B).to_dict()
    d["search"]["seeds"] = []
    return wsm.Scenario.from_dict(d)


@pytest.fixture(scope="session")
def small_campaign(small_scenario):
    """``run_campaign`` of SMALL_MTME on the small scenario (12 evaluations, seed 7), in
    memory: the campaign that ask/tell, the archive and Dask are compared against."""
    import wsm

    return wsm.run_campaign(small_scenario, SMALL_MTME, SMALL_BUDGET, SMALL_SEED,
                            progress=False)

# quantity -> (max relative error, where)
MAX_REL_ERRORS: Dict[str, Tuple[float, str]] = {}


def record_error(quantity: str, err: float, where: str) -> None:
    """Keeps the largest relative error seen for ``quantity``."""
    best = MAX_REL_ERRORS.get(quantity)
    if best is None or err > best[0]:
        MAX_REL_ERRORS[quantity] = (err, where)


@pytest.fixture
def errors():
    """The ``record_error`` function."""
    return record_error


def pytest_terminal_summary(terminalreporter, exitstatus, config):  # noqa: ARG001
    if not MAX_REL_ERRORS:
        return
    tr = terminalreporter
    tr.section("max relative errors vs Pinocchio (||ours - pin|| / ||pin||)")
    for q, (err, where) in sorted(MAX_REL_ERRORS.items()):
        tr.write_line(f"{q:<28s} {err:9.2e}   ({where})")
