"""Reading a workbook: inputs by defined name, the Appendix A tables validated cell by cell.

The reading side works through a *cell source*, a small interface that any spreadsheet can
offer: ``sheetnames``, ``value(sheet, "A1")`` / ``cell(sheet, row, col)`` (the stored content: a
number, text, a date, None, or formula text starting with "="), ``name_ref(name)`` (where a
defined name points), ``merged(sheet)`` and ``extent(sheet)``.  :class:`OpenpyxlSource` reads an
.xlsx file; a LibreOffice bridge can feed a :class:`Book` the cells of an open document through
:meth:`Book.from_source`.  Every message names sheet!cell.
"""
from __future__ import annotations

import datetime as _dt
import io
import math
import os
from pathlib import Path

import openpyxl
from openpyxl.cell.cell import MergedCell

from engine import layout
from engine.cells import describe
from engine.xlsx.checks import check_physics, stray_check
from engine.patch import cell_rc, col_letters
from engine.xlsx.areas import BIG_PART_BYTES, trimmed
from engine.xlsx.evaluate import evaluate_formula
from engine.xlsx.package import Package
from engine.xlsx.sheet import PackageError
from engine.xlsx.wind import read_wind
from macros.errors import InputError
from macros.tables import POLICIES, Table1D, Table2D

_OLE2 = b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1"   # the signature of an .xls (BIFF) file
_ODS = b"mimetypeapplication/vnd.oasis.opendocument"


def lock_file(path: Path) -> Path:
    """LibreOffice's lock file of ``path`` (present while the file is open there)."""
    path = Path(path)
    return path.with_name(f".~lock.{path.name}#")


def lock_files(path: Path) -> list:
    """Every lock file that says ``path`` is open: LibreOffice's ``.~lock.NAME#`` and Excel's owner
    file ``~$NAME`` (Excel shortens a long name by its first two characters), beside the path
    and beside the file a symlink points at."""
    out = []
    for p in dict.fromkeys([Path(path), Path(os.path.realpath(path))]):
        out += [lock_file(p), p.with_name(f"~${p.name}")]
        if len(p.name) > 2:
            out.append(p.with_name(f"~${p.name[2:]}"))
    return list(dict.fromkeys(out))


def refuse_format(path: Path, data: bytes) -> None:
    """An .ods or .xls workbook is refused with the two ways to run it (exit 2)."""
    kind = None
    if path.suffix.lower() in (".ods", ".fods", ".ots") or _ODS in data[:100]:
        kind = "an OpenDocument spreadsheet (.ods)"
    elif path.suffix.lower() in (".xls", ".xlt") or data[:8] == _OLE2:
        kind = "an Excel 97-2003 workbook (.xls)"
    if kind:
        raise InputError(f"{path}: {kind}; tripfuel reads and writes .xlsx (and .xlsm) files only: use the "
                         f"Run button of the tripfuel extension in LibreOffice, or save the file as .xlsx "
                         f"(File > Save As, Excel 2007-365) and run tripfuel on that; nothing was written")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class OpenpyxlSource:
    """The cell source of an .xlsx loaded with openpyxl (formulas kept as text)."""

    def __init__(self, wb, areas: dict | None = None):
        self.wb = wb
        self.sheetnames = list(wb.sheetnames)
        self._upper = {k.upper(): k for k in wb.defined_names}
        self.areas = areas or {}   # sheet -> (last row, last column) read of a trimmed sheet
        self._sheet_cells = {}     # sheet -> its worksheet's cell dict (openpyxl's wb[name] is a linear search)

    def cell(self, sheet: str, row: int, col: int):
        area = self.areas.get(sheet)
        if area is not None and (row > area[0] or col > area[1]):
            raise InputError(f"{sheet}!{col_letters(col)}{row}: outside the area tripfuel reads of sheet {sheet} "
                             f"(A1:{col_letters(area[1])}{area[0]}), which holds more than "
                             f"{BIG_PART_BYTES // 2 ** 20} MB of cells; refer to cells inside it")
        cells = self._sheet_cells.get(sheet)
        if cells is None:
            cells = self._sheet_cells[sheet] = self.wb[sheet]._cells
        c = cells.get((row, col))   # never creates the cell
        return None if c is None else c.value

    def value(self, sheet: str, ref: str):
        return self.cell(sheet, *cell_rc(ref))

    def number_format(self, sheet: str, ref: str) -> str:
        """The cell's number format ('General' for a cell that does not exist)."""
        c = self.wb[sheet]._cells.get(cell_rc(ref))
        return "General" if c is None else (c.number_format or "General")

    def name_ref(self, name: str):
        """(sheet, range without $) of a defined name; ("", text) if it points at no cell; None if
        the workbook does not define it (looked up as written, then without case)."""
        dn = self.wb.defined_names.get(name)
        if dn is None and name.upper() in self._upper:
            dn = self.wb.defined_names.get(self._upper[name.upper()])
        if dn is None:
            return None
        try:
            dests = list(dn.destinations)
        except Exception:  # a #REF! or an expression
            dests = []
        if not dests:
            return "", str(dn.attr_text)
        sheet, rng = dests[0]
        return sheet, rng.replace("$", "")

    def merged(self, sheet: str) -> list:
        return [str(r) for r in self.wb[sheet].merged_cells.ranges] if sheet in self.sheetnames else []

    def extent(self, sheet: str) -> tuple[int, int]:
        ws = self.wb[sheet]
        return ws.max_row, ws.max_column

    def apply(self, patch) -> None:
        """The patch's values in memory (for the result formulas of the console summary)."""
        for c in patch.clears:
            if c.sheet in self.sheetnames:
                r0, c0 = cell_rc(c.anchor)
                cells = self.wb[c.sheet]._cells
                for key in [k for k in cells if r0 <= k[0] < r0 + c.rows and c0 <= k[1] < c0 + c.cols]:
                    del cells[key]
        for w in patch.writes:
            if w.sheet in self.sheetnames:
                cell = self.wb[w.sheet][w.cell]
                if not isinstance(cell, MergedCell):
                    cell.value = w.value


class Book:
    """A workbook opened for reading (formulas kept as written).

    ``data`` and ``stat``: the bytes read and the file's status then (the file writer patches
    those bytes, and checks that the file still holds them before it renames)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        if not self.path.exists():
            raise InputError(f"{self.path}: no such file")
        if self.path.is_dir():
            raise InputError(f"{self.path}: is a folder, not an .xlsx workbook")
        if not self.path.is_file():   # a FIFO, a device, a socket: reading it could wait forever
            raise InputError(f"{self.path}: is not a regular file (a pipe or a device); give an .xlsx workbook")
        try:
            with open(self.path, "rb") as fh:
                self.stat = os.fstat(fh.fileno())
                self.data = fh.read()
        except PermissionError:
            raise InputError(f"{self.path}: cannot be read (permission denied)") from None
        except OSError as exc:
            raise InputError(f"{self.path}: cannot be read ({exc.strerror or type(exc).__name__})") from None
        refuse_format(self.path, self.data)
        try:
            sheets = Package(self.data).sheets
        except PackageError:
            sheets = {}   # openpyxl below says what is wrong
        data, self.areas = trimmed(self.data, sheets)   # a large sheet: its declared area only
        try:
            self.wb = openpyxl.load_workbook(io.BytesIO(data), data_only=False)
        except Exception as exc:  # zipfile.BadZipFile, KeyError, InvalidFileException, ...
            raise InputError(f"{self.path}: not a readable .xlsx workbook ({type(exc).__name__}: "
                             f"{str(exc).splitlines()[0] if str(exc) else 'corrupt'}); give an .xlsx file "
                             f"saved by Excel or LibreOffice (Excel 2007-365 format)") from None
        self.src = OpenpyxlSource(self.wb, self.areas)

    @classmethod
    def from_source(cls, src, path: Path | str = "(document)") -> "Book":
        """A Book over any cell source (e.g. the cells of a document open in LibreOffice)."""
        self = cls.__new__(cls)
        self.path, self.src, self.wb, self.data, self.stat = Path(path), src, getattr(src, "wb", None), None, None
        self.areas = {}
        return self

    # -- defined names ------------------------------------------------------------------------
    @property
    def sheetnames(self) -> list:
        return list(self.src.sheetnames)

    def name_ref(self, name: str):
        return self.src.name_ref(name)

    def merged(self, sheet: str) -> list:
        return self.src.merged(sheet)

    def has_name(self, name: str) -> bool:
        """Whether the workbook defines ``name`` (optional fields of older workbooks may lack it)."""
        return self.src.name_ref(name) is not None

    def locate(self, name: str) -> tuple[str, str]:
        """(sheet, top-left cell) of a defined name; a missing name is an InputError."""
        ref = self.src.name_ref(name)
        if ref is None:
            where = layout.all_defined_names().get(name, "?")
            raise InputError(f"defined name '{name}' is missing from the workbook (it should point at {where}); "
                             f"restore it, or rebuild the workbook with 'make workbook'")
        sheet, rng = ref
        if not sheet:
            raise InputError(f"defined name '{name}' does not point at a cell ({rng})")
        if sheet not in self.src.sheetnames:
            raise InputError(f"defined name '{name}' points at sheet '{sheet}', which does not exist")
        return sheet, rng.split(":")[0]

    # -- inputs -------------------------------------------------------------------------------
    def raw_value(self, name: str):
        """(value, 'Sheet!A1', formula text or None) of a named cell; formulas are evaluated."""
        sheet, cell = self.locate(name)
        v = self.src.value(sheet, cell)
        ref = f"{sheet}!{cell}"
        if isinstance(v, str) and v.startswith("="):
            return evaluate_formula(self.src, sheet, cell, v), ref, v
        return v, ref, None

    def number_format(self, name: str) -> str:
        """The number format of a named cell (a source that does not know formats: 'General')."""
        sheet, cell = self.locate(name)
        fmt = getattr(self.src, "number_format", None)
        return fmt(sheet, cell) if fmt else "General"


    # -- tables -------------------------------------------------------------------------------
    def read_tables(self) -> dict:
        """Every Appendix A table as a Table1D/Table2D; the polar A.15+A.16 merged under 'polar'.

        A.3 is returned only if its grid holds data.  Errors name sheet!cell.
        """
        out = {}
        for spec in layout.TABLES:
            if spec.sheet not in self.src.sheetnames:
                raise InputError(f"sheet '{spec.sheet}' (Table {spec.key}, {spec.title}) is missing from the workbook; "
                                 f"restore it, e.g. copy it from a fresh 'make workbook'")
            t = self._read_table(spec)
            if t is not None:
                out[spec.key] = t
                self._stray(spec, t)
        out["polar"] = self._merge_polar(out.pop("A.15"), out.pop("A.16"))
        return out

    def _stray(self, spec, t) -> None:
        sheet, anchor = self.locate(spec.name)
        stray_check(self.src, sheet, spec, anchor, t)
    def read_wind(self):
        """The Wind sheet as a macros.wind.WindProfile, or None (engine.xlsx.wind)."""
        return read_wind(self)

    def _policy(self, spec) -> str:
        sheet, cell = self.locate(spec.policy_name)
        v = self.src.value(sheet, cell)
        v = (v or "").strip().lower() if isinstance(v, str) else v
        if v not in POLICIES:
            raise InputError(f"{sheet}!{cell}: out-of-table policy {v!r} of Table {spec.key}; "
                             f"allowed: {' or '.join(POLICIES)}")
        return v

    def _read_table(self, spec):
        sheet, anchor = self.locate(spec.name)
        ws = None   # cells come from the source
        cell_of = self.src.cell
        r0, c0 = cell_rc(anchor)
        policy = self._policy(spec)

        def ref(r, c):
            return f"{sheet}!{col_letters(c)}{r}"

        def val(r, c):
            return cell_of(sheet, r, c)

        def number(r, c, what):
            v = val(r, c)
            if isinstance(v, str) and v.strip() == "":
                v = None
            if v is None:
                return None
            if isinstance(v, (_dt.datetime, _dt.date, _dt.time, _dt.timedelta)):
                raise InputError(f"{ref(r, c)}: {describe(v)} where {what} belongs (Table {spec.key}); "
                                 f"table cells hold numbers")
            if isinstance(v, str) and v.startswith("="):
                raise InputError(f"{ref(r, c)}: a formula in Table {spec.key}; table cells must hold numbers")
            if not _is_number(v):
                raise InputError(f"{ref(r, c)}: {describe(v)} is not a number ({what} of Table {spec.key})")
            return float(v)

        # row axis (down from the anchor)
        rows, r = [], r0 + 1
        while number(r, c0, spec.row_axis[2]) is not None:
            rows.append(number(r, c0, spec.row_axis[2]))
            r += 1
        if spec.kind == "1d":
            return self._read_1d(spec, ws, sheet, r0, c0, rows, policy, number, ref)
        cols, c = [], c0 + 1
        while number(r0, c, spec.col_axis[2]) is not None:
            cols.append(number(r0, c, spec.col_axis[2]))
            c += 1
        if spec.optional and not rows and not cols:
            if any(_is_number(cell_of(sheet, rr, cc)) for rr in range(r0, r0 + 40) for cc in range(c0, c0 + 20)):
                raise InputError(f"{ref(r0, c0 + 1)}: Table {spec.key} holds numbers but no axis; put the "
                                 f"{spec.col_axis[2]} in row {r0} from column {col_letters(c0 + 1)} and the "
                                 f"{spec.row_axis[2]} in column {col_letters(c0)} from row {r0 + 1}")
            return None
        if len(rows) < 2:
            raise InputError(f"{ref(r0 + 1 + len(rows), c0)}: Table {spec.key} needs at least two "
                             f"{spec.row_axis[2]} values in column {col_letters(c0)}")
        if len(cols) < 2:
            raise InputError(f"{ref(r0, c0 + 1 + len(cols))}: Table {spec.key} needs at least two "
                             f"{spec.col_axis[2]} values in row {r0}")
        self._increasing(rows, [ref(r0 + 1 + i, c0) for i in range(len(rows))], spec, spec.row_axis[2])
        self._increasing(cols, [ref(r0, c0 + 1 + j) for j in range(len(cols))], spec, spec.col_axis[2])
        values = []
        for i in range(len(rows)):
            rr = r0 + 1 + i
            row = [number(rr, c0 + 1 + j, spec.value) for j in range(len(cols))]
            extra = val(rr, c0 + 1 + len(cols))
            if extra is not None and str(extra).strip() != "":
                raise InputError(f"{ref(rr, c0 + 1 + len(cols))}: a value beyond the last column header "
                                 f"({ref(r0, c0 + len(cols))}) of Table {spec.key}: wrong shape")
            idx = [j for j, v in enumerate(row) if v is not None]
            if not spec.blanks and len(idx) != len(cols):
                j = next(j for j, v in enumerate(row) if v is None)
                raise InputError(f"{ref(rr, c0 + 1 + j)}: blank cell in Table {spec.key}, which has no blank cells")
            if len(idx) < 2:
                raise InputError(f"{ref(rr, c0)}: row {rows[i]:g} of Table {spec.key} needs at least two numbers")
            if idx[-1] - idx[0] + 1 != len(idx):
                j = next(j for j in range(idx[0], idx[-1]) if row[j] is None)
                raise InputError(f"{ref(rr, c0 + 1 + j)}: blank cell between numbers in Table {spec.key}; "
                                 f"blanks may only stand at the ends of a row")
            for j in idx:
                check_physics(spec, row[j], ref(rr, c0 + 1 + j))
            values.append(row)
        below = r0 + 1 + len(rows)
        for j in range(len(cols)):
            v = val(below, c0 + 1 + j)
            if v is not None and str(v).strip() != "":
                raise InputError(f"{ref(below, c0 + 1 + j)}: a value below the last row of Table {spec.key} "
                                 f"without a {spec.row_axis[2]} label in {ref(below, c0)}: wrong shape")
        return Table2D(spec.key, spec.title, spec.row_axis[0], spec.row_axis[1], spec.col_axis[0],
                       spec.col_axis[1], rows, cols, values, policy, spec.value, "", sheet)

    def _read_1d(self, spec, ws, sheet, r0, c0, xs, policy, number, ref):
        if len(xs) < 2:
            raise InputError(f"{ref(r0 + 1 + len(xs), c0)}: Table {spec.key} needs at least two rows")
        self._increasing(xs, [ref(r0 + 1 + i, c0) for i in range(len(xs))], spec, spec.row_axis[2])
        cols = {}
        for k, (name, _unit, label) in enumerate(spec.columns):
            vals = []
            for i in range(len(xs)):
                v = number(r0 + 1 + i, c0 + 1 + k, label)
                if v is None:
                    raise InputError(f"{ref(r0 + 1 + i, c0 + 1 + k)}: blank cell in Table {spec.key}, which has no blank cells")
                check_physics(spec, v, ref(r0 + 1 + i, c0 + 1 + k), name)
                vals.append(v)
            cols[name] = vals
        return Table1D(spec.key, spec.title, spec.row_axis[0], spec.row_axis[1], xs, cols, policy, sheet)

    @staticmethod
    def _increasing(axis, refs, spec, label):
        for i in range(1, len(axis)):
            if not axis[i] > axis[i - 1]:
                raise InputError(f"{refs[i]}: {label} {axis[i]:g} is not greater than {axis[i - 1]:g} in "
                                 f"{refs[i - 1]}; the axes of Table {spec.key} must increase strictly")

    @staticmethod
    def _merge_polar(a: Table2D, b: Table2D) -> Table2D:
        """Tables A.15 and A.16 as one polar (two halves of one drag polar: docs/THESIS_NOTES.md)."""
        if a.rows != b.rows:
            raise InputError(f"{b.sheet}!A8: the Mach rows of Table A.16 must equal those of Table A.15 "
                             f"(the two halves of one polar)")
        if not b.cols[0] > a.cols[-1]:
            raise InputError(f"{b.sheet}!B7: the first CL of Table A.16 ({b.cols[0]:g}) must exceed the last CL "
                             f"of Table A.15 ({a.cols[-1]:g})")
        values = [list(ra) + list(rb) for ra, rb in zip(a.values, b.values)]
        policy = "error" if "error" in (a.policy, b.policy) else "extrapolate"
        return Table2D("A.15/A.16", "High speed drag polar", a.row_name, a.row_unit, a.col_name, a.col_unit,
                       a.rows, a.cols + b.cols, values, policy, a.value_name, "", f"{a.sheet}/{b.sheet}")

    def formula_values(self, refs: list[tuple[str, str]]) -> dict:
        """Values of formula cells [(sheet, cell)] of this workbook, computed with ``formulas``."""
        out = {}
        for sh, c in refs:
            v = self.src.value(sh, c)
            out[(sh, c)] = evaluate_formula(self.src, sh, c, v) if isinstance(v, str) and v.startswith("=") else v
        return out
