"""Stored navigation studies (Chapters 3 and 5): too long for a book build, kept as data.

A study is ``{"design", "settings", "results"}`` (see :mod:`fdes_theory.apps.nav_study`);
:func:`save` writes it as JSON to ``fdes_theory/data/studies/NAME.json`` with the code
version and the machine fingerprint (:func:`fdes_theory.sweep.fingerprint`) that made
it, and :func:`load` reads it back (NaN and infinities round-trip). :func:`same` compares
a re-run sample with the stored numbers: exactly on a machine with the same
fingerprint, else within a relative tolerance, and says which.

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = save("demo", {"design": "x", "settings": [], "results": [{"v": float("nan")}]}, folder=d)
>>> load("demo", folder=d)["results"][0]["v"]
nan
"""

from __future__ import annotations

import datetime
import hashlib
import json
import math
from pathlib import Path

from ..errors import FDESValueError

__all__ = ["FOLDER", "code_version", "load", "same", "save"]

FOLDER = Path(__file__).resolve().parents[1] / "data" / "studies"


def code_version() -> dict:
    """The package version and a digest of its Python sources."""
    from .. import __version__

    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return {"package": __version__, "source_sha256": digest.hexdigest()[:16]}


def _clean(v):
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    if hasattr(v, "item") and not hasattr(v, "__len__"):
        return _clean(v.item())
    return v


def _restore(v):
    if isinstance(v, str) and v in ("nan", "inf", "-inf"):
        return float(v)
    if isinstance(v, dict):
        return {k: _restore(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_restore(x) for x in v]
    return v


def save(name: str, doc: dict, *, folder: Path | None = None, seconds: float | None = None,
         made_by: str = "") -> Path:
    """Write ``doc`` with its provenance; returns the path."""
    from ..sweep import fingerprint

    folder = FOLDER if folder is None else Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = {"name": name, **doc, "code_version": code_version(), "fingerprint": fingerprint(),
           "made": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
           "seconds": seconds, "made_by": made_by}
    path = folder / f"{name}.json"
    path.write_text(json.dumps(_clean(out), indent=1))
    return path


def load(name: str, *, folder: Path | None = None) -> dict:
    """The stored study ``name``."""
    folder = FOLDER if folder is None else Path(folder)
    path = folder / f"{name}.json"
    if not path.exists():
        raise FDESValueError(f"name: no stored study {name!r} in {folder}")
    return _restore(json.loads(path.read_text()))


def same(stored_rows, new_rows, stored: dict, *, rtol: float = 0.02) -> tuple[bool, str]:
    """Whether re-run rows match stored ones: exactly when this machine's fingerprint is the
    study's, else every number within ``rtol`` (booleans and counts exactly).

    Examples
    --------
    >>> from fdes_theory.sweep import fingerprint
    >>> same([{"a": 1.0}], [{"a": 1.0}], {"fingerprint": fingerprint()})
    (True, 'identical to the last digit (same floating point)')
    """
    from ..sweep import fingerprint

    a, b = _restore(_clean(list(stored_rows))), _restore(_clean(list(new_rows)))
    if stored.get("fingerprint") == fingerprint():
        ok = _equal(a, b)
        return ok, ("identical to the last digit (same floating point)" if ok else
                    "DIFFERENT from the stored numbers on the same floating point")
    ok = all(_close(x, y, rtol) for x, y in zip(a, b, strict=True))
    return ok, (f"another machine's floating point: within {rtol:.0%}" if ok else
                f"another machine's floating point: NOT within {rtol:.0%}")


def _equal(a, b):
    if isinstance(a, float) and isinstance(b, float) and a != a and b != b:
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def _close(a, b, rtol):
    if isinstance(a, dict):
        return all(_close(a[k], b[k], rtol) for k in a)
    if isinstance(a, bool) or isinstance(a, int | str) or a is None:
        return a == b
    if isinstance(a, float):
        return (a != a and b != b) or abs(a - b) <= rtol * max(abs(a), abs(b), 1.0)
    return a == b
