"""Confidence intervals for the Monte Carlo tables (success rates, mean counts).

Examples
--------
>>> [round(v, 3) for v in wilson(9, 10)]
[0.596, 0.982]
>>> [round(v, 2) for v in mean_ci([0, 1, 3])]
[-2.46, 5.13]
>>> [round(v, 2) for v in count_ci([0, 1, 3])]
[0.0, 5.13]
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from .errors import FDESValueError

__all__ = ["count_ci", "mean_ci", "wilson"]


def wilson(successes: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval of the rate ``successes / n``."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise FDESValueError(f"n: expected a whole number ≥ 1, got {n!r}")
    ci = stats.binomtest(int(successes), int(n)).proportion_ci(confidence_level=0.95,
                                                               method="wilson")
    return float(ci.low), float(ci.high)


def mean_ci(values) -> tuple[float, float]:
    """The 95 % Student-t interval of the mean of ``values`` (NaN for fewer than two)."""
    x = np.asarray(values, dtype=float)
    if len(x) < 2:
        return math.nan, math.nan
    half = stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x))
    return float(x.mean() - half), float(x.mean() + half)


def count_ci(counts) -> tuple[float, float]:
    """:func:`mean_ci` of a mean count, which is never negative: the interval stops at 0."""
    lo, hi = mean_ci(counts)
    return (max(0.0, lo) if lo == lo else lo), hi
