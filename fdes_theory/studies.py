"""Stored studies: seeded experiments too long for a book build, kept as data.

A study runs one experiment (a table of the thesis, a claims map) over a list
of *settings*: each a dict of the open choices it varies (``"options"``) and
whether it is the default reconstruction (``"default"``). Its result for each
setting is whatever the claims that read it need, usually a list of episode
rows. :func:`save` writes the study as JSON beside the package
(``fdes_theory/data/studies/NAME.json``) with the code version and the
reproducibility key (:func:`fdes_theory.sweep.reproducibility_key`) that made it;
:func:`load` reads it back; the claims register (:mod:`fdes_theory.claims`) judges
its claims on it; a book page re-runs a sample of the settings (:func:`rerun`) and
checks the stored numbers.

Each study has runners registered in :data:`RUNNERS` (imported only when
needed): ``run(**options)`` returns ``{"design": str, "settings": [...],
"results": [...]}``, which :func:`recompute` stores; ``one(setting)`` returns
the result of one setting, which :func:`rerun` uses.

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = save("demo", design="one setting", settings=[{"options": {}, "default": True}],
...          results=[{"rows": [1, 2]}], folder=d)
>>> load("demo", folder=d)["results"][0]["rows"]
[1, 2]
"""

from __future__ import annotations

import datetime
import hashlib
import importlib
import json
import math
from pathlib import Path

from .errors import FDESTypeError, FDESValueError

__all__ = ["FOLDER", "RUNNERS", "code_version", "default_result", "exists", "load",
           "recompute", "rerun", "save"]

FOLDER = Path(__file__).resolve().parent / "data" / "studies"

#: name → ``{"run": "module:function", "one": "module:function"}``: the functions that
#: compute the whole study and the result of one setting (see the module docstring).
RUNNERS = {name: {"run": f"fdes_theory.apps.reproduction:{name}_study",
                  "one": f"fdes_theory.apps.reproduction:{name}_one"}
           for name in ("ch3", "ch5", "ch5_labs", "ch6", "ch7")}
RUNNERS.update({name: {"run": f"fdes_theory.apps.reproduction:{name}_study"}
                for name in ("ch5_calibration",)})


def code_version() -> dict:
    """The package version and a digest of its Python sources (what made a study).

    Examples
    --------
    >>> sorted(code_version())
    ['package', 'source_sha256']
    """
    from . import __version__

    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return {"package": __version__, "source_sha256": digest.hexdigest()[:16]}


def _clean(v):
    """JSON has no NaN or infinity: store them as strings (:func:`_restore` reads them)."""
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    if hasattr(v, "item") and not hasattr(v, "__len__"):   # numpy scalars
        return _clean(v.item())
    return v


def _restore(v):
    if v in ("nan", "inf", "-inf"):
        return float(v)
    if isinstance(v, dict):
        return {k: _restore(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_restore(x) for x in v]
    return v


def _path(name: str, folder) -> Path:
    if not isinstance(name, str) or not name or "/" in name:
        raise FDESValueError(f"name: expected a study name such as 'ch5', got {name!r}")
    return Path(FOLDER if folder is None else folder) / f"{name}.json"


def save(name: str, *, design: str, settings: list, results: list, folder=None,
         meta: dict | None = None) -> Path:
    """Store a study (see the module docstring); returns the file written.

    ``settings`` and ``results`` are parallel lists; exactly one setting is the
    default (``"default": True``).
    """
    if not isinstance(settings, list) or not isinstance(results, list):
        raise FDESTypeError("settings, results: expected two lists")
    if len(settings) != len(results):
        raise FDESValueError(f"settings, results: expected one result per setting, got "
                             f"{len(settings)} settings and {len(results)} results")
    defaults = [k for k, s in enumerate(settings) if s.get("default")]
    if len(defaults) != 1:
        raise FDESValueError(f"settings: expected exactly one default setting, got "
                             f"{len(defaults)}")
    from .sweep import reproducibility_key

    doc = {"name": name, "design": design,
           "created": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d"),
           "code": code_version(), "reproducibility_key": reproducibility_key(),
           **(meta or {}),
           "settings": _clean(settings), "results": _clean(results)}
    path = _path(name, folder)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1, sort_keys=False) + "\n")
    return path


def exists(name: str, folder=None) -> bool:
    """Whether a study called ``name`` is stored."""
    return _path(name, folder).is_file()


def load(name: str, folder=None) -> dict:
    """The stored study ``name`` (NaN and infinities restored)."""
    path = _path(name, folder)
    if not path.is_file():
        raise FDESValueError(f"name: no stored study {name!r} ({path}); compute it with "
                             f"`python -m fdes_theory claims --recompute`")
    return _restore(json.loads(path.read_text()))


def default_result(study: dict):
    """The result of the study's default setting."""
    (k,) = [k for k, s in enumerate(study["settings"]) if s.get("default")]
    return study["results"][k]


def _runner(name: str, which: str = "run"):
    if name not in RUNNERS:
        raise FDESValueError(f"name: expected one of the studies {sorted(RUNNERS)}, "
                             f"got {name!r}")
    spec = RUNNERS[name].get(which)
    if spec is None:
        return None
    module, _, func = spec.partition(":")
    return getattr(importlib.import_module(module), func)


def recompute(name: str, folder=None, **options) -> dict:
    """Run the study ``name`` with its registered runner, store it and return it."""
    out = _runner(name)(**options)
    save(name, design=out["design"], settings=out["settings"], results=out["results"],
         folder=folder, meta=out.get("meta"))
    return load(name, folder)


def rerun(name: str, indices, folder=None) -> list[tuple[dict, object, object]]:
    """Re-run the stored settings at ``indices``: ``[(setting, stored, recomputed)]``.

    Uses the runner module's ``one(setting)``; compare ``stored`` with ``recomputed``
    (they are equal where the code and the machine's floating point match the study's).
    """
    study = load(name, folder)
    one = _runner(name, "one")
    if one is None:
        raise FDESValueError(f"name: the study {name!r} has no one(setting) to re-run")
    out = []
    for k in indices:
        s = study["settings"][k]
        out.append((s, study["results"][k], _restore(_clean(one(s)))))
    return out
