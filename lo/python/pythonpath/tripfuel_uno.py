# tripfuel for LibreOffice: the UNO writer of a cell patch (engine/patch.py), the counterpart of the
# file writer: the same patch, applied to the open document.
import uno

# com.sun.star.sheet.CellFlags: an empty write clears the contents (the cell keeps its style); a
# block clear also the direct formatting (engine/patch.py: "value, formula and direct formatting")
_VALUE, _DATETIME, _STRING, _FORMULA, _HARDATTR, _EDITATTR = 1, 2, 4, 16, 32, 256
CONTENTS = _VALUE | _DATETIME | _STRING | _FORMULA
BLOCK = CONTENTS | _HARDATTR | _EDITATTR
# the cell properties a style key copies from the cell that has that style (engine.layout.OWNED_STYLES)
STYLE_PROPS = ("CharWeight", "CharHeight", "CharPosture", "CharColor", "CharUnderline", "CellBackColor",
               "IsCellBackgroundTransparent", "TopBorder", "BottomBorder", "LeftBorder", "RightBorder",
               "HoriJustify", "VertJustify", "IsTextWrapped")


class PatchError(Exception):
    """The patch cannot be applied to this document (a message for the user)."""


def cell_pos(ref):
    """'AB12' -> (col, row), 0-based."""
    i = 0
    while i < len(ref) and ref[i].isalpha():
        i += 1
    col = 0
    for ch in ref[:i].upper():
        col = col * 26 + ord(ch) - 64
    return col - 1, int(ref[i:]) - 1


def _styles(doc, style_cells):
    """style key -> {property: value}: copied from the cell that has that style in the document
    (``style_cells``: key -> (sheet, cell), engine.layout.OWNED_STYLES, recorded in engine.json),
    as the file writer copies that cell's style; a key without a cell is not styled."""
    out = {}
    for key, where in (style_cells or {}).items():
        try:
            c, r = cell_pos(where[1])
            src = doc.Sheets.getByName(where[0]).getCellByPosition(c, r)
            out[key] = {p: src.getPropertyValue(p) for p in STYLE_PROPS}
        except Exception:
            pass
    return out


def _calc_ref(ref):
    """An Excel-style reference ("main!$A$30:$F$51", "'A.1'!$B$2") in Calc's own syntax."""
    sheet, _, rng = ref.rpartition("!")
    if sheet.startswith("'") and sheet.endswith("'"):
        sheet = sheet[1:-1].replace("''", "'")
    parts = rng.replace("$", "").split(":")
    cells = []
    for p in parts:
        i = 0
        while i < len(p) and p[i].isalpha():
            i += 1
        cells.append("$%s$%s" % (p[:i], p[i:]))
    quoted = "$'%s'." % sheet.replace("'", "''")
    return ":".join(quoted + c for c in cells)


def _set_name(doc, name, ref):
    """The defined name ``name`` set to ``ref`` (created if missing)."""
    names = doc.NamedRanges
    content = _calc_ref(ref)
    if names.hasByName(name):
        names.getByName(name).setContent(content)
    else:
        names.addNewByName(name, content, uno.createUnoStruct("com.sun.star.table.CellAddress"), 0)


def _runs(cells):
    """{(row, col): item} -> [(row, col0, [item, ...])]: runs of adjacent cells of one row."""
    out = []
    for (r, c) in sorted(cells):
        if out and out[-1][0] == r and out[-1][1] + len(out[-1][2]) == c:
            out[-1][2].append(cells[(r, c)])
        else:
            out.append((r, c, [cells[(r, c)]]))
    return out


def _cell_value(value):
    """A patch value as setDataArray takes it: a float, or text ("" empties the cell; text that
    starts with "=" stays text)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return 1.0 if value else 0.0
    if isinstance(value, (int, float)):
        return float(value)
    return str(value)


def _sheet_order(doc, patch, values):
    """The sheets the patch clears or writes, in the patch's order, the active sheet first."""
    order = []
    for name in [c[0] for c in patch.get("clears", [])] + list(values):
        if name not in order:
            order.append(name)
    try:
        active = doc.getCurrentController().getActiveSheet().getName()
    except Exception:
        active = None
    if active in order:
        order.remove(active)
        order.insert(0, active)
    return order


def apply_patch(doc, patch, title="tripfuel Run", style_cells=None):
    """Apply a CellPatch (its JSON form as a dict) to ``doc``: sheet by sheet (the active sheet
    first), the sheet's block clears, then its writes (the last write of a cell wins, as in the
    file writer); then the styles and the defined names.

    One undo context, so that one Undo restores the previous cells; the controllers are locked
    (no repaint while writing) and the selection and view are not touched.  Values go cell by cell
    (setValue/setString): LibreOffice 7.4's undo of setDataArray does not empty the cells that
    were empty before it, so one Undo would leave a longer log's rows behind; the undo of a
    single cell's write restores it exactly.  Styles go by runs of adjacent cells.
    """
    sheets = doc.Sheets
    cache = {}

    def sheet(name):
        if name not in cache:
            if not sheets.hasByName(name):
                if name not in patch.get("studies", []):
                    raise PatchError("the run writes into sheet '%s', which the document lacks; restore it, "
                                          "e.g. copy it from a fresh 'make workbook'" % name)
                sheets.insertNewByName(name, sheets.getCount())
            cache[name] = sheets.getByName(name)
        return cache[name]

    values, styled = {}, {}
    for name, ref, value, style in patch.get("writes", []):
        c, r = cell_pos(ref)
        values.setdefault(name, {})[(r, c)] = _cell_value(value)
        if style:
            styled.setdefault(name, {})[(r, c)] = style
    styles = _styles(doc, style_cells) if styled else {}
    cleared_boxes = []

    class _Cleared:
        def __contains__(self, key):
            n, r, c = key
            return any(n == b[0] and b[1] <= r <= b[3] and b[2] <= c <= b[4] for b in cleared_boxes)
    cleared = _Cleared()
    undo = doc.getUndoManager()
    doc.lockControllers()
    doc.addActionLock()
    undo.enterUndoContext(title)
    try:
        # Sheet by sheet, the user's sheet first: its clears, then its writes (a sheet's clears
        # always come before its writes, as the patch orders them).  An Undo shows the cells of
        # the first action done, so one Undo leaves the user on the sheet where they pressed Run.
        for name in _sheet_order(doc, patch, values):
            for sname, anchor, cols, rows in patch.get("clears", []):
                if sname != name:
                    continue
                sh = sheet(name)
                c0, r0 = cell_pos(anchor)
                last = sh.getRows().getCount() - 1
                if cols > 0 and rows > 0:
                    r1 = min(r0 + rows - 1, last)
                    sh.getCellRangeByPosition(c0, r0, c0 + cols - 1, r1).clearContents(BLOCK)
                    cleared_boxes.append((name, r0, c0, r1, c0 + cols - 1))
            if name not in values:
                continue
            sh = sheet(name)
            for (r, c), v in values[name].items():
                cell = sh.getCellByPosition(c, r)
                if isinstance(v, float):
                    cell.setValue(v)
                elif v:
                    cell.setString(v)   # text, never a formula: "=..." stays text
                elif (name, r, c) not in cleared:
                    cell.clearContents(CONTENTS)
        for name, cells in styled.items():
            sh = sheet(name)
            for r, c0, items in _runs(cells):
                k = 0
                while k < len(items):  # sub-runs of one style
                    j = k
                    while j < len(items) and items[j] == items[k]:
                        j += 1
                    props = styles.get(items[k])
                    if props:
                        names = tuple(sorted(props))
                        sh.getCellRangeByPosition(c0 + k, r, c0 + j - 1, r).setPropertyValues(
                            names, tuple(props[n] for n in names))
                    k = j
        for name, ref in (patch.get("names") or {}).items():
            _set_name(doc, name, ref)
    finally:
        undo.leaveUndoContext()
        doc.removeActionLock()
        doc.unlockControllers()
