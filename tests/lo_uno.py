"""The tests' and the bench's handle on a headless LibreOffice driven over UNO (lo/session.py serve).

The project's venv Python has no ``uno``; LibreOffice's Python (/usr/bin/python3 with python3-uno)
runs lo/session.py, which starts ONE soffice with the given profile and answers JSON-line
commands.  :class:`LibreOffice` starts it, sends commands, and ends soffice by its pid.
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SESSION = ROOT / "lo" / "session.py"
LO_PYTHON = os.environ.get("TRIPFUEL_LO_PYTHON", "/usr/bin/python3")
URI = "vnd.sun.star.script:tripfuel.oxt|python|tripfuel.py${}?language=Python&location=user:uno_packages"


def uno_python() -> str:
    """'' when LibreOffice's Python can import uno (python3-uno; no soffice needed), else why not."""
    if not os.access(LO_PYTHON, os.X_OK):
        return f"{LO_PYTHON} (LibreOffice's Python) is missing"
    r = subprocess.run([LO_PYTHON, "-c", "import uno"], capture_output=True)
    if r.returncode:
        return f"python3-uno is not installed (import uno fails in {LO_PYTHON})"
    return ""


def available() -> str:
    """'' when LibreOffice, its Python and python3-uno are there, else why not."""
    if shutil.which("soffice") is None:
        return "LibreOffice (soffice) is not installed; .ci/run installs libreoffice-calc-nogui"
    why = uno_python()
    if why:
        return why
    if not Path("/usr/lib/libreoffice/program/pythonscript.py").exists():
        return "libreoffice-script-provider-python is not installed (Python macros cannot run)"
    return ""


class LOError(RuntimeError):
    pass


class LibreOffice:
    """One headless soffice with ``profile``; ``call(op, **args)`` -> reply dict."""

    def __init__(self, profile: Path, timeout_s: float = 300.0):
        env = dict(os.environ)
        self.proc = subprocess.Popen([LO_PYTHON, str(SESSION), "serve", "--profile", str(profile)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env,
                                     start_new_session=True)
        first = json.loads(self.proc.stdout.readline() or '{"ok": false}')
        if not first.get("ok"):
            self.close()
            raise LOError("lo/session.py serve did not start")
        self.soffice_pid = first["pid"]

    def call(self, op: str, **args) -> dict:
        self.proc.stdin.write(json.dumps({"op": op, **args}) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise LOError(f"{op}: the LibreOffice session ended")
        res = json.loads(line)
        if not res.pop("ok"):
            raise LOError(f"{op}: {res['error']}\n{res.get('trace', '')}")
        return res

    def invoke(self, doc: str, func: str, with_doc: bool = True) -> dict:
        return self.call("invoke", doc=doc, uri=URI.format(func), with_doc=with_doc)

    def close(self) -> None:
        """quit (soffice terminated by the session), then SIGKILL of soffice's and the session's
        process groups by pid, whatever happened."""
        try:
            if self.proc.poll() is None:
                self.proc.stdin.write('{"op": "quit"}\n')
                self.proc.stdin.flush()
                self.proc.wait(timeout=30)
        except Exception:
            pass
        for pid in (getattr(self, "soffice_pid", None), self.proc.pid):
            if pid:
                try:
                    os.killpg(pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
        try:
            self.proc.wait(timeout=10)
        except Exception:
            pass
