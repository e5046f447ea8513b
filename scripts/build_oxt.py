"""``make lo``: build the LibreOffice extension build/tripfuel.oxt from lo/ (README "LibreOffice").

The extension records the engine it drives in engine.json: this repository's path and its venv's
Python.  The path is this checkout's, so an .oxt is built here for this machine (``make
lo-install`` builds and installs it); a moved repository or a missing venv gets a message in
LibreOffice saying what to do.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "lo"
FILES = ("META-INF/manifest.xml", "description.xml", "description-en.txt", "Addons.xcu", "CalcWindowState.xcu", "python/tripfuel.py",
         "python/pythonpath/tripfuel_engine.py", "python/pythonpath/tripfuel_uno.py")


def engine_record(python: Path) -> dict:
    """engine.json: where the engine is, how to call it, and the cells the extension itself needs
    (the status cell for its own messages; the cells whose style a patch's style key names)."""
    sys.path.insert(0, str(ROOT))
    from engine import layout
    status = next(f for f in layout.OUTPUT_FIELDS if f.name == "status_out")
    return {"repo": str(ROOT), "python": str(python), "argv": ["-m", "engine.lo_bridge"],
            "status_cell": [status.sheet, status.cell],
            "styles": {k: list(v) for k, v in getattr(layout, "OWNED_STYLES", {}).items()}}


def version() -> str:
    m = re.search(r'^version\s*=\s*"([^"]+)"', (ROOT / "pyproject.toml").read_text(encoding="utf-8"), re.M)
    return m.group(1) if m else "0.0.0"


def build(out: Path, python: Path) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".oxt.tmp")
    engine = engine_record(python)
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name in FILES:
            data = (SRC / name).read_text(encoding="utf-8")
            if name == "description.xml":
                data = data.replace("@VERSION@", version())
            z.writestr(name, data)
        z.writestr("engine.json", json.dumps(engine, indent=1) + "\n")
    tmp.replace(out)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-o", "--out", default=str(ROOT / "build" / "tripfuel.oxt"))
    p.add_argument("--python", default=str(ROOT / ".venv" / "bin" / "python"),
                   help="the engine's Python (default: this repository's venv)")
    a = p.parse_args(argv)
    out = build(Path(a.out), Path(a.python).absolute())
    print(f"built {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
