"""Warnings of a calculation (table extrapolations and the like), collected per run.

A warning is never only logged: the solver returns the collected list, and the CLI prints it
and :mod:`engine.book` writes it into the workbook.  Repeated warnings of the same kind (same
table, axis and side) are merged into one line that keeps the most extreme value and a count.
"""
from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
import warnings


class TableWarning(UserWarning):
    """Issued through :mod:`warnings` when no collector runs (library use outside a solve)."""


@dataclass
class _Entry:
    message: str
    extreme: float
    count: int = 1


@dataclass
class Collector:
    """Warnings gathered during one calculation."""

    entries: dict = field(default_factory=dict)

    def add(self, key, message: str, value: float) -> None:
        e = self.entries.get(key)
        if e is None:
            self.entries[key] = _Entry(message, value)
            return
        e.count += 1
        side = key[-1] if isinstance(key, tuple) else None
        if (side == "low" and value < e.extreme) or (side == "high" and value > e.extreme):
            e.extreme, e.message = value, message

    def short_messages(self) -> list[str]:
        """One short line per warning kind, for the workbook's warnings cell."""
        out = []
        for key, e in self.entries.items():
            if isinstance(key, tuple) and len(key) == 3:
                table, axis, side = key
                out.append(f"Table {table}: {axis} {'above' if side == 'high' else 'below'} the table, "
                           f"{'up' if side == 'high' else 'down'} to {e.extreme:.6g} (extrapolated, {e.count}×)")
            else:
                out.append(e.message)
        return out

    def messages(self) -> list[str]:
        out = []
        for e in self.entries.values():
            out.append(e.message + (f" ({e.count} look-ups)" if e.count > 1 else ""))
        return out


_current: ContextVar[Collector | None] = ContextVar("tripfuel_warnings", default=None)


def warn(key, message: str, value: float = 0.0) -> None:
    """Report a warning to the collector of the running calculation.

    Outside :func:`collecting` it goes to Python's :mod:`warnings` instead, so it is never lost.
    """
    c = _current.get()
    if c is not None:
        c.add(key, message, value)
    else:
        warnings.warn(message, TableWarning, stacklevel=3)


@contextmanager
def collecting():
    """Collect the warnings raised inside the block: ``with collecting() as c: ...; c.messages()``."""
    c = Collector()
    token = _current.set(c)
    try:
        yield c
    finally:
        _current.reset(token)
