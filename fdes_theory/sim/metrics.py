"""The navigation performance measures of §5.5: D_obs, D_tra, t_nav, COL, Δv, R_cur.

One sample per decision cycle k = 1 … K: the robot's position, the rotational
velocity command Ω(k), the cycle's length t_p(k) and the clearance D_obs(k).
"""

from __future__ import annotations

import numpy as np

from ..errors import FDESTypeError, FDESValueError
from . import _checks
from .geometry import hypot

__all__ = ["delta_v", "episode_metrics", "mean_radius_of_curvature", "radii_of_curvature"]

#: A cycle whose turn is below this angle (radians) counts as straight: infinite radius.
STRAIGHT_RAD = 1e-9


def delta_v(omega_deg_s, t_p_s) -> float:
    """Average rate of change of the rotational velocity, deg/s² (§5.5, measure 5).

    Δv = 1/(K−1) Σ_{k=2..K} |Ω(k) − Ω(k−1)| / t_p(k−1); NaN when K < 2.

    Examples
    --------
    >>> delta_v([0, 10, 10, 4], [0.05, 0.05, 0.1, 0.05])   # (200 + 0 + 60) / 3
    86.66666666666667
    """
    w = np.asarray(omega_deg_s, dtype=float)
    t = np.asarray(t_p_s, dtype=float)
    if len(w) < 2:
        return float("nan")
    return float(np.mean(np.abs(np.diff(w)) / t[:-1]))


def radii_of_curvature(positions) -> np.ndarray:
    """R_cur(k) for k = 3 … K (§5.5, measure 6), NaN where it is not defined.

    R_cur(k) = |Δp(k)|³ / |Δx(k) Δ²y(k) − Δy(k) Δ²x(k)|, with Δp(k) = p(k) − p(k−1)
    and Δ²p(k) = Δp(k) − Δp(k−1). Undefined (NaN): cycles with no
    displacement, and straight cycles (a zero denominator, or a turn below
    :data:`STRAIGHT_RAD`), whose radius is infinite.

    Examples
    --------
    >>> radii_of_curvature([[0, 0], [1, 0], [2, 0], [3, 1]])   # straight, then a bend
    array([       nan, 2.82842712])
    """
    p = np.asarray(positions, dtype=float)
    d = np.diff(p, axis=0)              # Δp(k), k = 2 … K
    dd = np.diff(d, axis=0)             # Δ²p(k), k = 3 … K
    d = d[1:]
    length = hypot(d[:, 0], d[:, 1])
    num = length * length * length          # |Δp|³ by products (np.power is SIMD code)
    cross = np.abs(d[:, 0] * dd[:, 1] - d[:, 1] * dd[:, 0])
    scale = length * hypot(dd[:, 0], dd[:, 1])
    ok = (num > 0) & (cross > STRAIGHT_RAD * scale)
    return np.where(ok, num / np.where(ok, cross, 1.0), np.nan)


def mean_radius_of_curvature(positions) -> float:
    """R_cur: the mean of :func:`radii_of_curvature` over the cycles where it is defined.

    The thesis averages over all K − 2 cycles; a straight or a standing cycle
    has no finite radius, so it is left out. NaN when no cycle remains.

    Examples
    --------
    >>> phi = np.radians(np.arange(0, 90, 1.0))
    >>> circle = 1000 * np.c_[np.cos(phi), np.sin(phi)]
    >>> round(mean_radius_of_curvature(circle), 3)      # exactly 1000 / cos(0.5°)
    1000.038
    """
    r = radii_of_curvature(positions)
    r = r[np.isfinite(r)]
    return float(r.mean()) if len(r) else float("nan")


def episode_metrics(positions, omega_deg_s, t_p_s, clearance_mm, collisions: int,
                    reached: bool, time_s: float) -> dict:
    """The §5.5 measures of one navigation run, one sample per decision cycle.

    Parameters
    ----------
    positions
        (K, 2) robot positions, mm.
    omega_deg_s
        (K,) rotational velocity commands Ω(k), deg/s.
    t_p_s
        (K,) decision-cycle lengths t_p(k), s (positive).
    clearance_mm
        (K,) distance to the nearest obstacle D_obs(k), mm.
    collisions
        Number of collisions in the run.
    reached
        Whether the robot reached the goal.
    time_s
        Total navigation time, s.

    Returns
    -------
    dict
        ``D_obs_mm`` (mean clearance), ``D_tra_mm`` (path length),
        ``t_nav_ms``, ``COL``, ``dv_deg_s2`` (:func:`delta_v`), ``R_cur_mm``
        (:func:`mean_radius_of_curvature`: straight and standing cycles are
        excluded, NaN if none remain) and ``reached``.

    Examples
    --------
    >>> m = episode_metrics([[0, 0], [3, 4], [6, 8]], [0, 5, 5], [0.05] * 3, [500, 400, 300],
    ...                     collisions=0, reached=True, time_s=0.15)
    >>> m["D_obs_mm"], m["D_tra_mm"], m["t_nav_ms"], m["dv_deg_s2"], m["R_cur_mm"]
    (400.0, 10.0, 150.0, 50.0, nan)
    """
    p = _checks.array(positions, "positions", (None, 2))
    k = len(p)
    if k == 0:
        raise FDESValueError("positions: expected at least one decision cycle, got none")
    w = _checks.array(omega_deg_s, "omega_deg_s", (k,))
    t = _checks.array(t_p_s, "t_p_s", (k,))
    if (t <= 0).any():
        raise FDESValueError("t_p_s: expected positive cycle lengths")
    c = _checks.array(clearance_mm, "clearance_mm", (k,))
    col = _checks.integer(collisions, "collisions", low=0)
    if not isinstance(reached, bool | np.bool_):
        raise FDESTypeError(f"reached: expected a bool, got {type(reached).__name__}")
    time_s = _checks.real(time_s, "time_s", low=0)
    return {
        "D_obs_mm": float(c.mean()),
        "D_tra_mm": float(hypot(*np.diff(p, axis=0).T).sum()),
        "t_nav_ms": 1000.0 * time_s,
        "COL": col,
        "dv_deg_s2": delta_v(w, t),
        "R_cur_mm": mean_radius_of_curvature(p),
        "reached": bool(reached),
    }
