# tripfuel for LibreOffice Calc: Run, Check, Payload-range and Drag study in the open document.
#
# Runs in LibreOffice's own Python (which has no numpy/scipy): it never imports the engine.  A
# command stores a COPY of the open document as a temporary .xlsx (storeToURL: the document keeps
# its URL and its modified state; unsaved edits are in the copy; .ods documents work the same),
# has the engine that ``make lo-install`` recorded (engine.json in this extension) compute the
# command's cell patch from it (pythonpath/tripfuel_engine.py: ``python -m engine.lo_bridge``
# from the project's venv), and applies the patch (engine/patch.py) to the open document through
# UNO, inside one undo context (pythonpath/tripfuel_uno.py).  No file is written until the user
# saves.  Every failure ends as a one-line message (status cell, and a message box in a GUI
# session); a Python traceback never reaches the user.
#
# Script URIs (README "LibreOffice"): vnd.sun.star.script:tripfuel.oxt|python|tripfuel.py$<func>
#   ?language=Python&location=user:uno_packages   with <func> = run, check, payload_range, drag_study.
# Each function takes an optional document: none (toolbar, menu) = the current document.
import json
import os
import time

import uno

# the extension's own modules (python/pythonpath, put on sys.path by LibreOffice's script provider)
from tripfuel_engine import EngineError, load_engine, run_engine
from tripfuel_uno import PatchError, apply_patch, cell_pos

STATUS_NAME = "status_out"
RUN_STATUS_NAME = "run_status_out"   # the run's message, shown by the status formula

# command -> (title, the engine's command: python -m engine.lo_bridge COMMAND COPY)
COMMANDS = {
    "run": ("Run", "run"),
    "check": ("Check", "check"),
    "payload_range": ("Payload-range", "payload-range"),
    "drag_study": ("Drag study", "drag-study"),
}


class TripfuelLOError(Exception):
    """A failure with a message for the user (no traceback)."""


# ------------------------------------------------------------------------------------------
# the four commands
# ------------------------------------------------------------------------------------------
def run(*args):
    """Run: the main macro (solve the INPUT column, check column, step logs, switched-on studies)."""
    return _command("run", args)


def check(*args):
    """Check: the check macro."""
    return _command("check", args)


def payload_range(*args):
    """Payload-range: the payload-range study into its sheet."""
    return _command("payload_range", args)


def drag_study(*args):
    """Drag study: the drag study into its sheet."""
    return _command("drag_study", args)


g_exportedScripts = (run, check, payload_range, drag_study)


# ------------------------------------------------------------------------------------------
def _ctx():
    try:
        return XSCRIPTCONTEXT.getComponentContext()  # noqa: F821 (set by the script provider)
    except NameError:
        return uno.getComponentContext()


def _document(args):
    """The document argument, else the current document (a toolbar/menu call passes nothing, a
    form button passes its event)."""
    for a in args:
        try:
            if a is not None and a.supportsService("com.sun.star.sheet.SpreadsheetDocument"):
                return a
        except Exception:
            pass
    try:
        doc = XSCRIPTCONTEXT.getDocument()  # noqa: F821
    except NameError:
        doc = None
    if doc is None:
        try:
            desktop = _ctx().ServiceManager.createInstanceWithContext("com.sun.star.frame.Desktop", _ctx())
            doc = desktop.getCurrentComponent()
        except Exception:
            doc = None
    return doc


def _command(name, args):
    """Run ``name`` on the document.  Never raises: every failure becomes a message (the status
    cell, and a message box in a GUI session).  Returns JSON text (rc, status, message, timings)
    for a caller such as a test, the bench or a user's own macro."""
    title, command = COMMANDS[name]
    t0 = time.perf_counter()
    doc = engine = None
    try:
        doc = _document(args)
        if doc is None or not doc.supportsService("com.sun.star.sheet.SpreadsheetDocument"):
            raise TripfuelLOError("no spreadsheet is open: open the tripfuel workbook (workbook/aircraft.xlsx) "
                                  "in Calc, then press %s" % title)
        if not doc.NamedRanges.hasByName(STATUS_NAME):
            raise TripfuelLOError("this document is not a tripfuel workbook (it has no defined name %s); open "
                                  "workbook/aircraft.xlsx or a copy of it" % STATUS_NAME)
        engine = load_engine(_ctx())
        _enter_typed_input(doc)
        indicator = _indicator(doc, "tripfuel: %s..." % title)
        try:
            rc, patch, message, (t_store, t_engine) = run_engine(doc, engine, command)
            t1 = time.perf_counter()
            if _is_empty(patch):
                applied = False  # the engine refused the workbook: nothing may be written
            else:
                apply_patch(doc, patch, "tripfuel " + title, engine.get("styles"))
                applied = True
            t_apply = time.perf_counter() - t1
        finally:
            if indicator is not None:
                try:
                    indicator.end()
                except Exception:
                    pass
        status = _status_text(doc)
        if rc != 0:
            _message_box(doc, "tripfuel %s: %s" % (title, "the input needs a change" if applied else "nothing written"),
                         (status if applied and status.startswith("ERROR") else message) or message, error=True)
        return json.dumps({"rc": rc, "status": status, "message": message, "applied": applied,
                           "seconds": time.perf_counter() - t0, "store_s": t_store, "engine_s": t_engine,
                           "apply_s": t_apply, "writes": len(patch.get("writes", []))})
    except (TripfuelLOError, EngineError, PatchError) as exc:
        msg = str(exc)
    except Exception as exc:  # a bug: still one line for the user, never a traceback dialog
        msg = "internal error of the tripfuel extension (%s: %s); please report it" % (
            type(exc).__name__, " ".join(str(exc).split()))
    text = "ERROR: tripfuel %s: %s" % (title, msg)
    _write_status(doc, text, engine)
    _message_box(doc, "tripfuel %s" % title, text, error=True)
    return json.dumps({"rc": -1, "status": _status_text(doc), "message": text, "applied": False,
                       "seconds": time.perf_counter() - t0})


def _is_empty(patch):
    return not (patch.get("writes") or patch.get("clears") or patch.get("names"))


# ------------------------------------------------------------------------------------------
# the user's session
# ------------------------------------------------------------------------------------------
def _status_cell(doc, engine=None):
    """The status cell (defined name status_out); for the extension's own messages only where
    the name points at the recorded status cell (never onto an input a moved name points at)."""
    try:
        if doc is not None and doc.NamedRanges.hasByName(STATUS_NAME):
            cell = doc.NamedRanges.getByName(STATUS_NAME).getReferredCells().getCellByPosition(0, 0)
            if engine is not None:
                sheet, ref = (engine or {}).get("status_cell") or ("Input", "B2")
                a = cell.getCellAddress()
                if (doc.Sheets.getByIndex(a.Sheet).getName(), (a.Column, a.Row)) != (sheet, cell_pos(ref)):
                    return None
            return cell
    except Exception:
        pass
    return None


def _status_text(doc):
    cell = _status_cell(doc)
    return cell.getString() if cell is not None else ""


def _write_status(doc, text, engine=None):
    """The extension's own message: into the run's message cell (run_status_out, which the status
    formula shows) where the workbook has one, so that the status formula is never overwritten."""
    try:
        if doc is not None and doc.NamedRanges.hasByName(RUN_STATUS_NAME):
            doc.NamedRanges.getByName(RUN_STATUS_NAME).getReferredCells().getCellByPosition(0, 0).setString(text)
            return
    except Exception:
        pass
    cell = _status_cell(doc, engine or {})
    if cell is not None:
        try:
            cell.setString(text)
        except Exception:
            pass


def _frame_window(doc):
    """The document's visible window, or None (hidden or headless: then nothing may block)."""
    if os.environ.get("TRIPFUEL_LO_NO_DIALOGS"):
        return None
    try:
        window = doc.getCurrentController().getFrame().getContainerWindow()
        return window if window.isVisible() else None
    except Exception:
        return None


def _enter_typed_input(doc):
    """A value still being typed into a cell when the toolbar's button is clicked (the cell editor
    open, nothing in the cell yet) is entered first, as Enter would enter it, so that the command
    runs on what the user sees.  LibreOffice's .uno:Deselect ends the cell input; the selection is
    put back.  Only in a visible window: a hidden or headless document has no cell editor."""
    window = _frame_window(doc)
    if window is None:
        return
    try:
        controller = doc.getCurrentController()
        selection = controller.getSelection()
        ctx = _ctx()
        helper = ctx.ServiceManager.createInstanceWithContext("com.sun.star.frame.DispatchHelper", ctx)
        helper.executeDispatch(controller.getFrame(), ".uno:Deselect", "", 0, ())
        if not _one_cell(selection):   # Deselect keeps the cell cursor; a marked block is marked again
            controller.select(selection)
    except Exception:
        pass


def _one_cell(selection):
    try:
        a = selection.getRangeAddress()
        return a.StartColumn == a.EndColumn and a.StartRow == a.EndRow
    except Exception:
        return False   # several ranges, or a shape


def _message_box(doc, title, text, error=False):
    window = _frame_window(doc) if doc is not None else None
    if window is None:
        return
    try:
        ctx = _ctx()
        tk = ctx.ServiceManager.createInstanceWithContext("com.sun.star.awt.Toolkit", ctx)
        kind = uno.Enum("com.sun.star.awt.MessageBoxType", "ERRORBOX" if error else "INFOBOX")
        box = tk.createMessageBox(window, kind, 1, title, text)  # 1: an OK button
        box.execute()
    except Exception:
        pass


def _indicator(doc, text):
    if _frame_window(doc) is None:
        return None
    try:
        ind = doc.getCurrentController().getFrame().createStatusIndicator()
        ind.start(text, 100)
        return ind
    except Exception:
        return None
