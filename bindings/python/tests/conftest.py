"""Shared paths for the pytest suite."""

from __future__ import annotations

from pathlib import Path

import pytest

#: the repository root (bindings/python/tests -> ../../..)
ROOT = Path(__file__).resolve().parents[3]
SCENES = ROOT / "fixtures" / "scenes"
BAD = ROOT / "fixtures" / "bad"
PYROBOSIM = ROOT / "fixtures" / "pyrobosim"


@pytest.fixture(scope="session")
def root() -> Path:
    """The repository root."""
    return ROOT
