"""Boundary checks for the simulator: one helper per kind of argument.

Each helper returns the value in the form the code uses (a float, an int, a
float array) or raises an :class:`~fdes_theory.errors.FDESError` whose message
starts with the argument's name.
"""

from __future__ import annotations

from numbers import Integral, Real

import numpy as np

from ..errors import FDESTypeError, FDESValueError, real_array


def real(value, name: str, *, low: float | None = None, high: float | None = None,
         strict_low: bool = False) -> float:
    """``value`` as a finite float in [low, high] (or (low, high] with ``strict_low``).

    Examples
    --------
    >>> real(3, "speed_mm_s", low=0)
    3.0
    >>> real(-1, "speed_mm_s", low=0)
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: speed_mm_s: expected a number ≥ 0, got -1
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, Real):
        raise FDESTypeError(f"{name}: expected a number, got {type(value).__name__} {value!r}")
    v = float(value)
    if not np.isfinite(v):
        raise FDESValueError(f"{name}: expected a finite number, got {value!r}")
    if low is not None and (v <= low if strict_low else v < low):
        raise FDESValueError(f"{name}: expected a number {'>' if strict_low else '≥'} {low:g}, "
                             f"got {value!r}")
    if high is not None and v > high:
        raise FDESValueError(f"{name}: expected a number ≤ {high:g}, got {value!r}")
    return v


def integer(value, name: str, *, low: int | None = None) -> int:
    """``value`` as an int ≥ ``low``.

    Examples
    --------
    >>> integer(5, "rays_per_beam", low=1)
    5
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, Integral):
        raise FDESTypeError(f"{name}: expected an integer, got {type(value).__name__} {value!r}")
    if low is not None and value < low:
        raise FDESValueError(f"{name}: expected an integer ≥ {low}, got {value!r}")
    return int(value)


def array(value, name: str, shape: tuple) -> np.ndarray:
    """``value`` as a finite float array; ``None`` in ``shape`` matches any length.

    Examples
    --------
    >>> array([[0, 1], [2, 3]], "positions", (None, 2)).shape
    (2, 2)
    >>> array([1, 2, 3], "pose", (2,))
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: pose: expected shape (2,), got (3,)
    """
    arr = real_array(value, name, "finite numbers", kind="an array of numbers")
    dims = ", ".join("K" if s is None else str(s) for s in shape)
    want = f"({dims},)" if len(shape) == 1 else f"({dims})"
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape)):
        raise FDESValueError(f"{name}: expected shape {want}, got {arr.shape}")
    return arr


def point(value, name: str) -> tuple[float, float]:
    """``value`` as an ``(x, y)`` tuple of floats.

    Examples
    --------
    >>> point([1, 2], "start_xy")
    (1.0, 2.0)
    """
    x, y = array(value, name, (2,))
    return float(x), float(y)


def pose(value, name: str) -> tuple[float, float, float]:
    """``value`` as an ``(x_mm, y_mm, theta_deg)`` tuple of floats.

    Examples
    --------
    >>> pose((1, 2, 90), "start_pose")
    (1.0, 2.0, 90.0)
    """
    x, y, t = array(value, name, (3,))
    return float(x), float(y), float(t)
