"""The writer contract (issue 11, section 3): a run is one cell patch.

* ``tripfuel recalc BOOK --print-patch`` prints the patch as JSON, writes nothing, exits as recalc;
* the patch holds every output cell, the check column, status, run time, warnings, each step log
  (cleared over the extent the last run recorded) and the new extents as defined names;
* an input error gives the cleared outputs and the message; a name pointing elsewhere, nothing;
* engine.recalc.plan is the same as a Python function.
"""
from __future__ import annotations

import shutil

import pytest

from engine import layout, recalc, run
from engine.patch import CellPatch
from recalc_util import run_cli, set_named

import openpyxl

# the run's message: status_out (Input!B2) is the stale-flag formula that shows it (issue 13)
STATUS = (layout.FIELD_BY_NAME["run_status_out"].sheet, layout.FIELD_BY_NAME["run_status_out"].cell)


@pytest.fixture
def book(fresh_book, tmp_path):
    p = tmp_path / "aircraft.xlsx"
    shutil.copy(fresh_book, p)
    return p


def test_print_patch_writes_nothing_and_holds_the_run(book):
    before = book.read_bytes()
    rc, out, err = run_cli("recalc", book, "--print-patch")
    assert rc == 0, err
    assert book.read_bytes() == before
    patch = CellPatch.from_json(out)
    assert CellPatch.from_json(patch.to_json()) == patch        # JSON round trip
    cells = patch.cells()
    owned = {(f.sheet, f.cell) for f in layout.OUTPUT_FIELDS if f.name != "status_out"} | set(layout.RUN_STATE_CELLS)
    assert owned <= set(cells)                                   # every output, check, status, time, warnings
    r = run.solve(*_model(book))
    assert cells[("Input", "D20")] == pytest.approx(r.result.range_nm, abs=0.005)   # range_out, nm
    assert cells[("Input", "E20")] == pytest.approx(r.check.range_nm, abs=0.005)    # range_check, nm
    assert str(cells[STATUS]).startswith("OK: fuel + payload solved")
    assert {c.sheet for c in patch.clears} == set(layout.MACRO_SHEETS)
    assert all((c.anchor, c.cols, c.rows) == ("A30", 1, 1) for c in patch.clears)   # a fresh build's extent
    for m in layout.MACRO_SHEETS:
        assert patch.names[layout.log_last_name(m)].startswith(f"{m}!$A$30:$")
    written = {(w.sheet, w.cell) for w in patch.writes}
    assert written <= owned | {(m, c) for m in layout.MACRO_SHEETS for c in _log_cells()}
    styles = {w.style for w in patch.writes}
    assert {"header", "section"} <= styles and styles <= set(layout.OWNED_STYLES) | {""}


def _model(book):
    from engine import model
    m = model.load(book)
    return m.aircraft, m.inputs, m.refs


def _log_cells():
    return {f"{layout.col_letter(c)}{r}" for r in range(layout.LOG_ROW, layout.LOG_ROW + layout.LOG_MAX_ROWS)
            for c in range(1, layout.LOG_COLS + 1)}


def test_plan_of_an_input_error_clears_the_outputs(book):
    set_named(book, cruise_mach=5.0)     # above the bound 0.9 of cruise_mach
    patch, code, message = recalc.plan(book)
    assert code == 2 and "Input!D8" in message
    cells = patch.cells()
    assert cells[STATUS].startswith("ERROR: ") and "Input!D8" in cells[STATUS]
    for f in layout.OUTPUT_FIELDS:
        if f.name not in ("status_out", "runtime_out"):
            assert cells[(f.sheet, f.cell)] is None, f.name
    rc, out, err = run_cli("recalc", book, "--print-patch")
    assert rc == 2 and "Input!D8" in err
    printed = CellPatch.from_json(out).cells()
    printed.pop(("Input", "J21")), cells.pop(("Input", "J21"))   # the run time differs
    assert printed == cells


def test_a_name_pointing_elsewhere_gives_an_empty_patch(book):
    wb = openpyxl.load_workbook(book)
    wb.defined_names["trip_fuel_out"].attr_text = "Input!$C$14"     # onto the OEW input
    wb.save(book)
    patch, code, message = recalc.plan(book)
    assert not patch and code == 2
    assert "trip_fuel_out" in message and "Input!C14" in message
    rc, out, err = run_cli("recalc", book, "--print-patch")
    assert rc == 2 and not CellPatch.from_json(out) and "trip_fuel_out" in err


def test_the_owned_declarations_agree_with_the_layout():
    """The study blocks span their sheets' columns; the style samples stand on the Input sheet, and
    those of wrapped text on the run state (never cleared by a run)."""
    assert layout.STUDY_EXTENTS["PayloadRange"][1] == layout.PAYLOAD_RANGE_COLS
    assert {s.name for s in layout.STUDY_SHEETS} == set(layout.STUDY_EXTENTS)
    assert {sheet for sheet, _cell in layout.OWNED_STYLES.values()} == {layout.INPUT_SHEET, layout.RUN_SHEET}


def test_put_takes_numpy_scalars_as_plain_values_and_refuses_the_rest(tmp_path):
    """np.float64/np.int64/np.bool_ become float/int/bool with the same value (a writer would
    otherwise write ``repr``, np.float64(...) under numpy 2); arrays, dates and non-finite numbers
    are refused with the cell named; the file writer then writes plain numbers."""
    import datetime as dt

    import numpy as np

    from engine.xlsx.sheet import cell_xml
    p = CellPatch()
    x = np.float64(2994.4491658174393)
    p.put("Input", "D24", x)
    p.put("Input", "D25", np.int64(7))
    p.put("Input", "D26", np.bool_(True))
    p.put("Input", "D27", np.float32(0.5))
    got = [w.value for w in p.writes]
    assert [type(v) for v in got] == [float, int, bool, float]
    assert got[0].hex() == float(x).hex() and got[1:] == [7, True, 0.5]
    assert cell_xml("", "D24", got[0], None) == '<c r="D24"><v>2994.4491658174393</v></c>'
    for bad in (np.array([1.0, 2.0]), [1.0], dt.date(2000, 1, 1), np.float64("nan"), float("inf")):
        with pytest.raises(ValueError, match=r"Input!D28"):
            p.put("Input", "D28", bad)
    assert len(p.writes) == 4
    assert CellPatch.from_json(p.to_json()) == p
