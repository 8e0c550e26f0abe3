"""Where the X_ITE files are: ``$VHC_XITE_DIR`` (a folder holding ``x_ite.min.js``,
i.e. an ``x_ite`` package's ``dist``), else ``vhdsl/viewer/node_modules/x_ite/dist``
as ``install.sh`` leaves it."""

from __future__ import annotations

import os
from pathlib import Path

HERE = Path(__file__).resolve().parent
PAGE = HERE / "page"
INSTALL = HERE / "install.sh"


def xite_dir() -> Path | None:
    """The X_ITE ``dist`` folder, or None when it is not installed."""
    candidates = []
    if os.environ.get("VHC_XITE_DIR"):
        candidates.append(Path(os.environ["VHC_XITE_DIR"]))
    candidates.append(HERE / "node_modules" / "x_ite" / "dist")
    for folder in candidates:
        if (folder / "x_ite.min.js").is_file():
            return folder.resolve()
    return None
