"""The LibreOffice extension in real LibreOffice (headless): Run, Check and the studies in the open document.

One soffice (a throwaway profile, the extension installed into it with ``make lo-install
PROFILE=...``) serves every case of this module; it is ended by its pid.  Each case opens a COPY
of the workbook, sets inputs through UNO as a user types them, stores a copy of the inputs
(before the command) and calls the command's script URI with the document
(``doc.getScriptProvider().getScript(URI).invoke((doc,), (), ())``).  Every cell the command's
patch writes or clears must then equal, to 1e-9 relative, the same cell after ``tripfuel recalc``
of the stored copy: the UNO writer and the file writer show the same cells.
"""
from __future__ import annotations

import hashlib
import json
import math
import re
import shutil
import subprocess
from pathlib import Path

import pytest

import lo_uno

_WHY = lo_uno.available()
if _WHY:
    pytest.skip(_WHY, allow_module_level=True)

import openpyxl  # noqa: E402

from engine import layout, run  # noqa: E402
from engine.lo_bridge import command_patch  # noqa: E402
from engine.patch import block_box, cell_at, cell_rc  # noqa: E402

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "workbook" / "aircraft.xlsx"
TRIPFUEL = ROOT / ".venv" / "bin" / "tripfuel"
REL = 1e-9
CELL = {f.name: (f.sheet, f.cell) for f in layout.INPUT_FIELDS + layout.OUTPUT_FIELDS}
RUNTIME = CELL["runtime_out"]      # the run time differs between two runs by nature
PAYLOAD_FORMULA = "=200*225+5000"  # Figure 3.5's 50000 lb, typed as a formula
USER_SHEET = {"A1": "my notes", "A2": "payload (t)", "B2": "=payload_out/1000", "A3": "seats", "B3": "187"}


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------
def _type(lo, doc, name, text):
    """``text`` typed into the input cell of ``name``; None: the cell cleared (Delete)."""
    sheet, cell = CELL[name]
    if text is None:
        lo.call("set", doc=doc, sheet=sheet, cell=cell, clear=True)
    else:
        lo.call("type", doc=doc, sheet=sheet, cell=cell, text=str(text))


def _figure_inputs(sample) -> dict:
    """The INPUT column of a thesis figure as a user types it (0 = unknown: the cell cleared)."""
    out = {}
    for k in ("fuel_in", "payload_in", "brw_in", "range_in"):
        v = sample[k]
        out[k] = None if not v else f"{v:g}"
    if sample["figure"] == "3.5":
        out["payload_in"] = PAYLOAD_FORMULA
    return out


def _recalc(path: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(TRIPFUEL), "recalc", str(path)], capture_output=True, text=True, timeout=300)


def _patch_cells(patch) -> dict:
    """sheet -> set of (row, col) the patch writes or clears (the run time left out)."""
    out = {}
    for c in patch.clears:
        r1, c1, r2, c2 = block_box(c.anchor, c.cols, c.rows)
        out.setdefault(c.sheet, set()).update((r, k) for r in range(r1, r2 + 1) for k in range(c1, c2 + 1))
    for w in patch.writes:
        if (w.sheet, w.cell) != RUNTIME:
            out.setdefault(w.sheet, set()).add(cell_rc(w.cell))
    if RUNTIME[0] in out:
        out[RUNTIME[0]].discard(cell_rc(RUNTIME[1]))
    return out


def _lo_values(lo, doc, cells: dict) -> dict:
    """(sheet, row, col) -> value in the open document ("" empty), read by blocks."""
    out = {}
    for sheet, rc in cells.items():
        r1, c1 = min(r for r, _ in rc), min(c for _, c in rc)
        r2, c2 = max(r for r, _ in rc), max(c for _, c in rc)
        rows = lo.call("dump", doc=doc, sheet=sheet, range=f"{cell_at(r1, c1)}:{cell_at(r2, c2)}")["rows"]
        for r, c in rc:
            out[(sheet, r, c)] = rows[r - r1][c - c1]
    return out


_RUN_TIME = re.compile(r"run time (\(solve and check\) )?\d+(\.\d+)? s")   # the main log's first line names the run time


def _same(lo_value, file_value) -> bool:
    if file_value is None or file_value == "":
        return lo_value == ""
    if isinstance(file_value, str) and isinstance(lo_value, str) and _RUN_TIME.search(file_value):
        return _RUN_TIME.sub("run time", lo_value) == _RUN_TIME.sub("run time", file_value)
    if isinstance(file_value, bool):
        file_value = float(file_value)
    if isinstance(file_value, (int, float)):
        return isinstance(lo_value, float) and math.isclose(lo_value, file_value, rel_tol=REL, abs_tol=1e-12)
    return lo_value == str(file_value)


def _differences(lo_vals: dict, recalced: Path) -> list:
    wb = openpyxl.load_workbook(recalced)
    bad = []
    for (sheet, r, c), v in sorted(lo_vals.items()):
        fv = wb[sheet].cell(r, c).value
        if not _same(v, fv):
            bad.append(f"{sheet}!{cell_at(r, c)}: LibreOffice {v!r}, tripfuel recalc {fv!r}")
    return bad


def _file_hash(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


class Case:
    """One command on the open document: the inputs stored before it, its patch's cells after it."""

    def __init__(self, lo, doc, command: str, tmp: Path, label: str):
        self.before = tmp / f"{label}.xlsx"
        lo.call("store", doc=doc, path=str(self.before))
        self.result = lo.invoke(doc, command.replace("-", "_"))["result"]
        self.patch, self.code, self.message = command_patch(command, self.before)
        self.lo_vals = _lo_values(lo, doc, _patch_cells(self.patch))
        self.label = label

    def compare(self) -> list:
        """The cells in LibreOffice against ``tripfuel recalc`` of the inputs (a copy of ``before``)."""
        recalced = self.before.with_name(self.before.stem + "-recalc.xlsx")
        shutil.copyfile(self.before, recalced)
        self.recalc = _recalc(recalced)
        return _differences(self.lo_vals, recalced)


# --------------------------------------------------------------------------------------------
# the session: one soffice, the extension installed into its throwaway profile
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def profile(tmp_path_factory):
    prof = tmp_path_factory.mktemp("lo-profile")
    res = subprocess.run(["make", "-s", "lo-install", f"PROFILE={prof}"], cwd=ROOT, capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, f"make lo-install failed:\n{res.stdout}\n{res.stderr}"
    return prof


@pytest.fixture(scope="module")
def lo(profile):
    office = lo_uno.LibreOffice(profile)
    yield office
    office.close()


def _installed(prof: Path) -> list:
    res = subprocess.run([lo_uno.LO_PYTHON, str(ROOT / "lo" / "session.py"), "list", "--profile", str(prof)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    return res.stdout.split()


def test_install_records_the_engine_and_uninstall_removes_it(tmp_path):
    """make lo-install PROFILE=DIR / make lo-uninstall PROFILE=DIR, in a profile of its own (a
    second soffice on the session's profile would join the session's soffice)."""
    prof = tmp_path / "profile"
    make = ["make", "-s", "-C", str(ROOT)]
    res = subprocess.run(make + ["lo-install", f"PROFILE={prof}"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "org.tripfuel.extension" in _installed(prof)
    rec = json.loads(next(prof.glob("user/uno_packages/cache/uno_packages/*/tripfuel.oxt/engine.json")).read_text())
    assert rec["repo"] == str(ROOT) and rec["python"] == str(ROOT / ".venv" / "bin" / "python")
    res = subprocess.run(make + ["lo-uninstall", f"PROFILE={prof}"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "org.tripfuel.extension" not in _installed(prof)


def test_menu_and_toolbar(lo):
    """The tripfuel menu and toolbar: Run, Check, Payload-range, Drag study, each its script URI;
    the toolbar's name and place in Calc."""
    ui = lo.call("addons")
    want = [["Run", lo_uno.URI.format("run")], ["Check", lo_uno.URI.format("check")],
            ["Payload-range", lo_uno.URI.format("payload_range")], ["Drag study", lo_uno.URI.format("drag_study")]]
    assert ui["menu"]["org.tripfuel.extension.menu"] == ["tripfuel"] + want
    assert ui["toolbar"]["org.tripfuel.extension.toolbar"] == want
    # named "tripfuel" (not "Add-On 1") and docked at the top, below the Formatting bar
    assert ui["calc_window_state"]["private:resource/toolbar/addon_org.tripfuel.extension.toolbar"] == {
        "UIName": "tripfuel", "Docked": True, "DockingArea": 0, "DockPos": "0,2", "Visible": True}


def test_toolbar_dispatch_acts_on_its_document(lo, tmp_path):
    """The toolbar and the menu dispatch the URI to the document's frame and pass no argument.
    A click makes that frame the active one (lo/session.py dispatch does what the click does), and
    Run then acts on its document: the Figure 3.5 range.  Invoked from elsewhere without a document
    while no frame is active (a hidden document is never the current one), it gives a message,
    writes nothing and raises nothing."""
    doc, _ = _open_copy(lo, tmp_path)
    res = lo.invoke(doc, "run", with_doc=False)["result"]
    assert res["rc"] == -1 and "no spreadsheet is open" in res["message"]
    assert lo.call("get", doc=doc, cells=[CELL["range_out"]])["cells"][0]["type"] == "EMPTY"
    sent = lo.call("dispatch", doc=doc, url=lo_uno.URI.format("run"))
    assert sent["current_is_doc"] and sent["state"] == 1, sent   # 1: DispatchResultState.SUCCESS
    cells = lo.call("get", doc=doc, cells=[CELL["status_out"], CELL["range_out"]])["cells"]
    assert cells[0]["string"].startswith("OK"), cells
    assert cells[1]["value"] == pytest.approx(2994.45, abs=0.01)   # Figure 3.5, tests/data/compare_regression.json
    lo.call("close", doc=doc)


def _open_copy(lo, tmp: Path, name: str = "aircraft.xlsx", src: Path = BOOK) -> tuple[str, Path]:
    p = tmp / name
    shutil.copyfile(src, p)
    return lo.call("open", path=str(p))["doc"], p


@pytest.fixture(scope="module")
def figures(lo, tmp_path_factory):
    """All six thesis figures run one after the other in ONE open document (each run clears the
    step logs of the one before), each followed by Check; a user sheet and a shape added first."""
    tmp = tmp_path_factory.mktemp("figures")
    doc, path = _open_copy(lo, tmp)
    lo.call("add_sheet", doc=doc, name="MyNotes", cells=USER_SHEET)
    lo.call("add_shape", doc=doc, sheet=layout.INPUT_SHEET)
    lo.call("select", doc=doc, sheet="main", cell="C40")
    info0 = lo.call("info", doc=doc)
    hash0 = _file_hash(path)
    out = {"doc": doc, "path": path, "info0": info0, "runs": [], "checks": []}
    for s in run.thesis_samples():
        for name, text in _figure_inputs(s).items():
            _type(lo, doc, name, text)
        out["runs"].append(Case(lo, doc, "run", tmp, f"fig{s['figure']}"))
        if s["figure"] == "3.5":
            out["payload_cell"] = lo.call("get", doc=doc, cells=[CELL["payload_in"]])["cells"][0]
            out["user"] = lo.call("get", doc=doc, cells=[["MyNotes", "B2"], CELL["payload_out"]])["cells"]
        out["checks"].append(Case(lo, doc, "check", tmp, f"fig{s['figure']}-check"))
    out["selection"] = lo.call("selection", doc=doc)
    out["info"] = lo.call("info", doc=doc)
    out["hash"] = (hash0, _file_hash(path))
    return out


# --------------------------------------------------------------------------------------------
# Run and Check: the same cells as tripfuel recalc
# --------------------------------------------------------------------------------------------
def test_run_writes_what_recalc_writes_for_every_figure(figures):
    assert len(figures["runs"]) == 6
    for case in figures["runs"]:
        assert case.result["rc"] == 0 and case.code == 0, (case.label, case.result)
        assert case.result["status"].startswith("OK"), (case.label, case.result["status"])
        assert case.patch.writes and case.patch.clears
        bad = case.compare()
        assert case.recalc.returncode == 0, (case.label, case.recalc.stderr)
        assert not bad, f"{case.label}: {len(bad)} cell(s) differ:\n" + "\n".join(bad[:20])


def test_run_results_are_the_regression_values(figures):
    """A number anchor beside the two writers' agreement: the outputs Run writes are the engine's
    regression values of the six figures (tests/data/compare_regression.json, its tolerances)."""
    reg = json.loads((ROOT / "tests" / "data" / "compare_regression.json").read_text(encoding="utf-8"))
    tol = reg["tolerance"]
    fields = {"fuel_out": ("fuel_on_board_lb", "lb"), "payload_out": ("payload_lb", "lb"),
              "brw_out": ("brake_release_weight_lb", "lb"), "range_out": ("range_nm", "nm"),
              "contingency_out": ("contingency_pct", "pct"), "trip_fuel_out": ("trip_fuel_lb", "lb"),
              "trip_time_out": ("trip_time_min", "min")}
    for case, s in zip(figures["runs"], run.thesis_samples()):
        want = reg["cases"][s["figure"]]
        for name, (key, unit) in fields.items():
            got = case.lo_vals[(CELL[name][0], *cell_rc(CELL[name][1]))]
            assert abs(got - want[key]) <= tol[unit], (s["figure"], name, got, want[key])


def test_check_writes_what_recalc_writes(figures):
    check_cells = {CELL[f.name] for f in layout.OUTPUT_FIELDS if f.name.endswith(("_check", "_check_diff"))}
    for case in figures["checks"]:
        assert case.result["rc"] == 0, (case.label, case.result)
        written = {(w.sheet, w.cell) for w in case.patch.writes}
        assert check_cells <= written and CELL["fuel_out"] not in written and CELL["status_out"] not in written
        assert {c.sheet for c in case.patch.clears} == {"check"}
        bad = case.compare()
        assert not bad, f"{case.label}: {len(bad)} cell(s) differ:\n" + "\n".join(bad[:20])


def test_formula_input_kept(figures):
    cell = figures["payload_cell"]
    assert cell["type"] == "FORMULA" and cell["formula"] == PAYLOAD_FORMULA and cell["value"] == 50000.0


def test_user_sheet_and_shape_survive(figures):
    before, after = figures["info0"]["sheets"], figures["info"]["sheets"]
    assert list(after) == list(before) and "MyNotes" in after
    for name, sheet in before.items():  # shapes (comment captions aside), comments and charts
        for key in ("shapes", "comments", "charts"):
            assert after[name][key] == sheet[key], (name, key, after[name], sheet)
    assert before[layout.INPUT_SHEET]["shapes"] >= 1 and "com.sun.star.drawing.RectangleShape" in \
        after[layout.INPUT_SHEET]["shape_types"]
    notes, payload = figures["user"]
    assert notes["formula"] == USER_SHEET["B2"] and notes["value"] == pytest.approx(payload["value"] / 1000, rel=REL)


def test_run_keeps_the_view_and_writes_no_file(figures):
    sel = figures["selection"]
    assert sel["sheet"] == "main" and sel["selection"][1:3] == [2, 39], sel  # main!C40, as selected
    assert figures["hash"][0] == figures["hash"][1], "a Run wrote the file on disk"
    assert figures["info"]["url"] == figures["info0"]["url"] and figures["info"]["modified"]
    assert figures["info"]["undo"].count("tripfuel Run") == 6


def test_one_undo_restores_the_previous_outputs(lo, tmp_path):
    doc, _ = _open_copy(lo, tmp_path)
    _type(lo, doc, "fuel_in", "70000")
    first = Case(lo, doc, "run", tmp_path, "undo1")
    _type(lo, doc, "fuel_in", "60000")
    second = Case(lo, doc, "run", tmp_path, "undo2")
    assert first.lo_vals != second.lo_vals
    lo.call("undo", doc=doc)
    keys = {k for k in first.lo_vals} | {k for k in second.lo_vals}
    cells = {}
    for s, r, c in keys:
        cells.setdefault(s, set()).add((r, c))
    now = _lo_values(lo, doc, cells)
    want = {k: first.lo_vals.get(k, "") for k in keys}
    bad = [k for k in keys if not (now[k] == want[k] or (isinstance(want[k], float) and
                                                          math.isclose(now[k], want[k], rel_tol=REL)))]
    assert not bad, f"{len(bad)} cell(s) not restored by one Undo: " + "; ".join(
        f"{k}: {now[k]!r} (before {want[k]!r}, after the 2nd run {second.lo_vals.get(k)!r})" for k in sorted(bad)[:8])
    assert lo.call("get", doc=doc, cells=[CELL["fuel_in"]])["cells"][0]["value"] == 60000.0  # the input stays
    lo.call("redo", doc=doc)
    again = _lo_values(lo, doc, cells)
    want = {k: second.lo_vals.get(k, "") for k in keys}
    bad = [k for k in keys if not (again[k] == want[k] or (isinstance(want[k], float) and
                                                            math.isclose(again[k], want[k], rel_tol=REL)))]
    assert not bad, f"{len(bad)} cell(s) not brought back by Redo: {sorted(bad)[:8]}"
    lo.call("close", doc=doc)


# --------------------------------------------------------------------------------------------
# bad inputs, a missing engine
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name,text", [("payload_in", "60000"), ("fuel_in", "lots")])
def test_bad_input_message_in_status_cell(lo, tmp_path, name, text):
    doc, _ = _open_copy(lo, tmp_path)
    _type(lo, doc, name, text)
    case = Case(lo, doc, "run", tmp_path, "bad")   # returns: a headless session never blocks
    assert case.result["rc"] == 2 and case.code == 2, case.result
    status = lo.call("get", doc=doc, cells=[CELL["status_out"]])["cells"][0]["string"]
    assert status.startswith("ERROR: ") and CELL[name][1] in status, status
    bad = case.compare()
    assert case.recalc.returncode == 2
    assert not bad, "\n".join(bad[:20])   # the status cell exactly as recalc writes it, outputs cleared
    from recalc_util import status_text   # status_out is the stale-flag formula; it shows the run's message
    assert status_text(openpyxl.load_workbook(case.before.with_name("bad-recalc.xlsx"))) == status
    lo.call("close", doc=doc)


def test_missing_engine_says_what_to_do(lo, profile, tmp_path):
    recs = list(Path(profile).glob("user/uno_packages/cache/uno_packages/*/tripfuel.oxt/engine.json"))
    assert len(recs) == 1, recs
    saved = recs[0].read_text()
    doc, _ = _open_copy(lo, tmp_path)
    try:
        rec = json.loads(saved)
        rec["python"] = str(tmp_path / "no-venv" / "bin" / "python")
        recs[0].write_text(json.dumps(rec))
        res = lo.invoke(doc, "run")["result"]
        assert res["rc"] == -1 and "run 'make run' once" in res["message"], res
        status = lo.call("get", doc=doc, cells=[CELL["status_out"]])["cells"][0]["string"]
        assert status == res["message"] and "Traceback" not in status
        rec["repo"] = str(tmp_path / "moved-away")
        recs[0].write_text(json.dumps(rec))
        res = lo.invoke(doc, "check")["result"]
        assert res["rc"] == -1 and "make lo-install" in res["message"] and "is gone" in res["message"], res
    finally:
        recs[0].write_text(saved)
        lo.call("close", doc=doc)


# --------------------------------------------------------------------------------------------
# .ods documents
# --------------------------------------------------------------------------------------------
def test_run_on_an_ods_document(lo, tmp_path):
    doc, _ = _open_copy(lo, tmp_path)
    ods = tmp_path / "aircraft.ods"
    lo.call("store", doc=doc, path=str(ods), filter="calc8")
    lo.call("close", doc=doc)
    doc = lo.call("open", path=str(ods))["doc"]
    for name, text in (("payload_in", PAYLOAD_FORMULA), ("fuel_in", "70000"), ("brw_in", None), ("range_in", None)):
        _type(lo, doc, name, text)
    h0 = _file_hash(ods)
    case = Case(lo, doc, "run", tmp_path, "ods")
    assert case.result["rc"] == 0, case.result
    bad = case.compare()
    assert not bad, "\n".join(bad[:20])
    assert _file_hash(ods) == h0
    assert lo.call("get", doc=doc, cells=[CELL["payload_in"]])["cells"][0]["formula"] == PAYLOAD_FORMULA
    lo.call("close", doc=doc)
    res = subprocess.run([str(TRIPFUEL), "recalc", str(ods)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "Run button" in res.stderr and "Save As" in res.stderr and ".xlsx" in res.stderr
    assert _file_hash(ods) == h0


# --------------------------------------------------------------------------------------------
# the studies
# --------------------------------------------------------------------------------------------
def _has_study_sheets() -> bool:
    wb = openpyxl.load_workbook(BOOK, read_only=True)
    try:
        return all(layout.study_sheet_name(s.name) in wb.defined_names for s in layout.STUDY_SHEETS)
    finally:
        wb.close()


@pytest.mark.skipif(not _has_study_sheets(), reason="workbook/aircraft.xlsx has no engine-built study sheets yet")
@pytest.mark.parametrize("command,sheet", [("payload-range", "PayloadRange"), ("drag-study", "DragStudy")])
def test_study_writes_what_recalc_writes(lo, tmp_path, command, sheet):
    doc, _ = _open_copy(lo, tmp_path)
    case = Case(lo, doc, command, tmp_path, command)
    assert case.result["rc"] == 0, case.result
    assert case.patch.studies == [sheet] and {w.sheet for w in case.patch.writes} == {sheet}
    # the same study through recalc: the copy with that study switched on (and the other off)
    wb = openpyxl.load_workbook(case.before)
    for s in layout.STUDY_SHEETS:
        fs, fc = CELL[s.switch]
        wb[fs][fc].value = "yes" if s.name == sheet else "no"
    wb.save(case.before)
    bad = case.compare()
    assert case.recalc.returncode == 0, case.recalc.stderr
    assert not bad, f"{command}: {len(bad)} cell(s) differ:\n" + "\n".join(bad[:20])
    lo.call("close", doc=doc)


# --------------------------------------------------------------------------------------------
# form buttons: why the toolbar is the way (README "LibreOffice")
# --------------------------------------------------------------------------------------------
def test_form_buttons_do_not_survive_an_xlsx_round_trip(lo, tmp_path):
    """LibreOffice 7.4 keeps a form button bound to a script in .ods but drops it in .xlsx, so the
    workbook carries no run/check buttons; if this test fails, LibreOffice keeps them now: add them
    to the input box (issue 13)."""
    doc, _ = _open_copy(lo, tmp_path)
    lo.call("add_button", doc=doc, sheet=layout.INPUT_SHEET, label="run", uri=lo_uno.URI.format("run"))
    assert lo.call("buttons", doc=doc, sheet=layout.INPUT_SHEET)["buttons"] == [["run", [lo_uno.URI.format("run")]]]
    for ext, filt in (("xlsx", "Calc MS Excel 2007 XML"), ("ods", "calc8")):
        lo.call("store", doc=doc, path=str(tmp_path / f"buttons.{ext}"), filter=filt)
    lo.call("close", doc=doc)
    kept = {}
    for ext in ("xlsx", "ods"):
        d = lo.call("open", path=str(tmp_path / f"buttons.{ext}"))["doc"]
        kept[ext] = lo.call("buttons", doc=d, sheet=layout.INPUT_SHEET)["buttons"]
        lo.call("close", doc=d)
    assert kept["ods"] == [["run", [lo_uno.URI.format("run")]]]   # the control itself works in LibreOffice
    assert kept["xlsx"] == [], kept["xlsx"]
