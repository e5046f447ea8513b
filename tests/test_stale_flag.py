"""Issue 13, section 3: the cells say when they are stale, without any macro.

A run writes its message and a snapshot of what it read (every input, every table policy, a
checksum of every table grid) on the hidden RunState sheet; the status cell (status_out) is a
formula that shows the message, or "inputs changed since the last run: press Run (or make run)"
when the workbook's inputs differ from the snapshot.

* fast: the checksum the run writes equals SUMPRODUCT(grid, ROW*100+COLUMN) worked out here by
  hand on a small grid; the flag through the ``formulas`` package (Excel-style recalculation of
  the whole workbook): clear after a run, set by a changed input, a changed table cell, a changed
  policy, a formula input that gives the same value does not count, back to clear when the value
  is typed back; a workbook built before the run state still gets its message in status_out.
* slow (LibreOffice, headless, a throwaway profile, soffice ended by its pid): after a run, an
  input changed through UNO and ``calculateAll`` sets the flag; so does a table cell; the copy
  LibreOffice saved is run again (``tripfuel recalc``) and the flag is clear in LibreOffice.
"""
from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import openpyxl
import pytest

from engine import book as bookio
from engine import layout, recalc, stale

import lo_util  # noqa: E402  (tests/ is on sys.path)
import lo_uno  # noqa: E402

formulas = pytest.importorskip("formulas")

HERE = Path(__file__).resolve().parent
SYSTEM_PYTHON = lo_uno.LO_PYTHON   # LibreOffice's Python (python3-uno)
STATUS = layout.FIELD_BY_NAME["status_out"]
MESSAGE = layout.FIELD_BY_NAME["run_status_out"]
FUEL = layout.FIELD_BY_NAME["fuel_in"].cell


def _formulas_values(path: Path, cells) -> dict:
    """(sheet, cell) -> value computed by the ``formulas`` package over the whole workbook, as
    Excel recalculates it (no cached value is used)."""
    sol = formulas.ExcelModel().loads(str(path)).finish().calculate()
    by_key = {k.upper(): v for k, v in sol.items() if isinstance(k, str)}
    out = {}
    for sheet, cell in cells:
        v = by_key[f"'[{path.name}]{sheet}'!{cell}".upper()]
        v = getattr(v, "value", v)
        v = v.ravel()[0] if hasattr(v, "ravel") else v
        out[(sheet, cell)] = v.item() if hasattr(v, "item") else v
    return out


def shown_status(path: Path) -> str:
    return _formulas_values(path, [(STATUS.sheet, STATUS.cell)])[(STATUS.sheet, STATUS.cell)]


@pytest.fixture(scope="module")
def ran(tmp_path_factory, fresh_book) -> Path:
    """A fresh workbook after one `tripfuel recalc` (the Figure 3.2 defaults)."""
    p = tmp_path_factory.mktemp("stale") / "ran.xlsx"
    shutil.copyfile(fresh_book, p)
    assert recalc.recalc(p, quiet=True) == 0
    return p


def edited(src: Path, dst: Path, change) -> Path:
    wb = openpyxl.load_workbook(src)
    change(wb)
    wb.save(dst)
    return dst


def message_of(path: Path) -> str:
    return openpyxl.load_workbook(path)[MESSAGE.sheet][MESSAGE.cell].value


# --------------------------------------------------------------------------------------------
# the build and the run
# --------------------------------------------------------------------------------------------
def test_status_cell_is_the_formula_and_run_state_is_hidden(fresh_book):
    wb = openpyxl.load_workbook(fresh_book)
    assert wb[STATUS.sheet][STATUS.cell].value == stale.status_formula(layout.STALE_FLAG_NAME, "run_status_out")
    assert wb[layout.RUN_SHEET].sheet_state == "hidden"
    rules = [r for cf in wb[STATUS.sheet].conditional_formatting for r in cf.rules
             if "B2" in str(cf.sqref)]
    assert rules and rules[0].formula == [f"{layout.STALE_FLAG_NAME}=1"]
    assert rules[0].dxf.fill is not None   # the stale status stands out


def test_before_any_run_the_status_says_so(fresh_book):
    assert shown_status(fresh_book).startswith("not yet calculated")


def test_checksum_by_hand(tmp_path):
    """SUMPRODUCT(grid, ROW*100+COLUMN) on a 3x2 grid at B3:C5, text and blanks counting 0."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "T"
    ws["B3"], ws["C3"], ws["B4"], ws["C4"], ws["B5"], ws["C5"] = 1.5, 2, None, "x", -4, 0.25
    wb.defined_names["grid"] = openpyxl.workbook.defined_name.DefinedName("grid", attr_text="T!$B$3:$C$5")
    ws["E1"] = "=SUMPRODUCT(grid,ROW(grid)*100+COLUMN(grid))"
    p = tmp_path / "grid.xlsx"
    wb.save(p)
    by_hand = 1.5 * 302 + 2 * 303 + (-4) * 502 + 0.25 * 503
    assert stale.checksum(bookio.Book(p), "grid") == pytest.approx(by_hand, rel=1e-15)
    assert _formulas_values(p, [("T", "E1")])[("T", "E1")] == pytest.approx(by_hand, rel=1e-15)


def test_run_writes_its_message_and_snapshot(ran):
    wb = openpyxl.load_workbook(ran)
    ws = wb[layout.RUN_SHEET]
    assert ws[MESSAGE.cell].value.startswith("OK: fuel + payload solved")
    assert wb[STATUS.sheet][STATUS.cell].value.startswith("=")   # the run left the formula alone
    items = layout.SNAPSHOT_ITEMS
    snap = {it.name: ws[f"{layout.SNAPSHOT_COL}{layout.SNAPSHOT_ROW + k}"].value for k, it in enumerate(items)}
    assert snap["fuel_in"] == 70000 and snap["cruise_alt_ft"] == 35000 and snap["idle_ff_reading"] == "plain"
    assert snap["policy_a14"] == "error"
    assert all(isinstance(snap[t.name], float) for t in layout.TABLES if t.key != "A.3")
    assert snap["tbl_a3"] == 0.0   # the empty grid awaiting a real Table A.3
    assert len(items) == len(layout.INPUT_FIELDS) + 2 * len(layout.TABLES)


# --------------------------------------------------------------------------------------------
# Excel-style recalculation (the formulas package)
# --------------------------------------------------------------------------------------------
def test_formulas_flag_clear_after_a_run(ran):
    assert shown_status(ran) == message_of(ran)
    assert message_of(ran).startswith("OK")


@pytest.mark.parametrize("what, change", [
    ("fuel input", lambda wb: wb[STATUS.sheet].__setitem__(FUEL, 60000)),
    ("assumption", lambda wb: wb["Input"].__setitem__(layout.FIELD_BY_NAME["taxi_fuel_lb"].cell, 901)),
    ("choice", lambda wb: wb["Input"].__setitem__(layout.FIELD_BY_NAME["cff_alt_method"].cell, "linear")),
    ("unknown cleared", lambda wb: wb["Input"].__setitem__(layout.FIELD_BY_NAME["payload_in"].cell, None)),
    ("table cell", lambda wb: wb["A.9"].__setitem__("C12", wb["A.9"]["C12"].value + 1)),
    ("two table cells swapped", lambda wb: _swap(wb["A.15"], "C9", "D9")),
    ("table cell cleared", lambda wb: wb["A.12"].__setitem__("B9", None)),
    ("table policy", lambda wb: wb["A.14"].__setitem__("B4", "extrapolate")),
], ids=lambda x: x if isinstance(x, str) else "")
def test_formulas_flag_set_by_a_change(ran, tmp_path, what, change):
    p = edited(ran, tmp_path / "changed.xlsx", change)
    assert shown_status(p) == layout.STALE_TEXT, what


def _swap(ws, a, b):
    assert ws[a].value != ws[b].value
    ws[a].value, ws[b].value = ws[b].value, ws[a].value


def test_formulas_same_value_does_not_count(ran, tmp_path):
    """A formula that gives the value the run read, or a change typed back, is no change."""
    p = edited(ran, tmp_path / "same.xlsx", lambda wb: wb["Input"].__setitem__(FUEL, "=35000*2"))
    assert shown_status(p) == message_of(ran)
    back = edited(edited(ran, tmp_path / "a.xlsx", lambda wb: wb["A.9"].__setitem__("C12", 1)),
                  tmp_path / "back.xlsx",
                  lambda wb: wb["A.9"].__setitem__("C12", openpyxl.load_workbook(ran)["A.9"]["C12"].value))
    assert shown_status(back) == message_of(ran)


def test_formulas_flag_clear_after_the_next_run(ran, tmp_path):
    p = edited(ran, tmp_path / "rerun.xlsx", lambda wb: wb["Input"].__setitem__(FUEL, 60000))
    assert shown_status(p) == layout.STALE_TEXT
    assert recalc.recalc(p, quiet=True) == 0
    assert message_of(p).startswith("OK") and shown_status(p) == message_of(p)
    assert openpyxl.load_workbook(p)[layout.RUN_SHEET][layout.SNAPSHOT_COL + str(layout.SNAPSHOT_ROW + [
        it.name for it in layout.SNAPSHOT_ITEMS].index("fuel_in"))].value == 60000


def test_failed_run_shows_its_error_not_the_flag(ran, tmp_path):
    """A failed run snapshots too: its message shows, not 'inputs changed'."""
    from macros.errors import TripfuelError
    p = edited(ran, tmp_path / "bad.xlsx", lambda wb: wb["Input"].__setitem__(FUEL, "=1/0"))
    with pytest.raises(TripfuelError):
        recalc.recalc(p, quiet=True)
    assert message_of(p).startswith(f"ERROR: Input!{FUEL}")
    assert shown_status(p) == message_of(p)


def test_workbook_without_run_state_gets_the_message_in_status_out(ran, tmp_path):
    """A workbook built before the run state: the run writes status_out itself, as before."""
    def old(wb):
        wb.remove(wb[layout.RUN_SHEET])
        for n in ("run_status_out", "snapshot_taken_out", layout.STALE_FLAG_NAME):
            del wb.defined_names[n]
        wb[STATUS.sheet][STATUS.cell].value = "not yet calculated"
        wb[STATUS.sheet].conditional_formatting = type(wb[STATUS.sheet].conditional_formatting)()
    p = edited(ran, tmp_path / "old.xlsx", old)
    assert recalc.recalc(p, quiet=True) == 0
    assert openpyxl.load_workbook(p)[STATUS.sheet][STATUS.cell].value.startswith("OK")


# --------------------------------------------------------------------------------------------
# LibreOffice: UNO edits, calculateAll, the saved copy run again
# --------------------------------------------------------------------------------------------
def uno(book: Path, steps: list, tmp: Path) -> list:
    """Run ``steps`` (see tests/uno_cells.py) on ``book`` in a headless LibreOffice; the reads."""
    job = tmp / "job.json"
    job.write_text(json.dumps({"book": str(book), "steps": steps}))
    res = subprocess.run([SYSTEM_PYTHON, str(HERE / "uno_cells.py"), str(lo_util.profile("never")), str(job)],
                         capture_output=True, text=True, env=lo_util._env(), timeout=lo_util.TIMEOUT_S)
    assert res.returncode == 0, res.stderr[-3000:]
    return json.loads(res.stdout.strip().splitlines()[-1])["reads"]


_NO_UNO = "" if not lo_util.available() else lo_uno.uno_python()
lo = pytest.mark.skipif(not lo_util.available() or bool(_NO_UNO),
                        reason=_NO_UNO or "LibreOffice (soffice) is not installed; .ci/run installs "
                                          "libreoffice-calc-nogui and python3-uno")


@pytest.mark.slow
@lo
def test_libreoffice_flag_after_uno_edits_and_clear_after_the_next_run(ran, tmp_path):
    read = ["read", STATUS.sheet, STATUS.cell]
    saved = tmp_path / "saved.xlsx"
    reads = uno(ran, [read,
                      ["set", STATUS.sheet, FUEL, 60000], ["calc"], read,
                      ["set", STATUS.sheet, FUEL, 70000], ["calc"], read,
                      ["set", "A.9", "C12", openpyxl.load_workbook(ran)["A.9"]["C12"].value + 1], ["calc"], read,
                      ["set", "A.9", "C12", openpyxl.load_workbook(ran)["A.9"]["C12"].value], ["calc"], read,
                      ["set", STATUS.sheet, layout.FIELD_BY_NAME["payload_in"].cell, "=200*225+5000"], ["calc"], read,
                      ["set", STATUS.sheet, FUEL, 60000], ["calc"], read,
                      ["save", str(saved)]], tmp_path)
    status = [r["text"] for r in reads]
    ok = message_of(ran)
    assert status[0] == ok                      # LibreOffice's own checksums equal the run's snapshot
    assert status[1] == layout.STALE_TEXT       # fuel 70000 -> 60000
    assert status[2] == ok                      # typed back
    assert status[3] == layout.STALE_TEXT       # a table cell
    assert status[4] == ok                      # typed back
    assert status[5] == ok                      # a formula payload of the same value
    assert status[6] == layout.STALE_TEXT
    # Excel-style recalculation of the copy LibreOffice saved shows the same flag
    assert shown_status(saved) == layout.STALE_TEXT
    # run again on the saved copy: clear, in LibreOffice and in formulas
    assert recalc.recalc(saved, quiet=True) == 0
    again = uno(saved, [["calc"], read, ["read", layout.RUN_SHEET, layout.STALE_FLAG_CELL]], tmp_path)
    assert again[0]["text"] == message_of(saved) and again[0]["text"].startswith("OK")
    assert again[1]["value"] == 0
    assert shown_status(saved) == message_of(saved)
    wb = openpyxl.load_workbook(saved)
    assert wb[STATUS.sheet][layout.FIELD_BY_NAME["payload_in"].cell].value == "=200*225+5000"   # kept
