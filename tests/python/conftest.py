"""Shared pytest helpers: a registry of the largest relative errors against Pinocchio,
printed in the terminal summary (so that scripts/test.sh logs them)."""

from __future__ import annotations

from typing import Dict, Tuple

import pytest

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
