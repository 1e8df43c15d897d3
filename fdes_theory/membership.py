"""Membership functions f(z) → [0, 1] and what the thesis derives from them.

A membership function here is piecewise linear: it interpolates between
breakpoints and is constant beyond the first and last one (shoulders). That
covers the triangles and trapezoids of the thesis's figures, evaluates on
arrays of readings at numpy speed, and evaluates exactly on sympy numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np
import sympy

from .errors import (
    FDESTypeError,
    FDESValueError,
    count,
    fuzzy_array,
    is_sequence,
    real_array,
    real_number,
    sequence,
)

__all__ = [
    "PiecewiseLinear",
    "crisp",
    "inconsistency_from_memberships",
    "memberships",
    "overlap",
    "partition",
    "trapezoid",
    "triangle",
]

_READINGS = "finite readings"
_READING_TYPE = "a reading or an array of readings"
_MFS = "callables mapping a reading to [0, 1]"


def _is_finite_number(v) -> bool:
    if isinstance(v, sympy.Basic):
        return bool(v.is_real and v.is_number)
    if isinstance(v, bool | np.bool_) or not isinstance(v, Real):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:  # an integer beyond the float range
        return False


def _check_breakpoints(values, name):
    for v in values:
        if not _is_finite_number(v):
            raise FDESTypeError(f"{name}: expected finite numbers, got {v!r}")


@dataclass(frozen=True)
class PiecewiseLinear:
    """A membership function through the points ``(xs[k], ys[k])``, flat outside.

    The breakpoints ``xs`` increase strictly, so the function is continuous.

    Examples
    --------
    >>> f = triangle(0, 1, 2)
    >>> f(0.5), f(np.array([1.0, 3.0])).tolist()
    (0.5, [1.0, 0.0])
    >>> f(sympy.Rational(1, 3))
    1/3
    """

    xs: tuple
    ys: tuple

    def __post_init__(self):
        for name, seq in (("xs", self.xs), ("ys", self.ys)):
            if not is_sequence(seq):
                raise FDESTypeError(f"{name}: expected a tuple of finite numbers, "
                                    f"got {type(seq).__name__}")
        if len(self.xs) != len(self.ys) or len(self.xs) < 1:
            raise FDESValueError("xs, ys: expected the same number (≥ 1) of breakpoints, "
                                 f"got {len(self.xs)} and {len(self.ys)}")
        _check_breakpoints(self.xs, "xs")
        _check_breakpoints(self.ys, "ys")
        if any(b <= a for a, b in zip(self.xs, self.xs[1:], strict=False)):
            raise FDESValueError(f"xs: expected increasing breakpoints, got {self.xs}")
        fuzzy_array(list(self.ys), "ys")

    def __call__(self, z):
        if isinstance(z, sympy.Basic):
            return self._exact(real_number(z, "z", _READINGS, kind=_READING_TYPE))
        if isinstance(z, Real):  # one reading: the common case, checked without numpy
            zz = float(real_number(z, "z", _READINGS, kind=_READING_TYPE))
        else:
            zz = real_array(z, "z", _READINGS, kind=_READING_TYPE)
        out = np.interp(zz, np.asarray(self.xs, float), np.asarray(self.ys, float))
        return float(out) if out.ndim == 0 else out

    def _exact(self, z):
        xs, ys = [sympy.sympify(v) for v in self.xs], [sympy.sympify(v) for v in self.ys]
        if z <= xs[0]:
            return ys[0]
        for k in range(1, len(xs)):
            (x0, y0), (x1, y1) = (xs[k - 1], ys[k - 1]), (xs[k], ys[k])
            if z <= x1:
                return y0 + (y1 - y0) * (z - x0) / (x1 - x0)
        return ys[-1]


def triangle(a, b, c) -> PiecewiseLinear:
    """Triangle rising from ``a`` to a peak at ``b`` and falling to ``c``.

    ``a == b`` or ``b == c`` gives a shoulder: 1 for every reading beyond the
    peak. Examples: ``triangle(0, 0, 1)`` is 1 at 0 falling to 0 at 1.
    """
    if a == b:
        return PiecewiseLinear((b, c), (1, 0))
    if b == c:
        return PiecewiseLinear((a, b), (0, 1))
    return PiecewiseLinear((a, b, c), (0, 1, 0))


def trapezoid(a, b, c, d) -> PiecewiseLinear:
    """Trapezoid: 0 before ``a``, 1 on ``[b, c]``, 0 after ``d``."""
    _check_breakpoints((a, b, c, d), "xs")
    xs, ys = [b, c], [1, 1]
    if a < b:
        xs, ys = [a, *xs], [0, *ys]
    if c < d:
        xs, ys = [*xs, d], [*ys, 0]
    return PiecewiseLinear(tuple(xs), tuple(ys))


def partition(lo, hi, n: int, *, overlap=0.5) -> tuple[PiecewiseLinear, ...]:
    """``n`` triangles splitting ``[lo, hi]`` equally, shoulders at both ends (§4.5.5).

    The peaks are equally spaced and neighbouring functions cross half-way
    between them at height ``overlap`` (λ of §4.5.3, 0 ≤ λ < 1). With the
    default 0.5 the functions sum to 1 everywhere; below 0.5 only neighbours
    overlap, so eq. 4.19's products hold for states further apart.

    Examples
    --------
    >>> [f(2.5) for f in partition(0, 10, 3)]
    [0.5, 0.5, 0.0]
    >>> [round(f(2.5), 6) for f in partition(0, 10, 3, overlap=0.2)]
    [0.2, 0.2, 0.0]
    """
    n = count(n, "n", least=2)
    real_number(lo, "lo")
    real_number(hi, "hi", "hi > lo, a finite number", kind="a number")
    if not hi > lo:
        raise FDESValueError(f"hi: expected hi > lo, got lo={lo!r}, hi={hi!r}")
    real_number(overlap, "overlap", "a number in [0, 1)", kind="a number")
    if not 0 <= overlap < 1:
        raise FDESValueError(f"overlap: expected a number in [0, 1), got {overlap!r}")
    exact = any(isinstance(v, sympy.Basic) for v in (lo, hi, overlap))
    if exact:
        overlap = sympy.Rational(repr(overlap)) if isinstance(overlap, float) else overlap
    step = (hi - lo) / (sympy.Integer(n - 1) if exact else (n - 1))
    half = step / (2 * (1 - overlap))          # the falling side passes (peak + step/2, λ)
    peaks = [lo + k * step for k in range(n)]
    return tuple(triangle(p if k == 0 else p - half, p, p if k == n - 1 else p + half)
                 for k, p in enumerate(peaks))


def memberships(mfs, z):
    """Possibilities ``[f¹(z), …, fᴱ(z)]`` of the events of one reading (eq. 4.11)."""
    return _memberships(sequence(mfs, "mfs", _MFS, callable), z)


def _memberships(mfs, z):  # memberships() without checking mfs (SensorFDES checked them)
    vals = [f(z) for f in mfs]
    if isinstance(z, sympy.Basic):
        return np.array(vals, dtype=object)
    return np.stack(np.broadcast_arrays(*vals), axis=-1).astype(float)


def crisp(possibilities):
    """The DES form of a vector of possibilities (Remark 1, §5.4): 1 at the argmax, 0 elsewhere.

    Ties go to the lowest index (the lower activity); all-zero input stays zero.

    Examples
    --------
    >>> crisp([0.2, 0.7, 0.7]).tolist()
    [0.0, 1.0, 0.0]
    """
    p = fuzzy_array(possibilities, "possibilities")
    one, zero = (sympy.Integer(1), sympy.Integer(0)) if p.dtype == object else (1.0, 0.0)
    out = np.full(p.shape, zero, dtype=p.dtype)
    np.put_along_axis(out, np.argmax(p, axis=-1)[..., None], one, axis=-1)
    return np.where(p.max(axis=-1, keepdims=True) > 0, out, zero)


def overlap(f: PiecewiseLinear, g: PiecewiseLinear):
    """λ of §4.5.3: the height of the intersection, ``max_z min(f(z), g(z))``.

    Exact for piecewise-linear functions: the maximum of the minimum lies at a
    breakpoint of either function or where the two cross; sympy breakpoints
    give a sympy answer.

    Examples
    --------
    >>> f, g = partition(0, 2, 3)[:2]
    >>> overlap(f, g)
    0.5
    """
    for name, h in (("f", f), ("g", g)):
        if not isinstance(h, PiecewiseLinear):
            raise FDESTypeError(f"{name}: expected a PiecewiseLinear membership function, "
                                f"got {type(h).__name__}")
    exact = any(isinstance(v, sympy.Basic) for v in (*f.xs, *g.xs, *f.ys, *g.ys))
    conv = sympy.nsimplify if exact else float
    xs = sorted({conv(v) for v in (*f.xs, *g.xs)})
    ev = (lambda fn, z: fn._exact(sympy.sympify(z))) if exact else (lambda fn, z: fn(z))
    cands = list(xs)
    for x0, x1 in zip(xs, xs[1:], strict=False):
        d0, d1 = ev(f, x0) - ev(g, x0), ev(f, x1) - ev(g, x1)
        if d0 * d1 < 0:  # they cross inside (x0, x1), where both are linear
            cands.append(x0 + (x1 - x0) * d0 / (d0 - d1))
    return max(min(ev(f, z), ev(g, z)) for z in cands)


def inconsistency_from_memberships(mfs) -> np.ndarray:
    """L of §4.5.3 for states whose membership functions are ``mfs`` (lowest state first).

    The overlaps λ of neighbouring functions feed eq. 4.18–4.19.

    Examples
    --------
    >>> inconsistency_from_memberships(partition(0, 1, 3))[0].tolist()
    [0.0, 0.25, 0.75]
    """
    from .structure import inconsistency_matrix

    mfs = sequence(mfs, "mfs", "PiecewiseLinear membership functions",
                   lambda f: isinstance(f, PiecewiseLinear))
    lam = [overlap(f, g) for f, g in zip(mfs, mfs[1:], strict=False)]
    exact = any(isinstance(v, sympy.Basic) for v in lam)
    return inconsistency_matrix(np.array(lam, dtype=object if exact else float))
