"""Issue 12: a recalculation changes the cells it owns and nothing else.

* the surgical writer: every zip part but the written sheet parts and workbook.xml is byte for
  byte the same, every cell outside the patch keeps its XML (value, formula, style), on files
  enriched in LibreOffice (shape, text box, image, comment, conditional formatting, validation,
  a chart, a user sheet, an .xlsm's VBA part), and LibreOffice opens the result with 0 error cells;
* each defect of the issue, reproduced and now passing: user text beside/below the step log,
  names that point at inputs, tables or elsewhere, merged output cells, =SUM(N!A:A), a renamed
  Input sheet, symlinks, hard links, mode and owner, an edit saved during the run, Excel's lock
  file, the temporary files, .ods/.xls;
* every failure, forced at each stage (read, evaluate, solve, patch, rename), is one line and exit
  2 or 3, with the message in the status cell where the file can still be written;
* twenty concurrent recalcs never leave the file corrupt.

Workbooks are copies under tmp_path; LibreOffice runs headless on a throwaway profile, each soffice
ended by its process group.
"""
from __future__ import annotations

import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import time
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from xml.etree import ElementTree

import openpyxl
import pytest

import lo_util
from engine import layout, recalc
from engine.patch import range_box
from engine.xlsx import write as xwrite
from recalc_util import TRIPFUEL, build_book, cell_of, named, run_cli, set_named

ROOT = Path(__file__).resolve().parents[1]
NS = {"m": "http://schemas.openxmlformats.org/spreadsheetml/2006/main"}
ERROR_VALUES = {"#NULL!", "#DIV/0!", "#VALUE!", "#REF!", "#NAME?", "#NUM!", "#N/A"}
VBA_CT = "application/vnd.ms-office.vbaProject"
needs_lo = pytest.mark.skipif(not lo_util.available(), reason="LibreOffice (soffice) is not installed")


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------
def parts(path: Path) -> dict:
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def sheet_parts(path: Path) -> dict:
    """sheet name -> its part name, read from workbook.xml and its relationships."""
    p = parts(path)
    wb = ElementTree.fromstring(p["xl/workbook.xml"])
    rels = ElementTree.fromstring(p["xl/_rels/workbook.xml.rels"])
    targets = {r.get("Id"): r.get("Target") for r in rels}
    out = {}
    for s in wb.find("m:sheets", NS):
        rid = s.get("{http://schemas.openxmlformats.org/officeDocument/2006/relationships}id")
        t = targets[rid]
        out[s.get("name")] = t.lstrip("/") if t.startswith("/") else "xl/" + t
    return out


RESULT_CELLS = {cell for cell, *_ in layout.RESULT_FORMULAS}   # formulas of the outputs: new cached values


def cell_elements(xml: bytes, sheet: str = "") -> dict:
    """ref -> the canonical XML of each <c> element of a sheet part; for the results block's
    formulas without the cached value (a run gives them the value of the new outputs)."""
    root = ElementTree.fromstring(xml)
    out = {}
    for c in root.iter(f"{{{NS['m']}}}c"):
        if sheet == layout.INPUT_SHEET and c.get("r") in RESULT_CELLS:
            for v in c.findall(f"{{{NS['m']}}}v"):
                c.remove(v)
            c.attrib.pop("t", None)
            assert c.find(f"{{{NS['m']}}}f") is not None, "the formula stays"
        out[c.get("r")] = ElementTree.tostring(c)
    return out


def patch_area(patch) -> set:
    """(sheet, ref) of every cell the patch writes or clears."""
    out = {(w.sheet, w.cell) for w in patch.writes}
    for c in patch.clears:
        r1, c1, r2, c2 = range_box(c.anchor)
        for r in range(r1, r1 + c.rows):
            for col in range(c1, c1 + c.cols):
                out.add((c.sheet, f"{layout.col_letter(col)}{r}"))
    return out


def lo_error_cells(path: Path, tmp: Path) -> list:
    """Error cells of ``path`` opened, fully recalculated and saved by LibreOffice."""
    saved = lo_util.lo_recalc_copy(path, tmp)
    errors = []
    for ws in openpyxl.load_workbook(saved, data_only=True):
        for row in ws.iter_rows():
            for c in row:
                v = c.value
                if isinstance(v, str) and (v.strip() in ERROR_VALUES or re.match(r"^Err:\d+$", v.strip())):
                    errors.append(f"{ws.title}!{c.coordinate}={v}")
    return errors


def one_line(err: str) -> str:
    lines = [x for x in err.splitlines() if x.startswith("tripfuel recalc:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    return build_book(tmp_path_factory.mktemp("surgical") / "built.xlsx")


@pytest.fixture
def book(built, tmp_path) -> Path:
    p = tmp_path / "aircraft.xlsx"
    shutil.copy(built, p)
    return p


# --------------------------------------------------------------------------------------------
# LibreOffice: real files, enriched by a user
# --------------------------------------------------------------------------------------------
def _add_vba(src: Path, dst: Path) -> bytes:
    """``src`` (.xlsm as LibreOffice saved it) with a VBA project part, as Excel stores one."""
    vba = b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + bytes(range(256)) * 8   # an OLE2 compound file's bytes
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename == "[Content_Types].xml":
                data = data.replace(b"</Types>", f'<Default Extension="bin" ContentType="{VBA_CT}"/></Types>'.encode())
            elif info.filename == "xl/_rels/workbook.xml.rels":
                data = data.replace(b"</Relationships>", b'<Relationship Id="rIdVba1" Type="http://schemas.'
                                    b'microsoft.com/office/2006/relationships/vbaProject" Target="vbaProject.bin"/>'
                                    b"</Relationships>")
            zout.writestr(info, data)
        zout.writestr("xl/vbaProject.bin", vba)
    return vba


@pytest.fixture(scope="module")
def enriched(built, tmp_path_factory) -> dict:
    """The fresh build enriched in LibreOffice over UNO (tests/lo_enrich.py), saved as .xlsx and
    .xlsm (the .xlsm then given a VBA part); and the build saved by LibreOffice as .ods."""
    if not lo_util.available() or not Path("/usr/bin/python3").exists():
        pytest.skip("LibreOffice with python3-uno is needed")
    d = tmp_path_factory.mktemp("enriched")
    pipe = f"tripfuel_test_{os.getpid()}"
    env = lo_util._env()
    proc = subprocess.Popen([lo_util.SOFFICE, f"-env:UserInstallation={lo_util.profile('always').as_uri()}",
                             "--headless", "--invisible", "--norestore", "--nologo", "--nodefault", "--nolockcheck",
                             f"--accept=pipe,name={pipe};urp;StarOffice.ComponentContext"],
                            env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        r = subprocess.run(["/usr/bin/python3", str(ROOT / "tests" / "lo_enrich.py"), pipe, str(built),
                            str(d / "rich")], env=env, capture_output=True, text=True, timeout=240)
        assert r.returncode == 0, r.stderr[-3000:]
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()
    vba = _add_vba(d / "rich.xlsm", d / "macro.xlsm")
    ods = lo_util.lo_convert(built, "ods", d / "ods")
    return {"xlsx": d / "rich.xlsx", "xlsm": d / "macro.xlsm", "vba": vba, "ods": ods}


@pytest.mark.slow
@needs_lo
@pytest.mark.parametrize("kind", ["xlsx", "xlsm"])
def test_a_workbook_enriched_in_libreoffice_keeps_every_part(enriched, kind, tmp_path):
    book = tmp_path / f"aircraft.{kind}"
    shutil.copy(enriched[kind], book)
    before = parts(book)
    assert any(n.startswith("xl/drawings/drawing") for n in before) and any(n.startswith("xl/media/") for n in
                                                                           before)
    assert sum(n.startswith("xl/charts/chart") for n in before) == 1 + sum(len(s.charts) for s in layout.STUDY_SHEETS)
    patch, code, _msg = recalc.plan(book)
    assert code == 0
    rc, out, err = run_cli("recalc", book)
    assert rc == 0, err
    after = parts(book)
    where = sheet_parts(book)
    written = {where[s] for s in patch.sheets()} | {"xl/workbook.xml"}
    assert set(after) == set(before)
    changed = {n for n in before if before[n] != after[n]}
    assert changed <= written and where["Input"] in changed
    assert b'fullCalcOnLoad="1"' in after["xl/workbook.xml"]
    area = patch_area(patch)
    for sheet in patch.sheets():          # in the written sheets, every cell outside the patch as it was
        old, new = cell_elements(before[where[sheet]], sheet), cell_elements(after[where[sheet]], sheet)
        outside = {ref for ref in old if (sheet, ref) not in area}
        assert {r: new.get(r) for r in outside} == {r: old[r] for r in outside}, sheet
    wb = openpyxl.load_workbook(book)
    assert wb["main"]["A500"].value == "my text far below the step log"
    assert wb["main"]["A200"].value == "my text below the step log"
    assert wb["main"]["V31"].value == "my text beside the step log"
    assert wb["My notes"]["B3"].value == "the user's own sheet"
    assert str(named(wb)["status_out"]).startswith("OK")
    if kind == "xlsm":
        assert after["xl/vbaProject.bin"] == enriched["vba"]
        assert after["[Content_Types].xml"] == before["[Content_Types].xml"]
        assert b"macroEnabled" in after["[Content_Types].xml"]
    assert lo_error_cells(book, tmp_path / "lo") == []


@pytest.mark.slow
@needs_lo
def test_libreoffice_ods_is_refused_with_the_two_ways(enriched, tmp_path):
    ods = tmp_path / "aircraft.ods"
    shutil.copy(enriched["ods"], ods)
    data = ods.read_bytes()
    rc, out, err = run_cli("recalc", ods)
    assert rc == 2
    msg = one_line(err)
    assert ".ods" in msg and "Run button" in msg and "save the file as .xlsx" in msg
    assert ods.read_bytes() == data


# --------------------------------------------------------------------------------------------
# the defects of issue 12, one by one
# --------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_user_text_beside_and_below_the_step_log_stays(book):
    set_named(book)  # as openpyxl saves it
    wb = openpyxl.load_workbook(book)
    wb["main"]["A500"] = "user text at A500"
    wb["main"]["A200"] = "user text at A200"
    wb["main"]["U30"] = "user text beside"
    wb.save(book)
    for _ in range(2):   # the second run clears the extent the first one recorded, only that
        rc, _o, err = run_cli("recalc", book)
        assert rc == 0, err
    wb = openpyxl.load_workbook(book)
    assert (wb["main"]["A500"].value, wb["main"]["A200"].value, wb["main"]["U30"].value) == \
        ("user text at A500", "user text at A200", "user text beside")
    last = wb.defined_names[layout.log_last_name("main")].attr_text
    r1, c1, r2, c2 = range_box(last.split("!")[1].replace("$", ""))
    assert (r1, c1) == (layout.LOG_ROW, 1) and r2 < 200 and c2 <= layout.LOG_COLS
    assert wb["main"].cell(r2 + 1, 1).value is None and wb["main"].cell(r2, 1).value is not None


@pytest.mark.parametrize("name, points_at, shown", [
    ("trip_fuel_out", "Input!$C$14", "Input!C14"),      # onto the OEW input
    ("status_out", "Input!$C$17", "Input!C17"),         # onto the fuel input
    ("subcd_log", "'A.12'!$A$1", "A.12!A1"),            # onto table A.12
    ("range_out", "'My notes'!$A$1", "My notes!A1"),    # onto a user's sheet
    ("main_log_last", "main!$A$30:$A$600", "main!A30:A600")])   # a recorded extent beyond the block
def test_a_name_pointing_elsewhere_is_refused(book, name, points_at, shown):
    wb = openpyxl.load_workbook(book)
    wb.create_sheet("My notes")["A1"] = "mine"
    wb.defined_names[name].attr_text = points_at
    wb.save(book)
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc == 2
    msg = one_line(err)
    assert f"'{name}'" in msg and shown in msg and "nothing was written" in msg
    assert book.read_bytes() == data


def test_a_merged_output_cell_is_refused(book):
    wb = openpyxl.load_workbook(book)
    wb["Input"].merge_cells("C18:D18")   # payload_out D18 hidden under the input C18
    wb.save(book)
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc == 2
    msg = one_line(err)
    assert "Input!D18" in msg and "C18:D18" in msg and "payload_out" in msg
    assert book.read_bytes() == data


def test_whole_column_reference_is_evaluated(book):
    wb = openpyxl.load_workbook(book)
    wb.create_sheet("N")["A1"] = 30000
    wb["N"]["A3"] = 40000
    cell_of(wb, "fuel_in").value = "=SUM(N!A:A)"
    wb.save(book)
    rc, out, err = run_cli("recalc", book)
    assert rc == 0, err
    got = named(book, ("fuel_out", "status_out", "fuel_in"))
    assert got["fuel_out"] == pytest.approx(70000.0, abs=0.05) and got["fuel_in"] == "=SUM(N!A:A)"


def test_a_renamed_input_sheet_is_refused_and_nothing_written(book):
    """LibreOffice renames the sheet and its names with it: the outputs would land elsewhere."""
    wb = openpyxl.load_workbook(book)
    wb["Input"].title = "Inputs"
    for n, dn in list(wb.defined_names.items()):
        dn.attr_text = dn.attr_text.replace("Input!", "Inputs!")
    wb.save(book)
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc == 2
    msg = one_line(err)
    assert "Inputs!" in msg and "Input!" in msg.replace("Inputs!", "")
    assert book.read_bytes() == data


def test_a_symlink_is_written_through(book, tmp_path):
    other = tmp_path / "elsewhere"
    other.mkdir()
    real = other / "real.xlsx"
    shutil.move(book, real)
    link = tmp_path / "link.xlsx"
    link.symlink_to(real)
    rc, out, err = run_cli("recalc", link)
    assert rc == 0, err
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert str(named(real)["status_out"]).startswith("OK")
    assert sorted(p.name for p in other.iterdir()) == ["real.xlsx"]


def test_a_hard_link_is_refused(book, tmp_path):
    twin = tmp_path / "twin.xlsx"
    os.link(book, twin)
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc == 2
    msg = one_line(err)
    assert "2 hard links" in msg and "-o" in msg and "not changed" in msg
    assert book.read_bytes() == data and os.stat(book).st_ino == os.stat(twin).st_ino
    rc, out, err = run_cli("recalc", book, "-o", tmp_path / "result.xlsx")   # the way out the message gives
    assert rc == 0, err


@pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to another user needs root")
def test_mode_and_owner_are_kept(book):
    os.chown(book, 65534, 65534)
    os.chmod(book, 0o640)
    rc, out, err = run_cli("recalc", book)
    assert rc == 0, err
    st = os.stat(book)
    assert (st.st_uid, st.st_gid, stat.S_IMODE(st.st_mode)) == (65534, 65534, 0o640)


@pytest.mark.parametrize("who", ["owner", "group"])
def test_an_owner_or_group_that_cannot_be_kept_is_refused(book, monkeypatch, who):
    """As a user who is not root: chown refuses to give the new file the old one's owner, or a
    group the user is not in.  The message names which (owner or group) and the way out."""
    st = os.stat(book)
    if who == "owner":   # tripfuel runs as another user than the file's
        monkeypatch.setattr(os, "getuid", lambda: st.st_uid + 4242)
    else:                # the file is the user's, its group is not one of theirs
        monkeypatch.setattr(os, "getuid", lambda: st.st_uid)
        monkeypatch.setattr(os, "getgid", lambda: st.st_gid + 4242)

    def refuse(*a):
        raise PermissionError(1, "Operation not permitted")
    monkeypatch.setattr(os, "fchown", refuse)
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc == 2
    msg = one_line(err)
    if who == "owner":
        assert f"belongs to another user (uid {st.st_uid})" in msg and "change its owner" in msg
    else:
        assert f"has the group gid {st.st_gid}, which you are not in" in msg and "chgrp" in msg
    assert "-o" in msg and "not changed" in msg
    assert book.read_bytes() == data
    assert not [p for p in book.parent.iterdir() if p.name.startswith(".tripfuel-tmp-")]


def test_an_edit_saved_during_the_run_is_not_lost(book, monkeypatch):
    theirs = None
    real = xwrite.patched_bytes

    def another_program_saves(bk, patch, cached=None):
        nonlocal theirs
        out = real(bk, patch, cached)
        set_named(book, fuel_in=65000)   # saved by another program while tripfuel computes
        theirs = book.read_bytes()
        return out
    monkeypatch.setattr(xwrite, "patched_bytes", another_program_saves)
    rc, out, err = run_cli("recalc", book)
    assert rc == 2
    msg = one_line(err)
    assert "changed since tripfuel read it" in msg and "not changed" in msg
    assert book.read_bytes() == theirs
    assert not [p for p in book.parent.iterdir() if p.name.startswith(".tripfuel-tmp-")]


@pytest.mark.parametrize("lock", ["~$aircraft.xlsx", "~$rcraft.xlsx", ".~lock.aircraft.xlsx#"])
def test_excel_and_libreoffice_lock_files_stop_the_write(book, lock):
    (book.parent / lock).write_text("someone")
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc == 2 and lock in one_line(err) and book.read_bytes() == data
    rc, out, err = run_cli("recalc", book, "--force")
    assert rc == 0, err


def test_only_our_temporary_files_of_dead_processes_are_cleaned(book):
    folder = book.parent
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    ours_dead = folder / xwrite.temp_name(dead.pid)
    ours_live = folder / xwrite.temp_name(os.getpid())
    users = [folder / ".tripfuel-backup.xlsx", folder / ".tripfuel-tmp-notes.xlsx", folder / "tripfuel-tmp-1-ab.xlsx"]
    for p in [ours_dead, ours_live] + users:
        p.write_bytes(b"x")
        os.utime(p, (time.time() - 3600, time.time() - 3600))   # old: age does not matter
    rc, out, err = run_cli("recalc", book)
    assert rc == 0, err
    assert not ours_dead.exists() and ours_live.exists() and all(p.exists() for p in users)


@pytest.mark.parametrize("name, data", [("aircraft.ods", b"PK\x03\x04" + b"\x00" * 26 + b"mimetypeapplication/"
                                                        b"vnd.oasis.opendocument.spreadsheet"),
                                        ("aircraft.xls", b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + b"\x00" * 504)])
def test_ods_and_xls_are_refused_with_the_two_ways(tmp_path, name, data):
    p = tmp_path / name
    p.write_bytes(data)
    rc, out, err = run_cli("recalc", p)
    assert rc == 2
    msg = one_line(err)
    assert "Run button" in msg and "save the file as .xlsx" in msg and p.read_bytes() == data


# --------------------------------------------------------------------------------------------
# every failure: one line, exit 2 or 3, in the cells where the file can still be written
# --------------------------------------------------------------------------------------------
def _boom(*a, **kw):
    raise RuntimeError("forced failure")


@pytest.mark.parametrize("stage", ["read", "evaluate", "solve", "patch", "rename"])
def test_forced_failures_at_each_stage(book, stage, monkeypatch):
    from engine import model, run
    from engine.xlsx import read
    target = {"read": (read.Book, "_read_table"), "evaluate": (model, "load"), "solve": (run, "solve"),
              "patch": (xwrite, "apply"), "rename": (xwrite.os, "replace")}[stage]
    if stage == "read":
        monkeypatch.setattr(read.Book, "__init__", _boom)
    else:
        monkeypatch.setattr(*target, _boom)
    set_named(book)
    data = book.read_bytes()
    rc, out, err = run_cli("recalc", book)
    assert rc in (2, 3)
    msg = one_line(err)
    assert "RuntimeError: forced failure" in msg
    if stage in ("evaluate", "solve"):    # the file can be written: the message is in the status cell
        got = named(book)
        assert got["status_out"].startswith("ERROR: internal error") and "forced failure" in got["status_out"]
        assert all(v is None for k, v in got.items() if k not in ("status_out", "runtime_out"))
    else:                                 # it cannot: the console says so, the file is as it was
        assert "not changed" in msg and book.read_bytes() == data
    assert not [p for p in book.parent.iterdir() if p.name.startswith(".tripfuel-tmp-")]


# --------------------------------------------------------------------------------------------
# concurrency
# --------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_twenty_concurrent_recalcs_never_corrupt(book):
    def one(_k):
        return subprocess.run([str(TRIPFUEL), "recalc", str(book)], capture_output=True, text=True, timeout=600)
    with ThreadPoolExecutor(max_workers=20) as pool:
        results = list(pool.map(one, range(20)))
    written = [r for r in results if r.returncode == 0]
    for r in results:
        assert r.returncode == 0 or (r.returncode == 2 and "changed since tripfuel read it" in r.stderr), r.stderr
    assert written, "at least one recalc writes"
    with zipfile.ZipFile(book) as z:
        assert z.testzip() is None
    got = named(book)
    assert str(got["status_out"]).startswith("OK") and got["range_out"] > 2000
    assert not [p for p in book.parent.iterdir() if p.name.startswith(".tripfuel-tmp-")]


@pytest.mark.slow
@needs_lo
def test_libreoffice_trusting_cached_values_shows_the_new_results(enriched, tmp_path):
    """LibreOffice shows an .xlsx's cached values unless told to recalculate: the results block's
    formulas (trip fuel per nm, ...) carry the values of the new outputs."""
    book = tmp_path / "aircraft.xlsx"
    shutil.copy(enriched["xlsx"], book)
    rc, out, err = run_cli("recalc", book)
    assert rc == 0, err
    shown = openpyxl.load_workbook(lo_util.lo_convert(book, "xlsx", tmp_path / "never", recalc="never"),
                                   data_only=True)["Input"]
    fuel, rng = shown["D24"].value, shown["D20"].value
    assert shown["I24"].value == pytest.approx(fuel / rng, rel=1e-12)            # lb/nm
    assert shown["I26"].value == pytest.approx(fuel / shown["D25"].value * 60, rel=1e-12)   # lb/hr
