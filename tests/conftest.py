"""Shared fixtures and the golden-file switch.

Golden files (emitted ASTs, VRML, X3D) are compared exactly. To rewrite them after an
intended change, run ``python -m pytest --update-golden`` and review the diff.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

# Caches of this test run's own (the parse cache and the check results, inherited by
# every `vhc` a test starts): nothing a user's earlier runs stored answers for the code
# under test, and a test that breaks a stage on purpose is never answered from a hit.
os.environ["VHC_CACHE_DIR"] = _CACHE = tempfile.mkdtemp(prefix="vhc-test-cache-")
atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", help="rewrite golden files instead of comparing")


@pytest.fixture
def update_golden(request) -> bool:
    return request.config.getoption("--update-golden")


def example_files() -> list[Path]:
    """Every stdlib and example module: all are checked in CI."""
    return sorted((ROOT / "stdlib").rglob("*.vh")) + sorted((ROOT / "examples").rglob("*.vh"))
