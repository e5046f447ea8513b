"""The writer contract: a run's complete set of cell writes, as one value (a "cell patch").

A run of the engine (``tripfuel recalc``, the LibreOffice Run button, a study) never writes a
workbook directly.  It produces a :class:`CellPatch`: the (sheet, cell, value) triples it writes
and the step-log blocks it clears first.  A writer applies that patch:

* the file writer (:mod:`engine.xlsx.write`) to an .xlsx package on disk, surgically;
* the LibreOffice writer (the extension's Run button) to the open document through UNO.

A writer applies a patch in this order: every :class:`BlockClear` (the cells of the block are
emptied: value, formula and direct formatting), then every :class:`CellWrite` in order, then
``names`` (defined names set to a reference, e.g. ``main_log_last`` -> ``main!$A$30:$H$61``: the
extent each step log now holds, which the next run clears).  An empty patch (no writes, clears
or names) writes nothing: the engine refused the workbook (see ``engine.recalc.plan``).

Both apply the same patch, so both faces show the same cells.  A patch is plain data: it
serialises to JSON (:meth:`CellPatch.to_json`) and back (:meth:`CellPatch.from_json`), which
is how it crosses from the engine's Python to LibreOffice's.

Values are numbers (finite ``int``/``float``), text, or ``None`` (the cell is emptied).  A
``style`` is a key of ``engine.layout.OWNED_STYLES`` (``"header"``, ``"section"``, ``"title"``,
``"note"``, ``"status"``: the style of the cell that key names in a fresh workbook) or ``""``
(the cell keeps the style it has; in a cleared block, the default style).
"""
from __future__ import annotations

import functools
import json
import re
import math
import numbers
from dataclasses import dataclass, field


@dataclass(frozen=True)
class CellWrite:
    """One cell written: ``sheet``, ``cell`` ("D17"), ``value`` and an optional style key."""

    sheet: str
    cell: str
    value: object = None
    style: str = ""


@dataclass(frozen=True)
class BlockClear:
    """A rectangular block emptied before the writes: ``sheet``, top-left ``anchor`` ("A30"),
    ``cols`` columns and ``rows`` rows (the extent the block may hold)."""

    sheet: str
    anchor: str
    cols: int
    rows: int


@dataclass
class CellPatch:
    """Every cell a run writes (``writes``, applied in order), the blocks it clears first
    (``clears``) and the defined names it sets last (``names``: name -> reference text).
    ``studies``: the names of the study sheets the patch writes into."""

    writes: list = field(default_factory=list)
    clears: list = field(default_factory=list)
    studies: list = field(default_factory=list)
    names: dict = field(default_factory=dict)

    def __bool__(self) -> bool:
        return bool(self.writes or self.clears or self.names)

    def sheets(self) -> list:
        """The sheets the patch writes or clears, in first-use order."""
        out = []
        for x in list(self.clears) + list(self.writes):
            if x.sheet not in out:
                out.append(x.sheet)
        return out

    def put(self, sheet: str, cell: str, value, style: str = "") -> None:
        """Append one write.  ``value`` becomes a plain ``None``/``str``/``bool``/``int``/``float``:
        a numpy scalar (``np.float64``, ``np.int64``, ``np.bool_``) is converted with its value
        unchanged, and anything else (a list, an array, a date) is refused, as is a non-finite
        number (ValueError, naming the cell)."""
        self.writes.append(CellWrite(sheet, cell, plain_value(sheet, cell, value), style))

    def clear(self, sheet: str, anchor: str, cols: int, rows: int) -> None:
        self.clears.append(BlockClear(sheet, anchor, cols, rows))

    def extend(self, other: "CellPatch") -> None:
        self.writes.extend(other.writes)
        self.clears.extend(other.clears)
        self.studies.extend(s for s in other.studies if s not in self.studies)
        self.names.update(other.names)

    def cells(self) -> dict:
        """(sheet, cell) -> value after the patch (the last write of a cell wins)."""
        return {(w.sheet, w.cell): w.value for w in self.writes}

    def to_json(self) -> str:
        return json.dumps({"writes": [[w.sheet, w.cell, w.value, w.style] for w in self.writes],
                           "clears": [[c.sheet, c.anchor, c.cols, c.rows] for c in self.clears],
                           "studies": list(self.studies), "names": dict(self.names)}, allow_nan=False)

    @classmethod
    def from_json(cls, text: str) -> "CellPatch":
        d = json.loads(text)
        return cls([CellWrite(*w) for w in d["writes"]], [BlockClear(*c) for c in d["clears"]],
                   list(d.get("studies", [])), dict(d.get("names", {})))


def plain_value(sheet: str, cell: str, value):
    """``value`` as the plain Python type a writer takes (see :meth:`CellPatch.put`)."""
    if value is None or type(value) in (str, bool, int):
        return value
    if isinstance(value, str):
        return str(value)
    if getattr(getattr(value, "dtype", None), "kind", "") == "b":   # np.bool_ (a plain bool returned above)
        return bool(value)
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        f = float(value)
        if not math.isfinite(f):
            raise ValueError(f"{sheet}!{cell}: refusing to write the non-finite number {f}")
        return f
    raise ValueError(f"{sheet}!{cell}: refusing to write a value of type {type(value).__name__}")


# --------------------------------------------------------------------------------------------
# Cell addresses (no spreadsheet library needed)
# --------------------------------------------------------------------------------------------
_ADDR = re.compile(r"^\$?([A-Za-z]{1,3})\$?(\d{1,7})$")


def col_number(letters: str) -> int:
    """1-based column number of column letters ("A" -> 1, "AA" -> 27)."""
    n = 0
    for ch in letters.upper():
        n = n * 26 + ord(ch) - 64
    return n


def col_letters(n: int) -> str:
    """Column letters of the 1-based column number ``n``."""
    s = ""
    while n > 0:
        n, r = divmod(n - 1, 26)
        s = chr(65 + r) + s
    return s


@functools.lru_cache(maxsize=65536)
def cell_rc(cell: str) -> tuple[int, int]:
    """(row, column), 1-based, of a cell address such as "D17" or "$D$17"."""
    m = _ADDR.match(cell.strip())
    if not m:
        raise ValueError(f"not a cell address: {cell!r}")
    return int(m.group(2)), col_number(m.group(1))


@functools.lru_cache(maxsize=65536)
def cell_at(row: int, col: int) -> str:
    return f"{col_letters(col)}{row}"


def range_box(text: str) -> tuple[int, int, int, int]:
    """(row1, col1, row2, col2) of "A30:H61" (or of one cell)."""
    a, _, b = text.partition(":")
    r1, c1 = cell_rc(a)
    r2, c2 = cell_rc(b) if b else (r1, c1)
    return min(r1, r2), min(c1, c2), max(r1, r2), max(c1, c2)


def block_box(anchor: str, cols: int, rows: int) -> tuple[int, int, int, int]:
    r, c = cell_rc(anchor)
    return r, c, r + rows - 1, c + cols - 1


def box_text(box) -> str:
    r1, c1, r2, c2 = box
    return f"{cell_at(r1, c1)}:{cell_at(r2, c2)}"
