"""The UNO writer's order of work (lo/python/pythonpath/tripfuel_uno.py, apply_patch).

LibreOffice's Undo of the run's one undo action shows the cells of the first action done, so the
writer does the sheet where Run was pressed first; and each sheet's block clears come before its
writes, as the patch orders them (engine/patch.py).  A headless, hidden document does not move
its view on Undo, so this is checked on a recording fake document, in LibreOffice's own Python
(python3-uno, no soffice), where every clear and write is logged in order.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

import lo_uno

ROOT = Path(__file__).resolve().parents[1]
PYTHONPATH = ROOT / "lo" / "python" / "pythonpath"

SCRIPT = r'''
import json, sys
sys.path.insert(0, sys.argv[1])
import tripfuel_uno

log = []

class Cell:
    def __init__(s, sheet, c, r): s.sheet, s.c, s.r = sheet, c, r
    def setValue(s, v): log.append(["write", s.sheet, s.c, s.r])
    def setString(s, v): log.append(["write", s.sheet, s.c, s.r])
    def clearContents(s, f): log.append(["write", s.sheet, s.c, s.r])

class Block:
    def __init__(s, sheet): s.sheet = sheet
    def clearContents(s, f): log.append(["clear", s.sheet])
    def setPropertyValues(s, n, v): log.append(["style", s.sheet])

class Rows:
    def getCount(s): return 1048576

class Sheet:
    def __init__(s, name): s.name = name
    def getName(s): return s.name
    def getRows(s): return Rows()
    def getCellByPosition(s, c, r): return Cell(s.name, c, r)
    def getCellRangeByPosition(s, *a): return Block(s.name)

class Sheets:
    def __init__(s, names): s.d = {n: Sheet(n) for n in names}
    def hasByName(s, n): return n in s.d
    def getByName(s, n): return s.d[n]
    def getCount(s): return len(s.d)

class Controller:
    def __init__(s, sheet): s.sheet = sheet
    def getActiveSheet(s): return s.sheet

class Undo:
    def enterUndoContext(s, t): log.append(["enter"])
    def leaveUndoContext(s): log.append(["leave"])

class Doc:
    def __init__(s, names, active):
        s.Sheets = Sheets(names)
        s.active = s.Sheets.getByName(active)
    def getCurrentController(s): return Controller(s.active)
    def getUndoManager(s): return Undo()
    def lockControllers(s): pass
    def unlockControllers(s): pass
    def addActionLock(s): pass
    def removeActionLock(s): pass

case = json.loads(sys.argv[2])
tripfuel_uno.apply_patch(Doc(case["sheets"], case["active"]), case["patch"])
print(json.dumps(log))
'''

# the shape of a run's patch: step-log clears on the macro sheets first, then the writes
PATCH = {"clears": [["main", "A30", 8, 32], ["subcruise", "A20", 6, 10], ["Input", "B31", 1, 3]],
         "writes": [["main", "A30", "input type: fuel_payload", ""], ["Input", "D17", 70000.0, ""],
                    ["subcruise", "A20", 1.0, ""], ["Input", "D18", 50000.0, ""], ["main", "B31", None, ""]],
         "names": {}, "studies": []}
SHEETS = ["Input", "main", "subcruise", "A.1"]


def _log(active: str) -> list:
    why = lo_uno.uno_python()
    if why:
        pytest.skip(why)
    res = subprocess.run([lo_uno.LO_PYTHON, "-c", SCRIPT, str(PYTHONPATH),
                          json.dumps({"sheets": SHEETS, "active": active, "patch": PATCH})],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)


@pytest.mark.parametrize("active", ["Input", "main", "A.1"])
def test_the_active_sheet_first_and_each_sheets_clears_before_its_writes(active):
    log = _log(active)
    assert log[0] == ["enter"] and log[-1] == ["leave"]
    work = log[1:-1]
    touched = [e[1] for e in work]
    if active in touched:
        assert touched[0] == active, work   # Undo then shows this sheet
    else:
        assert touched[0] == "main", work   # the patch's own order
    for name in ("Input", "main", "subcruise"):
        kinds = [e[0] for e in work if e[1] == name]
        assert kinds and kinds == sorted(kinds, key=lambda k: k != "clear"), (name, kinds)
    # every write of the patch is done once, none lost by the reordering (main!B31's empty write
    # falls in the block just cleared: nothing more to do there)
    assert sorted((e[1], e[2], e[3]) for e in work if e[0] == "write") == sorted(
        [("main", 0, 29), ("Input", 3, 16), ("subcruise", 0, 19), ("Input", 3, 17)])
    # a sheet's work is contiguous: sheet by sheet
    seen = []
    for t in touched:
        if not seen or seen[-1] != t:
            assert t not in seen, touched
            seen.append(t)
