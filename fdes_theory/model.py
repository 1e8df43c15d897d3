"""Reading a fuzzy automaton from a JSON model file (the ``step`` command's input).

A model is a JSON object with ``state`` (N numbers), ``events`` (E matrices
N×N, possibilities already in them) and optionally ``observability_degrees``
(one d_e per event), ``L`` and ``W`` (N×N). Every problem is reported as an
:class:`~fdes_theory.errors.FDESError` naming the field.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .automaton import FuzzyAutomaton
from .errors import FDESTypeError, FDESValueError, fuzzy_array

__all__ = ["load_model", "model_from_dict"]

_FIELDS = {"state", "events", "observability_degrees", "L", "W"}


def load_model(path, *, exact: bool = False) -> FuzzyAutomaton:
    """Read and validate a model file.

    Examples
    --------
    >>> import json, tempfile, os
    >>> with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
    ...     json.dump({"state": [1, 0], "events": [[[0, 1], [0, 1]]]}, f)
    >>> load_model(f.name).step().next_state.tolist()
    [0.0, 1.0]
    >>> os.remove(f.name)
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FDESValueError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise FDESValueError(f"{path}: cannot read the file ({exc})") from None
    try:
        data = json.loads(text)  # NaN/Infinity load as floats; validation names the field
    except json.JSONDecodeError as exc:
        raise FDESValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno}, "
                             f"column {exc.colno})") from None
    except RecursionError:
        raise FDESValueError(f"{path}: not a model (JSON nested too deeply)") from None
    return model_from_dict(data, exact=exact)


def model_from_dict(data, *, exact: bool = False) -> FuzzyAutomaton:
    """Validate a parsed model and build its :class:`FuzzyAutomaton`."""
    if not isinstance(data, dict):
        raise FDESTypeError(f"model: expected a JSON object, got {type(data).__name__}")
    unknown = sorted(set(data) - _FIELDS)
    if unknown:
        raise FDESValueError(f"{unknown[0]}: unknown field (expected some of "
                             f"{', '.join(sorted(_FIELDS))})")
    for name in ("state", "events"):
        if name not in data:
            raise FDESValueError(f"{name}: missing required field")
    state = _array(data["state"], "state", 1, exact)
    n = state.shape[0]
    events = data["events"]
    if not isinstance(events, list) or not events:
        raise FDESValueError("events: expected a non-empty list of N×N matrices")
    mats = [_matrix(ev, f"events[{e}]", n, exact) for e, ev in enumerate(events)]
    degrees = data.get("observability_degrees")
    if degrees is not None:
        degrees = _array(degrees, "observability_degrees", 1, exact)
        if degrees.shape[0] != len(mats):
            raise FDESValueError(f"observability_degrees: expected one degree per event "
                                 f"({len(mats)}), got {degrees.shape[0]}")
    L = None if data.get("L") is None else _matrix(data["L"], "L", n, exact)
    W = None if data.get("W") is None else _matrix(data["W"], "W", n, exact)
    return FuzzyAutomaton(np.stack(mats), state, degrees, L=L, W=W)


def _array(value, name, ndim, exact):
    """``fuzzy_array`` for one field, checked as floats first.

    The float check gives the same messages with and without ``exact`` (an
    integer too large for a float is reported as such, not printed in full).
    """
    arr = fuzzy_array(value, name, ndim=ndim)
    return fuzzy_array(value, name, ndim=ndim, exact=True) if exact else arr


def _matrix(value, name, n, exact):
    m = _array(value, name, 2, exact)
    if m.shape != (n, n):
        raise FDESValueError(f"{name}: expected a {n}×{n} matrix to match the state's "
                             f"{n} components, got shape {m.shape}")
    return m
