"""The toolkit's errors, and the one helper that validates fuzzy arrays.

Every public function checks its input here, at the boundary, so a mistake is
reported with the argument's name and what was expected, never as a traceback
from inside numpy.
"""

from __future__ import annotations

from fractions import Fraction
from numbers import Real

import numpy as np
import sympy

__all__ = [
    "FDESError",
    "FDESTypeError",
    "FDESValueError",
    "exact",
    "fuzzy_array",
    "is_exact",
]


class FDESError(Exception):
    """Base class of every error the toolkit raises on purpose."""


class FDESValueError(FDESError, ValueError):
    """A value has the right type but the wrong shape or range."""


class FDESTypeError(FDESError, TypeError):
    """A value has the wrong type (a string where numbers were expected, ...)."""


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


def _to_exact(v, name):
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
            return sympy.Rational(repr(float(v)))  # the decimal as written: 0.4 -> 2/5
        return sympy.Integer(int(v))
    raise FDESTypeError(f"{name}: expected numbers, got {type(v).__name__} {v!r}")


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
    try:
        raw = np.array(value, dtype=object)
    except ValueError:
        raw = None
    if raw is None or (raw.dtype == object and raw.ndim and any(
            isinstance(v, list | tuple | np.ndarray) for v in raw.flat)):
        raise FDESValueError(f"{name}: expected a rectangular array, got a ragged nested list")
    want_exact = exact
    if want_exact is None:
        want_exact = any(isinstance(v, sympy.Basic | Fraction) for v in raw.flat)
    if want_exact:
        arr = np.empty(raw.shape, dtype=object)
        for idx, v in np.ndenumerate(raw):
            arr[idx] = _to_exact(v, name)
    else:
        for v in raw.flat:
            if isinstance(v, bool | np.bool_) or not isinstance(v, Real | sympy.Basic | Fraction):
                raise FDESTypeError(
                    f"{name}: expected numbers, got {type(v).__name__} {v!r}")
        try:
            arr = raw.astype(float)
        except (TypeError, ValueError) as exc:
            raise FDESTypeError(f"{name}: expected real numbers ({exc})") from None
    _check_shape(arr, name, ndim, min_ndim, square)
    _check_range(arr, name)
    return arr


def _check_shape(arr, name, ndim, min_ndim, square):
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
        bad = [(tuple(int(k) for k in i), arr[tuple(i)]) for i in np.argwhere(mask)[:1]]
    if bad:
        idx, v = bad[0]
        what = "a finite value" if arr.dtype != object and not np.isfinite(v) else "values"
        raise FDESValueError(f"{name}: expected {what} in [0, 1], got {v} at index {idx}")
