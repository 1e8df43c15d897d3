"""The toolkit's errors, and the helpers that validate input at the boundary.

Every public function checks its input with these helpers, so a mistake is
reported with the argument's name and what was expected, never as a traceback
from inside numpy. A value of the wrong type raises :class:`FDESTypeError`, a
value of the right type but the wrong shape or range :class:`FDESValueError`.

- :func:`fuzzy_array`: possibilities in [0, 1] (states, events, L, W, ...);
- :func:`real_array`, :func:`real_number`: finite real numbers (readings, angles);
- :func:`count`, :func:`boolean`, :func:`sequence`: whole numbers, flags, and
  non-empty lists of objects such as membership functions or behaviours;
- :func:`choice`: one of a few named options (a modulator's ``rescale``, ...).

:class:`FDESUnderflowError` is not about input: the thesis's unrescaled algebra
(``Modulator(rescale="none")``) has left the range of floating point.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from numbers import Real

import numpy as np
import sympy

__all__ = [
    "FDESError",
    "FDESTypeError",
    "FDESUnderflowError",
    "FDESValueError",
    "boolean",
    "choice",
    "count",
    "exact",
    "fuzzy_array",
    "is_exact",
    "is_integer",
    "is_sequence",
    "real_array",
    "real_number",
    "sequence",
]

_MAX_DIMS = 32  # numpy iterates over (``.flat``) arrays of at most 32 dimensions
_TOO_LARGE = "an integer too large for a float"


class FDESError(Exception):
    """Base class of every error the toolkit raises on purpose."""


class FDESValueError(FDESError, ValueError):
    """A value has the right type but the wrong shape or range."""


class FDESTypeError(FDESError, TypeError):
    """A value has the wrong type (a string where numbers were expected, ...)."""


class FDESUnderflowError(FDESError, ArithmeticError):
    """Numbers of an FDES computation decayed to where floating point loses them.

    Raised by a modulator with ``rescale="none"`` (the thesis's algebra taken
    literally), whose state vectors shrink at every cycle; the message names
    the behaviour.
    """


def is_exact(x) -> bool:
    """True when ``x`` holds exact numbers (an object array of sympy values).

    Examples
    --------
    >>> is_exact(np.array([0.5]))
    False
    >>> is_exact(fuzzy_array([sympy.Rational(1, 2)], "s"))
    True
    """
    return isinstance(x, np.ndarray) and x.dtype == object


def exact(value, name: str = "value") -> np.ndarray:
    """``value`` as exact possibilities: floats become the decimals they print as.

    Examples
    --------
    >>> exact([0.4, 0.35]).tolist()
    [2/5, 7/20]
    """
    return fuzzy_array(value, name, exact=True)


def _to_exact(v, name, idx):
    if isinstance(v, bool | np.bool_):
        raise FDESTypeError(f"{name}: expected numbers, got a boolean")
    if isinstance(v, Fraction):
        return sympy.Rational(v.numerator, v.denominator)
    if isinstance(v, sympy.Basic):
        if not (v.is_real and v.is_number):
            raise FDESTypeError(f"{name}: expected real numbers, got {v!r}")
        return v
    if isinstance(v, Real):
        if isinstance(v, float | np.floating):
            if not math.isfinite(v):
                raise FDESValueError(
                    f"{name}: expected a finite value in [0, 1], got {v} at index {idx}")
            return sympy.Rational(repr(float(v)))  # the decimal as written: 0.4 -> 2/5
        return sympy.Integer(int(v))
    raise FDESTypeError(f"{name}: expected numbers, got {type(v).__name__} {v!r}")


def _object_array(value, name, ndim=None):
    """``value`` (nested lists, ...) as a rectangular object array of its entries, or raise."""
    try:
        raw = np.array(value, dtype=object)
    except ValueError:
        raw = None
    if raw is not None and raw.ndim > _MAX_DIMS:
        want = ndim if ndim is not None else f"at most {_MAX_DIMS}"
        raise FDESValueError(f"{name}: expected {want} dimensions, got lists nested more than "
                             f"{_MAX_DIMS} deep")
    if raw is None or (raw.dtype == object and raw.ndim and any(
            isinstance(v, list | tuple | np.ndarray) for v in raw.flat)):
        raise FDESValueError(f"{name}: expected a rectangular array, got a ragged nested list")
    return raw


def fuzzy_array(value, name: str, *, ndim: int | None = None, min_ndim: int = 1,
                square: bool = False, exact: bool | None = None) -> np.ndarray:
    """Return ``value`` as an array of possibilities in [0, 1], or raise.

    Parameters
    ----------
    value
        Nested lists, a numpy array, or a sympy Matrix.
    name
        The argument's name, used in error messages.
    ndim, min_ndim
        Exact or least number of dimensions.
    square
        Require the last two axes to be equal (an N×N matrix or a stack of them).
    exact
        ``None`` keeps sympy/Fraction input exact (an object array) and turns
        everything else into float64; ``True`` forces exact, ``False`` float.

    Examples
    --------
    >>> fuzzy_array([0.4, 0.7, 0.2], "state")
    array([0.4, 0.7, 0.2])
    >>> fuzzy_array([1.5], "state")
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: state: expected values in [0, 1], got 1.5 at index (0,)
    """
    if (exact is not True and isinstance(value, np.ndarray) and value.dtype.kind in "fiu"):
        arr = value.astype(float, copy=False)  # fast path: numeric arrays need no element checks
        _check_shape(arr, name, ndim, min_ndim, square)
        _check_range(arr, name)
        return arr
    if isinstance(value, sympy.MatrixBase):
        value = value.tolist()
    if isinstance(value, str | bytes | dict | set) or value is None:
        raise FDESTypeError(f"{name}: expected an array of numbers, got {type(value).__name__}")
    raw = _object_array(value, name, ndim)
    want_exact = exact
    if want_exact is None:
        want_exact = any(isinstance(v, sympy.Basic | Fraction) for v in raw.flat)
    if want_exact:
        arr = np.empty(raw.shape, dtype=object)
        for idx, v in np.ndenumerate(raw):
            arr[idx] = _to_exact(v, name, idx)
    else:
        for v in raw.flat:
            if isinstance(v, bool | np.bool_) or not isinstance(v, Real | sympy.Basic | Fraction):
                raise FDESTypeError(
                    f"{name}: expected numbers, got {type(v).__name__} {v!r}")
        try:
            arr = raw.astype(float)
        except OverflowError:
            raise FDESValueError(f"{name}: expected values in [0, 1], got {_TOO_LARGE}") from None
        except (TypeError, ValueError) as exc:
            raise FDESTypeError(f"{name}: expected real numbers ({exc})") from None
    _check_shape(arr, name, ndim, min_ndim, square)
    _check_range(arr, name)
    return arr


def _check_shape(arr, name, ndim, min_ndim, square):
    if square:
        min_ndim = max(min_ndim, 2)
    if arr.ndim < min_ndim or (ndim is not None and arr.ndim != ndim):
        want = f"{ndim}" if ndim is not None else f"at least {min_ndim}"
        raise FDESValueError(f"{name}: expected {want} dimensions, got shape {arr.shape}")
    if 0 in arr.shape:
        raise FDESValueError(f"{name}: expected a non-empty array, got shape {arr.shape}")
    if square and arr.shape[-1] != arr.shape[-2]:
        raise FDESValueError(f"{name}: expected square N×N matrices, got shape {arr.shape}")


def _check_range(arr: np.ndarray, name: str) -> None:
    if arr.dtype == object:
        bad = [(i, v) for i, v in np.ndenumerate(arr) if not (0 <= v <= 1)]
    else:
        mask = ~((arr >= 0) & (arr <= 1))  # NaN fails both comparisons
        if not mask.any():  # the common case: one cheap pass, no index search
            return
        bad = [(tuple(int(k) for k in i), arr[tuple(i)]) for i in np.argwhere(mask)[:1]]
    if bad:
        idx, v = bad[0]
        what = "a finite value" if arr.dtype != object and not np.isfinite(v) else "values"
        raise FDESValueError(f"{name}: expected {what} in [0, 1], got {v} at index {idx}")


def real_number(v, name: str, what: str = "a finite number", *, kind: str | None = None):
    """``v`` unchanged if it is one finite real number (sympy numbers stay exact), or raise.

    ``what`` says what was expected (``"a finite reading"``); ``kind`` replaces
    it in the message for a value of the wrong type (a string, a boolean,
    ``None``, a complex number or a sympy symbol).

    Examples
    --------
    >>> real_number(0.5, "z")
    0.5
    >>> real_number(float("nan"), "readings[1][0]", "a finite reading")
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: readings[1][0]: expected a finite reading, got nan
    """
    if isinstance(v, sympy.Basic):
        if v is sympy.nan or v.is_finite is False:
            raise FDESValueError(f"{name}: expected {what}, got {v}")
        if not (v.is_real and v.is_number):
            raise FDESTypeError(f"{name}: expected {kind or what}, got {type(v).__name__} {v!r}")
        return v
    if isinstance(v, bool | np.bool_) or not isinstance(v, Real):
        raise FDESTypeError(f"{name}: expected {kind or what}, got {type(v).__name__} {v!r}")
    try:
        finite = math.isfinite(v)
    except OverflowError:
        raise FDESValueError(f"{name}: expected {what}, got {_TOO_LARGE}") from None
    if not finite:
        raise FDESValueError(f"{name}: expected {what}, got {v}")
    return v


def real_array(value, name: str, what: str = "finite numbers", *,
               kind: str | None = None) -> np.ndarray:
    """``value`` (a number or nested lists of them) as a float array of finite numbers.

    For measurements such as readings and angles, which need not lie in
    [0, 1]; any shape, including a scalar (0-d). ``what`` and ``kind`` word the
    messages as in :func:`real_number`.

    Examples
    --------
    >>> real_array([25, 65.5], "angles")
    array([25. , 65.5])
    >>> real_array([0.0, float("inf")], "angles", "finite angles")
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: angles: expected finite angles, got inf at index (1,)
    """
    if isinstance(value, np.ndarray) and value.dtype.kind in "fiu":
        arr = value.astype(float, copy=False)
    else:
        if isinstance(value, str | bytes | dict | set | bool | np.bool_) or value is None:
            raise FDESTypeError(f"{name}: expected {kind or what}, got {type(value).__name__}")
        raw = _object_array(value, name)
        for v in raw.flat:
            if isinstance(v, bool | np.bool_) or not isinstance(v, Real | sympy.Basic):
                raise FDESTypeError(
                    f"{name}: expected {kind or what}, got {type(v).__name__} {v!r}")
        try:
            arr = raw.astype(float)
        except OverflowError:
            raise FDESValueError(f"{name}: expected {what}, got {_TOO_LARGE}") from None
        except (TypeError, ValueError):  # symbols, complex sympy numbers
            raise FDESTypeError(f"{name}: expected {kind or what}, got non-real values "
                                f"{value!r}") from None
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = tuple(int(k) for k in np.argwhere(bad)[0])
        at = f" at index {idx}" if idx else ""
        raise FDESValueError(f"{name}: expected {what}, got {arr[idx]}{at}")
    return arr


def is_integer(v) -> bool:
    """True for an ``int`` or numpy integer, but not a boolean."""
    return isinstance(v, int | np.integer) and not isinstance(v, bool | np.bool_)


def count(value, name: str, *, least: int = 0) -> int:
    """``value`` as an ``int`` if it is a whole number ≥ ``least`` (numpy integers too).

    Examples
    --------
    >>> count(np.int64(3), "n_steps")
    3
    >>> count("3", "n_steps")
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESTypeError: n_steps: expected a whole number ≥ 0, got '3'
    """
    if not is_integer(value):
        raise FDESTypeError(f"{name}: expected a whole number ≥ {least}, got {value!r}")
    if value < least:
        raise FDESValueError(f"{name}: expected a whole number ≥ {least}, got {value!r}")
    return int(value)


def boolean(value, name: str) -> bool:
    """``value`` if it is ``True`` or ``False`` (numpy booleans too), or raise.

    Examples
    --------
    >>> boolean("no", "crisp")
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESTypeError: crisp: expected True or False, got 'no'
    """
    if not isinstance(value, bool | np.bool_):
        raise FDESTypeError(f"{name}: expected True or False, got {value!r}")
    return bool(value)


def choice(value, name: str, options: tuple) -> str:
    """``value`` if it is one of the strings ``options``, or raise naming ``name``.

    Examples
    --------
    >>> choice("max", "combine", ("mean", "max"))
    'max'
    >>> choice("min", "combine", ("mean", "max"))
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: combine: expected 'mean' or 'max', got 'min'
    """
    if isinstance(value, str) and value in options:
        return value
    *head, last = [repr(o) for o in options]
    want = f"{', '.join(head)} or {last}" if head else last
    raise FDESValueError(f"{name}: expected {want}, got {value!r}")


def is_sequence(value) -> bool:
    """True for a list, tuple or other sequence (not a string) and a numpy array (not 0-d)."""
    if isinstance(value, np.ndarray):
        return value.ndim > 0
    return isinstance(value, Sequence) and not isinstance(value, str | bytes)


def sequence(value, name: str, what: str, item=None) -> tuple:
    """``value`` (a list or tuple, not a one-shot iterator) as a non-empty tuple, or raise.

    ``item`` is a predicate every element must pass (``callable``, ...);
    ``what`` describes the elements in messages.

    Examples
    --------
    >>> sequence([len, abs], "mfs", "callables", callable)
    (<built-in function len>, <built-in function abs>)
    >>> sequence([len, 1], "mfs", "callables", callable)
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESTypeError: mfs: expected callables, got int 1 at index 1
    """
    if not is_sequence(value):
        raise FDESTypeError(f"{name}: expected {what} in a list or tuple, "
                            f"got {type(value).__name__}")
    items = tuple(value)
    if not items:
        raise FDESValueError(f"{name}: expected {what}, got an empty {type(value).__name__}")
    if item is not None:
        for k, v in enumerate(items):
            if not item(v):
                raise FDESTypeError(f"{name}: expected {what}, got {type(v).__name__} {v!r} "
                                    f"at index {k}")
    return items
