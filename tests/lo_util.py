"""Headless LibreOffice for the tests: open a workbook, recalculate EVERY formula, save it again.

LibreOffice normally trusts the cached values of an .xlsx (``OOXMLRecalcMode``: "never" or "ask"),
so a plain ``--convert-to`` would only copy whatever value a cell last held.  Here every call uses
a project-owned, throwaway user profile (``-env:UserInstallation=file:///tmp/...``, one per test
session and recalc mode) whose ``registrymodifications.xcu`` sets
``/org.openoffice.Office.Calc/Formula/Load`` ``OOXMLRecalcMode`` and ``ODFRecalcMode`` to 0
("always recalculate"), so the file LibreOffice writes holds LibreOffice's own results.

Every soffice run is limited in time; on a time-out its whole process group (the ``soffice``
script, ``oosplash`` and ``soffice.bin``, all started here) is killed.  It works as root without a
display (CI): nothing of the caller's LibreOffice profile or HOME is touched.
"""
from __future__ import annotations

import atexit
import os
import shutil
import signal
import subprocess
import tempfile
import threading
from pathlib import Path

SOFFICE = shutil.which("soffice")
TIMEOUT_S = 120.0
XLSX_FILTER = "Calc MS Excel 2007 XML"
FILTERS = {"xlsx": f"xlsx:{XLSX_FILTER}", "ods": "ods:calc8", "pdf": "pdf:calc_pdf_Export"}
RECALC_MODES = {"always": 0, "never": 1, "ask": 2}

_XCU = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry" xmlns:xs="http://www.w3.org/2001/XMLSchema" \
xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode" oor:op="fuse">\
<value>{mode}</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode" oor:op="fuse">\
<value>{mode}</value></prop></item>
</oor:items>
"""

_lock = threading.Lock()
_root: Path | None = None
_profiles: dict[str, Path] = {}


class LibreOfficeError(RuntimeError):
    """soffice failed, timed out, or wrote no output."""


def available() -> bool:
    return SOFFICE is not None


def _session_root() -> Path:
    """One temporary folder per process (profiles, a private HOME, staging); removed at exit."""
    global _root
    if _root is None:
        _root = Path(tempfile.mkdtemp(prefix="tripfuel-lo-"))
        atexit.register(shutil.rmtree, _root, ignore_errors=True)
    return _root


def profile(recalc: str = "always") -> Path:
    """The throwaway user profile of this session for ``recalc`` (always/never/ask)."""
    if recalc not in RECALC_MODES:
        raise ValueError(f"recalc {recalc!r} not one of {', '.join(RECALC_MODES)}")
    if recalc not in _profiles:
        p = _session_root() / f"profile-{recalc}"
        (p / "user").mkdir(parents=True, exist_ok=True)
        (p / "user" / "registrymodifications.xcu").write_text(_XCU.format(mode=RECALC_MODES[recalc]),
                                                               encoding="utf-8")
        _profiles[recalc] = p
    return _profiles[recalc]


def _env() -> dict:
    env = dict(os.environ)
    home = _session_root() / "home"
    home.mkdir(exist_ok=True)
    # a private HOME/XDG dirs: root in CI may have an unwritable or odd HOME; never touch the real one
    env.update(HOME=str(home), XDG_CONFIG_HOME=str(home / ".config"), XDG_CACHE_HOME=str(home / ".cache"),
               XDG_DATA_HOME=str(home / ".local" / "share"), SAL_USE_VCLPLUGIN="svp")
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    return env


def _run(args: list[str], timeout: float) -> subprocess.CompletedProcess:
    """Run soffice in its own process group; kill that group on a time-out (and after a normal end)."""
    proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=_env(), start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        _kill_group(proc.pid)
        out, err = proc.communicate()
        raise LibreOfficeError(f"soffice timed out after {timeout:g} s: {' '.join(args)}\n"
                               f"{err.decode(errors='replace')[-2000:]}") from None
    _kill_group(proc.pid)  # stragglers of our own group (soffice.bin outliving the script), if any
    return subprocess.CompletedProcess(args, proc.returncode, out.decode(errors="replace"),
                                       err.decode(errors="replace"))


def _kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def lo_convert_many(srcs, fmt: str, dst_dir, recalc: str = "always", timeout: float = TIMEOUT_S) -> list[Path]:
    """Open every file of ``srcs`` in ONE headless LibreOffice run and save it as ``fmt`` into ``dst_dir``.

    ``fmt``: xlsx, ods, pdf (or a full ``ext:Filter`` string).  The stems of ``srcs`` must differ.
    Returns the written paths (``dst_dir/<stem>.<ext>``), in the order of ``srcs``.
    """
    if SOFFICE is None:
        raise LibreOfficeError("soffice is not installed")
    srcs = [Path(s).resolve() for s in srcs]
    stems = [s.stem for s in srcs]
    if len(set(stems)) != len(stems):
        raise ValueError(f"the file stems must differ: {stems}")
    for s in srcs:
        if not s.is_file():
            raise FileNotFoundError(s)
    target = FILTERS.get(fmt, fmt)
    ext = target.split(":", 1)[0]
    dst_dir = Path(dst_dir)
    dst_dir.mkdir(parents=True, exist_ok=True)
    with _lock:
        stage = Path(tempfile.mkdtemp(prefix="out-", dir=_session_root()))
        try:
            args = [SOFFICE, f"-env:UserInstallation={profile(recalc).as_uri()}", "--headless", "--invisible",
                    "--norestore", "--nologo", "--nodefault", "--nolockcheck",
                    "--convert-to", target, "--outdir", str(stage), *map(str, srcs)]
            res = _run(args, timeout)
            outs = []
            for s in srcs:
                produced = stage / f"{s.stem}.{ext}"
                if res.returncode != 0 or not produced.is_file() or produced.stat().st_size == 0:
                    raise LibreOfficeError(f"soffice wrote no {produced.name} (exit {res.returncode}):\n"
                                           f"stdout: {res.stdout[-2000:]}\nstderr: {res.stderr[-2000:]}")
                dst = dst_dir / produced.name
                shutil.move(str(produced), dst)
                outs.append(dst)
            return outs
        finally:
            shutil.rmtree(stage, ignore_errors=True)


def lo_convert(src, fmt: str, dst_dir, recalc: str = "always", timeout: float = TIMEOUT_S) -> Path:
    """``src`` opened in LibreOffice (full recalculation by default) and saved as ``fmt`` in ``dst_dir``."""
    return lo_convert_many([src], fmt, dst_dir, recalc=recalc, timeout=timeout)[0]


def lo_recalc_copy(src, dst_dir, timeout: float = TIMEOUT_S) -> Path:
    """``src`` (.xlsx) opened in headless LibreOffice with a FORCED full recalculation and saved as
    .xlsx (filter "Calc MS Excel 2007 XML") in ``dst_dir``; returns the new file (same name)."""
    return lo_convert(src, "xlsx", dst_dir, recalc="always", timeout=timeout)


def lo_recalc_copies(srcs, dst_dir, timeout: float = TIMEOUT_S) -> list[Path]:
    """:func:`lo_recalc_copy` of several files in one soffice run (each run costs seconds)."""
    return lo_convert_many(srcs, "xlsx", dst_dir, recalc="always", timeout=timeout)
