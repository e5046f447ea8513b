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


# --------------------------------------------------------------------------------------------
# The slow tests: LibreOffice, SIGKILL, hypothesis at full size, the installed command run per
# case.  They carry the marker ``slow``; ``make test`` runs everything, ``make test-fast`` the
# rest (``-m "not slow"``).  A test may also be marked by hand with ``@pytest.mark.slow``.
# --------------------------------------------------------------------------------------------
SLOW_MODULES = {"test_libreoffice.py", "test_kill.py", "test_lo_extension.py", "test_calculators.py"}
SLOW_NAME_PARTS = ("libreoffice", "soffice", "installed_command", "concurrent")
# Tests of more than about 2 s (measured with --durations on a quiet 2-core machine), as
# module::function (every case) or module::function[id] (one case).  The fast subset keeps one of
# each kind: the CLI error catalogue (the recalc one writes a workbook per case), one change of
# each stale-flag test through the ``formulas`` package (it recalculates the whole workbook, about
# 3 s a case), the other recalc and study tests.
SLOW_TESTS = {
    "test_errors_catalogue.py::test_recalc", "test_batch.py::test_cli_exit_codes",
    "test_stale_flag.py::test_formulas_flag_clear_after_the_next_run",
    "test_stale_flag.py::test_formulas_same_value_does_not_count",
    "test_stale_flag.py::test_failed_run_shows_its_error_not_the_flag",
    *(f"test_stale_flag.py::test_formulas_flag_set_by_a_change[{case}-]" for case in (
        "assumption", "choice", "unknown cleared", "table cell", "two table cells swapped",
        "table cell cleared", "table policy")),
    "test_lookups.py::test_cli_cff_nodes",
    "test_studies.py::test_cli_tables_are_readable",
    "test_sensitivity_doc.py::test_the_table_is_current",
    "test_recalc.py::test_make_run_prints_the_range_of_solve",
    "test_cruise_cli.py::test_cruise_study_json_and_png",
}


def _is_slow(item) -> bool:
    if item.path.name in SLOW_MODULES:
        return True
    if {f"{item.path.name}::{getattr(item, 'originalname', item.name)}", f"{item.path.name}::{item.name}"} & SLOW_TESTS:
        return True
    name = item.name.lower()
    if any(part in name for part in SLOW_NAME_PARTS):
        return True
    func = getattr(item, "obj", None)
    return bool(getattr(func, "is_hypothesis_test", False))


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _is_slow(item) and "slow" not in item.keywords:
            item.add_marker(pytest.mark.slow)
