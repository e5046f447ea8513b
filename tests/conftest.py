"""Fixtures shared by the test modules."""
from __future__ import annotations

from pathlib import Path

import pytest

from engine import build


@pytest.fixture(scope="session")
def fresh_book(tmp_path_factory) -> Path:
    """A workbook freshly built from workbook/tables and the layout, in a temporary folder.

    Read-only by convention: a test that edits a workbook copies this one first.
    """
    path = tmp_path_factory.mktemp("fresh") / "aircraft.xlsx"
    assert build.main(["-o", str(path)]) == 0
    return path
