"""`python/wsm/_native.pyi` against the compiled module: every public name of the module
and of each of its classes is in the stub, and every name the stub declares exists at run
time (a class attribute, or for `Archive`/`BatchResult` a column served by `__getattr__`,
found through `dir()` of an instance). mypy's stubtest is not a dependency of the test
suite; this checks the same two directions for names (not signatures)."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np

import wsm
from wsm import _native

STUB = Path(wsm.__file__).with_name("_native.pyi")


def _stub_names() -> tuple[set[str], dict[str, set[str]]]:
    tree = ast.parse(STUB.read_text())
    top: set[str] = set()
    classes: dict[str, set[str]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            members = set()
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
            # Members declared on a stub-only base class (`_RecordColumns`) count too.
            for base in node.bases:
                if isinstance(base, ast.Name):
                    members |= classes.get(base.id, set())
            classes[node.name] = members
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            top.add(node.target.id)
    return {n for n in top if not n.startswith("_")}, classes


def _public(names) -> set[str]:
    return {n for n in names if not n.startswith("_")}


def _empty_batch():
    return _native.BatchResult(
        np.zeros((0, 10)), np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0, dtype=bool)
    )


# Columns `Archive.__getattr__` serves besides the record's (crates/wsm-py campaign.rs).
ARCHIVE_DYNAMIC = {"height", "bmi", "weight", "f_suit"}


def test_the_stub_lists_every_public_name_of_the_module_and_nothing_else():
    top, classes = _stub_names()
    runtime = _public(dir(_native))
    assert runtime - top == set(), "in the module, missing from _native.pyi"
    assert top - runtime == set(), "in _native.pyi, missing from the module"
    batch = _empty_batch()
    record = set(_native.METADATA)
    for name, declared in classes.items():
        if name.startswith("_"):
            continue  # a stub-only base
        cls = getattr(_native, name)
        declared = _public(declared)
        missing = declared - _public(dir(cls))
        if name == "BatchResult":
            missing = {n for n in missing if not hasattr(batch, n)}
        if name == "Archive":
            missing -= record | ARCHIVE_DYNAMIC
        assert missing == set(), f"{name}: in _native.pyi, missing at run time"
        extra = _public(dir(cls)) - declared
        if issubclass(cls, BaseException):
            extra -= _public(dir(BaseException))  # args, with_traceback, add_note
        assert extra == set(), f"{name}: at run time, missing from _native.pyi"


def test_every_column_of_the_evaluation_record_is_a_batch_and_archive_column():
    _, classes = _stub_names()
    # The record's columns (METADATA without `error`, `secondary`) are declared on both.
    record = [c for c in _native.METADATA if c not in ("error", "secondary")]
    assert "reba_continuous_mean" in record and "simulated" in record
    for cls in ("BatchResult", "Archive"):
        missing = [c for c in record if c not in classes[cls]]
        assert missing == [], f"{cls}: {missing}"
