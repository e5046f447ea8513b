#!/usr/bin/python3
"""A headless LibreOffice driven over UNO, for ``make lo-install`` (as root), the tests and the bench.

Runs in the system Python that has ``uno`` (Debian python3-uno; /usr/bin/python3), not in the
project's venv.  Every soffice started here gets its own process group and is ended by its pid
(``terminate`` first, then SIGKILL of the group).

    python3 lo/session.py install OXT [--profile DIR]   add the extension to a user profile
    python3 lo/session.py remove ID [--profile DIR]     remove it
    python3 lo/session.py serve --profile DIR           JSON-lines commands on stdin (tests, bench)

``install``/``remove`` do what ``unopkg add/remove`` does, through the ExtensionManager of a
headless soffice: unopkg refuses to run as root without --shared (a CI container runs as root),
and a shared install would not go into the profile.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import traceback
import uuid

import uno
import unohelper
from com.sun.star.connection import NoConnectException
from com.sun.star.task import XInteractionHandler
from com.sun.star.ucb import XCommandEnvironment, XProgressHandler

SOFFICE = os.environ.get("SOFFICE", "soffice")
START_TIMEOUT_S = 90.0


def _prop(name, value):
    p = uno.createUnoStruct("com.sun.star.beans.PropertyValue")
    p.Name, p.Value = name, value
    return p


class Office:
    """One headless soffice (its own profile when ``profile`` is given), connected over a pipe."""

    def __init__(self, profile: str | None = None, private_home: bool = False):
        self.pipe = "tripfuel_" + uuid.uuid4().hex
        args = [SOFFICE, "--headless", "--invisible", "--norestore", "--nologo", "--nodefault", "--nolockcheck",
                "--accept=pipe,name=%s;urp;StarOffice.ComponentContext" % self.pipe]
        if profile:
            args.insert(1, "-env:UserInstallation=" + uno.systemPathToFileUrl(os.path.abspath(profile)))
        env = dict(os.environ)
        env.setdefault("SAL_USE_VCLPLUGIN", "svp")
        env.pop("DISPLAY", None)
        env.pop("WAYLAND_DISPLAY", None)
        if private_home:
            home = tempfile.mkdtemp(prefix="tripfuel-lo-home-")
            env.update(HOME=home, XDG_CONFIG_HOME=home + "/.config", XDG_CACHE_HOME=home + "/.cache")
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, env=env, start_new_session=True)
        self.pid = self.proc.pid
        local = uno.getComponentContext()
        resolver = local.ServiceManager.createInstanceWithContext("com.sun.star.bridge.UnoUrlResolver", local)
        t0 = time.monotonic()
        while True:
            try:
                self.ctx = resolver.resolve("uno:pipe,name=%s;urp;StarOffice.ComponentContext" % self.pipe)
                break
            except NoConnectException:
                if self.proc.poll() is not None or time.monotonic() - t0 > START_TIMEOUT_S:
                    self.close()
                    raise RuntimeError("soffice did not start (exit %s)" % self.proc.poll())
                time.sleep(0.2)
        self.smgr = self.ctx.ServiceManager
        self.desktop = self.smgr.createInstanceWithContext("com.sun.star.frame.Desktop", self.ctx)

    def close(self) -> None:
        """End soffice: terminate() through UNO, then SIGKILL of its process group by pid."""
        try:
            self.desktop.terminate()
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except Exception:
            pass
        try:
            os.killpg(self.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        try:
            self.proc.wait(timeout=10)
        except Exception:
            pass


# ------------------------------------------------------------------------------------------
# install / remove (the ExtensionManager, as unopkg uses it)
# ------------------------------------------------------------------------------------------
class _Approve(unohelper.Base, XInteractionHandler):
    def handle(self, request):
        for c in request.getContinuations():
            if c.queryInterface(uno.getTypeByName("com.sun.star.task.XInteractionApprove")):
                c.select()
                return


class _Progress(unohelper.Base, XProgressHandler):
    def push(self, status):
        pass

    def update(self, status):
        pass

    def pop(self):
        pass


class _Env(unohelper.Base, XCommandEnvironment):
    def getInteractionHandler(self):
        return _Approve()

    def getProgressHandler(self):
        return _Progress()


def _not_running(profile: str | None) -> None:
    """A second soffice on a profile in use would join the running LibreOffice (and its
    terminate() would close it): refuse while the profile's lock file exists."""
    base = profile or os.path.join(os.environ.get("XDG_CONFIG_HOME") or os.path.expanduser("~/.config"),
                                   "libreoffice", "4")
    if os.path.exists(os.path.join(base, ".lock")):
        raise SystemExit("LibreOffice is running with the profile %s (its .lock exists): close it, then run "
                         "this again" % base)


def install(oxt: str, profile: str | None) -> None:
    _not_running(profile)
    office = Office(profile)
    try:
        em = office.ctx.getByName("/singletons/com.sun.star.deployment.ExtensionManager")
        url = uno.systemPathToFileUrl(os.path.abspath(oxt))
        em.addExtension(url, (), "user", em.createAbortChannel(), _Env())
    finally:
        office.close()


def remove(identifier: str, profile: str | None) -> None:
    _not_running(profile)
    office = Office(profile)
    try:
        em = office.ctx.getByName("/singletons/com.sun.star.deployment.ExtensionManager")
        em.removeExtension(identifier, identifier + ".oxt", "user", em.createAbortChannel(), _Env())
    finally:
        office.close()


def installed(profile: str | None) -> list:
    office = Office(profile)
    try:
        em = office.ctx.getByName("/singletons/com.sun.star.deployment.ExtensionManager")
        return [p.getIdentifier().Value for p in em.getDeployedExtensions("user", em.createAbortChannel(), _Env())]
    finally:
        office.close()


# ------------------------------------------------------------------------------------------
# serve: JSON-lines commands for the tests and the bench
# ------------------------------------------------------------------------------------------
def _cell(doc, sheet, ref):
    sh = doc.Sheets.getByName(sheet)
    return sh.getCellRangeByName(ref).getCellByPosition(0, 0)


def _cell_info(cell):
    from com.sun.star.table.CellContentType import EMPTY, FORMULA, TEXT, VALUE  # noqa: F401
    t = cell.getType().value
    d = {"type": t, "string": cell.getString(), "formula": cell.getFormula()}
    if t == "VALUE" or (t == "FORMULA" and cell.getError() == 0 and cell.FormulaResultType2 == 1):
        d["value"] = cell.getValue()
    d["error"] = cell.getError() if t == "FORMULA" else 0
    return d


class Server:
    def __init__(self, profile):
        self.office = Office(profile, private_home=True)
        self.docs = {}

    def _doc(self, d):
        return self.docs[d]

    # every command: a dict in, a dict out
    def cmd_pid(self):
        return {"pid": self.office.pid}

    def cmd_open(self, path, hidden=True):
        url = uno.systemPathToFileUrl(os.path.abspath(path))
        doc = self.office.desktop.loadComponentFromURL(url, "_blank", 0, (_prop("Hidden", True),) if hidden else ())
        if doc is None:
            raise RuntimeError("LibreOffice could not open %s" % path)
        key = "d%d" % (len(self.docs) + 1)
        self.docs[key] = doc
        return {"doc": key}

    def cmd_close(self, doc):
        d = self.docs.pop(doc)
        d.close(True)
        return {}

    def cmd_set(self, doc, sheet, cell, value=None, formula=None, string=None, clear=False):
        c = _cell(self._doc(doc), sheet, cell)
        if clear:
            c.clearContents(1 | 2 | 4 | 16)
        elif formula is not None:
            c.setFormula(formula)
        elif string is not None:
            c.setString(string)
        else:
            c.setValue(value)
        return {}

    def cmd_type(self, doc, sheet, cell, text):
        """As a user types ``text`` into a cell (the input line: a number, a formula, text)."""
        c = _cell(self._doc(doc), sheet, cell)
        v = _typed(text)
        if text.startswith("="):
            c.setFormula(text)
        elif isinstance(v, float):
            c.setValue(v)
        else:
            c.setString(text)   # (setDataArray would also delete the cell's comment)
        return {}

    def cmd_get(self, doc, cells):
        d = self._doc(doc)
        return {"cells": [_cell_info(_cell(d, s, c)) for s, c in cells]}

    def cmd_name(self, doc, names):
        d = self._doc(doc)
        out = {}
        for n in names:
            a = d.NamedRanges.getByName(n).getReferredCells().getRangeAddress()
            sh = d.Sheets.getByIndex(a.Sheet).getName()
            out[n] = [sh, _ref(a.StartColumn, a.StartRow)]
        return {"names": out}

    def cmd_name_content(self, doc, names):
        nr = self._doc(doc).NamedRanges
        return {"names": {n: (nr.getByName(n).getContent() if nr.hasByName(n) else None) for n in names}}

    def cmd_info(self, doc):
        d = self._doc(doc)
        sheets = {}
        for i in range(d.Sheets.getCount()):
            sh = d.Sheets.getByIndex(i)
            dp = sh.getDrawPage()
            kinds = [dp.getByIndex(k).getShapeType() for k in range(dp.getCount())]
            sheets[sh.getName()] = {"shapes": sum(k != "com.sun.star.drawing.CaptionShape" for k in kinds),
                                    "shape_types": sorted(set(kinds)), "comments": sh.getAnnotations().getCount(),
                                    "charts": sh.getCharts().getCount()}
        return {"sheets": sheets, "modified": bool(d.isModified()), "url": d.getURL(),
                "undo": list(d.getUndoManager().getAllUndoActionTitles())}

    def cmd_comments(self, doc, sheet):
        """sheet's comments: cell -> text."""
        ann = self._doc(doc).Sheets.getByName(sheet).getAnnotations()
        out = {}
        for k in range(ann.getCount()):
            a = ann.getByIndex(k)
            p = a.getPosition()
            out[_ref(p.Column, p.Row)] = a.getString()
        return {"comments": out}

    def cmd_addons(self):
        """The menu and toolbar entries of the installed add-ons: {kind: {node: [[title, url], ...]}}."""
        cp = self.office.smgr.createInstanceWithContext("com.sun.star.configuration.ConfigurationProvider",
                                                       self.office.ctx)
        root = cp.createInstanceWithArguments("com.sun.star.configuration.ConfigurationAccess",
                                              (_prop("nodepath", "/org.openoffice.Office.Addons/AddonUI"),))
        out = {"menu": {}, "toolbar": {}}
        menus = root.getByName("OfficeMenuBar")
        for n in menus.getElementNames():
            m = menus.getByName(n)
            sub = m.getByName("Submenu")
            out["menu"][n] = [m.getByName("Title")] + [[sub.getByName(k).getByName("Title"), sub.getByName(k).getByName("URL")]
                                                       for k in sorted(sub.getElementNames())]
        bars = root.getByName("OfficeToolBar")
        for n in bars.getElementNames():
            b = bars.getByName(n)
            out["toolbar"][n] = [[b.getByName(k).getByName("Title"), b.getByName(k).getByName("URL")]
                                 for k in sorted(b.getElementNames())]
        states = cp.createInstanceWithArguments("com.sun.star.configuration.ConfigurationAccess",
                                                (_prop("nodepath", "/org.openoffice.Office.UI.CalcWindowState/UIElements/States"),))
        out["calc_window_state"] = {}
        for n in out["toolbar"]:
            key = "private:resource/toolbar/addon_" + n
            if states.hasByName(key):
                st = states.getByName(key)
                out["calc_window_state"][key] = {p: st.getByName(p) for p in ("UIName", "Docked", "DockingArea", "DockPos", "Visible")}
        return out

    def cmd_add_button(self, doc, sheet, label, uri):
        """A form push button on ``sheet`` whose click runs the script ``uri``."""
        d = self._doc(doc)
        dp = d.Sheets.getByName(sheet).getDrawPage()
        form = d.createInstance("com.sun.star.form.component.Form")
        dp.getForms().insertByName("tripfuel_" + label, form)
        model = d.createInstance("com.sun.star.form.component.CommandButton")
        model.Label = model.Name = label
        shape = d.createInstance("com.sun.star.drawing.ControlShape")
        shape.setControl(model)
        dp.add(shape)
        form = model.getParent()
        index = [form.getByIndex(i) for i in range(form.getCount())].index(model)
        ev = uno.createUnoStruct("com.sun.star.script.ScriptEventDescriptor")
        ev.ListenerType, ev.EventMethod, ev.ScriptType, ev.ScriptCode = "XActionListener", "actionPerformed", "Script", uri
        form.registerScriptEvent(index, ev)
        return {}

    def cmd_buttons(self, doc, sheet):
        """The form controls of ``sheet``: [label, [script URIs of its events]]."""
        dp = self._doc(doc).Sheets.getByName(sheet).getDrawPage()
        out = []
        for i in range(dp.getCount()):
            shape = dp.getByIndex(i)
            if shape.getShapeType() != "com.sun.star.drawing.ControlShape":
                continue
            model = shape.getControl()
            if model is None:
                out.append([None, []])
                continue
            form = model.getParent()
            k = [form.getByIndex(j) for j in range(form.getCount())].index(model)
            out.append([model.Label, [e.ScriptCode for e in form.getScriptEvents(k)]])
        return {"buttons": out}

    def cmd_add_shape(self, doc, sheet):
        d = self._doc(doc)
        shape = d.createInstance("com.sun.star.drawing.RectangleShape")
        pos, size = uno.createUnoStruct("com.sun.star.awt.Point"), uno.createUnoStruct("com.sun.star.awt.Size")
        pos.X, pos.Y, size.Width, size.Height = 14000, 1000, 3000, 1500
        d.Sheets.getByName(sheet).getDrawPage().add(shape)
        shape.setPosition(pos)
        shape.setSize(size)
        return {}

    def cmd_add_sheet(self, doc, name, cells):
        d = self._doc(doc)
        d.Sheets.insertNewByName(name, d.Sheets.getCount())
        sh = d.Sheets.getByName(name)
        for ref, text in cells.items():
            sh.getCellRangeByName(ref).setFormula(text)
        return {}

    def cmd_invoke(self, doc, uri, with_doc=True):
        d = self._doc(doc)
        script = d.getScriptProvider().getScript(uri)
        t0 = time.perf_counter()
        res = script.invoke((d,) if with_doc else (), (), ())
        seconds = time.perf_counter() - t0
        ret = res[0] if isinstance(res, tuple) else res
        try:
            ret = json.loads(ret)
        except (TypeError, ValueError):
            pass
        return {"result": ret, "seconds": seconds}

    def cmd_dispatch(self, doc, url, activate=True):
        """``url`` dispatched to the document's frame, as a menu entry or a toolbar button does.

        A click on a window's toolbar or menu first makes that window the active one; a hidden
        frame never becomes active by itself, so ``activate`` (the default) does what the click
        does.  A script of the extension (location user:uno_packages) has no document of its own:
        its XSCRIPTCONTEXT.getDocument() is the desktop's current component, the active frame's
        document.  ``current_is_doc`` says whether that was ``doc`` when the URI was dispatched."""
        d = self._doc(doc)
        helper = self.office.smgr.createInstanceWithContext("com.sun.star.frame.DispatchHelper", self.office.ctx)
        frame = d.getCurrentController().getFrame()
        if activate:
            frame.activate()
        current = self.office.desktop.getCurrentComponent()
        t0 = time.perf_counter()
        res = helper.executeDispatch(frame, url, "", 0, ())
        return {"seconds": time.perf_counter() - t0, "state": getattr(res, "State", None),
                "current_is_doc": current is not None and current == d}

    def cmd_undo(self, doc):
        self._doc(doc).getUndoManager().undo()
        return {}

    def cmd_redo(self, doc):
        self._doc(doc).getUndoManager().redo()
        return {}

    def cmd_dump(self, doc, sheet, range):
        """The values of a block (getDataArray: numbers as floats, text, "" for an empty cell)."""
        sh = self._doc(doc).Sheets.getByName(sheet)
        return {"rows": [list(r) for r in sh.getCellRangeByName(range).getDataArray()]}

    def cmd_calculate_all(self, doc):
        self._doc(doc).calculateAll()
        return {}

    def cmd_store(self, doc, path, filter="Calc MS Excel 2007 XML"):
        self._doc(doc).storeToURL(uno.systemPathToFileUrl(os.path.abspath(path)), (_prop("FilterName", filter),))
        return {}

    def cmd_store_as(self, doc, path, filter="calc8"):
        self._doc(doc).storeAsURL(uno.systemPathToFileUrl(os.path.abspath(path)), (_prop("FilterName", filter),))
        return {}

    def cmd_selection(self, doc):
        d = self._doc(doc)
        try:
            a = d.getCurrentController().getSelection().getRangeAddress()
            return {"selection": [a.Sheet, a.StartColumn, a.StartRow, a.EndColumn, a.EndRow],
                    "sheet": d.getCurrentController().getActiveSheet().getName()}
        except Exception as exc:
            return {"selection": None, "why": str(exc)}

    def cmd_select(self, doc, sheet, cell):
        d = self._doc(doc)
        c = d.getCurrentController()
        sh = d.Sheets.getByName(sheet)
        c.setActiveSheet(sh)
        c.select(sh.getCellRangeByName(cell))
        return {}


def _typed(text):
    try:
        return float(text)
    except ValueError:
        return text


def _ref(col, row):
    s, n = "", col + 1
    while n:
        n, r = divmod(n - 1, 26)
        s = chr(65 + r) + s
    return "%s%d" % (s, row + 1)


def serve(profile: str) -> int:
    srv = Server(profile)
    out = sys.stdout
    out.write(json.dumps({"ok": True, "pid": srv.office.pid}) + "\n")
    out.flush()
    try:
        for line in sys.stdin:
            if not line.strip():
                continue
            req = json.loads(line)
            op = req.pop("op")
            if op == "quit":
                break
            try:
                res = getattr(srv, "cmd_" + op)(**req)
                res["ok"] = True
            except Exception as exc:
                res = {"ok": False, "error": "%s: %s" % (type(exc).__name__, getattr(exc, "Message", None) or exc),
                       "trace": traceback.format_exc()[-3000:]}
            out.write(json.dumps(res) + "\n")
            out.flush()
    finally:
        srv.office.close()
    return 0


def main(argv) -> int:
    import argparse
    p = argparse.ArgumentParser(description="headless LibreOffice over UNO (tripfuel)")
    p.add_argument("what", choices=("install", "remove", "list", "serve"))
    p.add_argument("arg", nargs="?")
    p.add_argument("--profile")
    a = p.parse_args(argv)
    if a.what == "install":
        install(a.arg, a.profile)
        print("installed %s into %s" % (a.arg, a.profile or "the default LibreOffice profile"))
    elif a.what == "remove":
        remove(a.arg, a.profile)
        print("removed %s from %s" % (a.arg, a.profile or "the default LibreOffice profile"))
    elif a.what == "list":
        print("\n".join(installed(a.profile)))
    else:
        return serve(a.profile)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
