"""Numba's on-disk caches, dropped whenever any of railsim's compiled sources changes.

numba caches a compiled function together with everything it inlined or linked from other modules,
but it checks only the function's own source file for changes (numba's cache index holds that
file's time stamp). A compiled kernel in vehicle/kernel.py would so keep running the old code of
vehicle/elements.py or wheelrail/kernel.py after an edit there. The guard keeps one stamp (the
sizes and times of the compiled sources: every module that imports numba, and the railsim modules
they import, whose functions and constants numba may have frozen in) beside the caches and, when it
no longer matches, removes every railsim cache file first. Edits elsewhere (jobs, reports, the
schema) leave the caches alone. Installed releases never trip it (their files do
not change); developers' edits do, and cost one recompilation (about a minute) after each.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
STAMP = PACKAGE / "__pycache__" / "numba_sources.stamp"


_NUMBA = re.compile(r"^\s*(from numba\b|import numba\b)", re.MULTILINE)
_IMPORT = re.compile(r"^\s*from railsim((?:\.\w+)*) import ([\w, ]+)|^\s*import railsim((?:\.\w+)+)", re.MULTILINE)


def _module_path(dotted: str) -> Path | None:
    """The source file of railsim module ``dotted`` ("" for the package, ".vehicle.kernel", ...)."""
    base = PACKAGE.joinpath(*dotted.strip(".").split(".")) if dotted.strip(".") else PACKAGE
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def compiled_sources() -> list[Path]:
    """The modules that import numba and, transitively, the railsim modules those import."""
    texts = {path: path.read_text(encoding="utf-8", errors="replace") for path in PACKAGE.rglob("*.py")}
    pending = [path for path, text in texts.items() if _NUMBA.search(text)]
    found: set[Path] = set()
    while pending:
        path = pending.pop()
        if path in found:
            continue
        found.add(path)
        for package, names, plain in _IMPORT.findall(texts.get(path, "")):
            targets = [plain] if plain else [package] + [f"{package}.{name.strip()}" for name in names.split(",")]
            for dotted in targets:
                target = _module_path(dotted)
                if target is not None and target not in found and target.name != "__init__.py":
                    pending.append(target)
    return sorted(found)


def _stamp() -> str:
    digest = hashlib.sha1()
    for path in compiled_sources():
        status = path.stat()
        digest.update(f"{path.relative_to(PACKAGE)}:{status.st_size}:{status.st_mtime_ns}\n".encode())
    return digest.hexdigest()


def guard() -> bool:
    """Remove railsim's numba cache files if any source changed since the stamp; True if it did."""
    if os.environ.get("NUMBA_CACHE_DIR"):  # caches kept elsewhere: not ours to manage
        return False
    try:
        stamp = _stamp()
        if STAMP.exists() and STAMP.read_text() == stamp:
            return False
        for cache in list(PACKAGE.rglob("*.nbi")) + list(PACKAGE.rglob("*.nbc")):
            cache.unlink(missing_ok=True)
        STAMP.parent.mkdir(exist_ok=True)
        partial = STAMP.with_suffix(f".{os.getpid()}")
        partial.write_text(stamp)
        partial.replace(STAMP)
        return True
    except OSError:  # a read-only installation: its sources do not change either
        return False
