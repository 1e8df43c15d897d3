"""One Chapter 5 decision cycle, subgoals to velocity command, as one compiled call (optional
numba).

Imported only when numba is installed (the ``fast`` extra) and ``FDES_NUMBA`` is not
``0``; compiled once per machine (``cache=True``). :func:`cycle` chains, in one call, what
:func:`fdes_theory.apps.nav_episode.run_episode` otherwise does in Python between its
pose estimate and its physics step: the subgoals' update (``planner.Subgoals.update``),
the sonar reading
(:func:`fdes_theory.sim._raycast_kernel.sonar_cycle`), the readings' distances from the
robot (``navigation._reading_distances``), the motor schemas and the readings z_ij
(``navigation._situation``, ``navigation._readings``), the packed decision
(:func:`fdes_theory._packed_kernel.cycle`), O_a·C_a (``navigation._oc``), the heading of
eq. 5.1 (``navigation._heading``) and the velocity law (``navigation.velocity_command``).
Each step performs the same float operations in the same order as its Python form (no
fast-math: no fused multiply-adds, no reordering; ``math``'s functions are the C
library's in both), so the numbers are the same to the last bit, which the tests check.
"""

from __future__ import annotations

import hashlib
import math
from enum import IntEnum
from pathlib import Path

import numpy as np
from numba import njit

from .. import _packed_kernel
from .._packed_kernel import _pymod
from .._packed_kernel import kernel as decide
from ..sim import _raycast_kernel
from ..sim._raycast_kernel import sonar_cycle


class Out(IntEnum):
    """Where cycle() writes in its ``out`` array (floats)."""

    V = 0
    OMEGA = 1
    T_P = 2
    OC = 3
    BETA = 4        # β₁, β₂, β₃
    D_OBS = 7
    POINTS = 8      # how many echo points
    NEXT = 9        # the first subgoal not reached
    NEAREST = 10    # the index of the nearest subgoal, then of the second nearest
    SECOND = 11
    SIZE = 12


def _finite_sum(values, k):
    """Whether the sum of the first ``k`` values, added in order from 0, is finite (as
    ``packed._floats`` checks its input)."""
    total = 0.0
    for i in range(k):
        total = total + values[i]
    return math.isfinite(total)


def _schemas(ex, ey, th, nx, ny, sx, sy, points, k, angles):
    """``navigation._situation`` of the first ``k`` echo points: writes (∠V1, ∠V2, ∠V3)
    to ``angles`` and returns (D1, D2)."""
    sx, sy = sx - ex, sy - ey
    qx, qy = nx - ex, ny - ey
    fx = fy = 0.0
    for i in range(k):
        dx, dy = ex - points[i, 0], ey - points[i, 1]
        r = math.sqrt(dx * dx + dy * dy)
        if r > 0:
            r3 = r * r * r
            fx, fy = fx + dx / r3, fy + dy / r3
    d2, d1 = math.sqrt(sx * sx + sy * sy), math.sqrt(qx * qx + qy * qy)
    a1, a2 = math.atan2(sy, sx), math.atan2(qy, qx)
    if k == 0:
        v3 = _pymod(th + 180.0, 360.0) - 180.0
    else:
        away = math.degrees(math.atan2(fy, fx))
        n0 = _pymod(away + 90.0 + 180.0, 360.0) - 180.0
        n1 = _pymod(away - 90.0 + 180.0, 360.0) - 180.0
        e0 = abs(_pymod(n0 - th + 180.0, 360.0) - 180.0)
        e1 = abs(_pymod(n1 - th + 180.0, 360.0) - 180.0)
        v3 = n1 if e1 < e0 else n0
    angles[0], angles[1], angles[2] = math.degrees(a1), math.degrees(a2), v3
    return d1, d2


def _subgoals(route, k, x, y, radius, nearest, picked):
    """``Subgoals.update`` seen from (x, y) with the subgoals ``route[k:]`` left: returns
    the index of the first subgoal not reached (``len(route)``: the goal reached) and
    writes the indices of the nearest and second nearest to ``picked`` (``nearest``
    False: the next two in route order), the first on a tie."""
    last = route.shape[0] - 1
    reached = -1
    for i in range(k, last + 1):
        px, py = route[i, 0], route[i, 1]
        if math.sqrt((px - x) * (px - x) + (py - y) * (py - y)) <= radius:
            reached = i
    if reached >= 0:
        k = reached + 1
    if k > last:
        picked[0] = picked[1] = last
        return k
    first, second = k, min(k + 1, last)
    if nearest and k < last:        # a stable sort's first two
        d_first = d_second = math.inf
        first = second = -1
        for i in range(k, last + 1):
            px, py = route[i, 0], route[i, 1]
            d = math.sqrt((px - x) * (px - x) + (py - y) * (py - y))
            if first < 0 or d < d_first:
                first, second, d_first, d_second = i, first, d, d_first
            elif second < 0 or d < d_second:
                second, d_second = i, d
    picked[0], picked[1] = first, second
    return k


def _heading(beta, angles):
    """``navigation._heading``: ∠Σ β_i (cos θ_i, sin θ_i) in degrees."""
    re = im = 0.0
    for i in range(beta.shape[0]):
        t = math.radians(angles[i])
        re, im = re + beta[i] * math.cos(t), im + beta[i] * math.sin(t)
    return math.degrees(math.atan2(im, re))


def _cycle(planes, x, y, theta, rays, sonar, gauss, u, dead, ex, ey, eth, route, k, radius,
           mounts, z, memory, options, layout, ranges, points, out):
    """One decision cycle of a Chapter 5 FDES-based coordinator; returns B̂'s index, −2 when
    the goal is reached (nothing else done), or −1 when the packed decision declines
    (non-finite readings, a state or membership value out of [0, 1]: the caller then
    decides in Python on the sonar reading left in ``ranges`` and ``points``, with
    ``out[Out.POINTS]`` echo points, and the subgoals ``out[Out.NEAREST]`` and
    ``out[Out.SECOND]``).

    ``planes`` are the scene's; (x, y, θ) the true pose;
    ``rays`` the World's sonar rays (mx, my, ux, uy, hx, hy), ``sonar`` (back, reach,
    max range, range sd, spurious and dropout probabilities), ``gauss``, ``u`` and
    ``dead`` the noise draws and mask of World._sonar; (ex, ey, eth) the pose estimate;
    ``route`` the subgoals, ``k`` the first not reached before, ``radius`` theirs
    (``Subgoals.update``: the first not reached now goes to ``out[Out.NEXT]``); ``mounts``
    the robot's ``navigation._mount_lists`` as an array (4, S); ``z`` a work array for the packed
    readings; ``memory`` the packed memory (updated in place); ``options`` (origin: 1
    robot, 0 transducer; modulate; κ; v_max; t_p; t_p min; the subgoal pick: 1 nearest,
    0 route); ``layout`` the packed
    layout's ``kernel_constants``. Writes the ranges and echo points, and ``out``
    (v, Ω, t_p, O_a·C_a, β, D_obs, the number of echo points, the subgoals' indices).
    """
    picked = np.empty(2, dtype=np.int64)
    k = _subgoals(route, k, ex, ey, radius, options[6] != 0.0, picked)
    out[Out.NEXT], out[Out.NEAREST], out[Out.SECOND] = k, picked[0], picked[1]
    if k >= route.shape[0]:
        return -2
    mx, my, ux, uy, hx, hy = rays
    a = math.radians(theta)
    c, s = math.cos(a), math.sin(a)
    n_points = sonar_cycle(planes, x, y, c, s, mx, my, ux, uy, sonar[0], sonar[1], sonar[2],
                           gauss, u, sonar[3], sonar[4], sonar[5], dead, ex, ey,
                           math.cos(math.radians(eth)), math.sin(math.radians(eth)), hx, hy,
                           ranges, points)
    out[Out.POINTS] = n_points
    # navigation._reading_distances, and their least (z11 from the robot's position)
    least = math.inf
    for i in range(ranges.shape[0]):
        r = ranges[i]
        px, py = mounts[0, i] + r * mounts[2, i], mounts[1, i] + r * mounts[3, i]
        d = math.sqrt(px * px + py * py)
        if d < least:
            least = d
    out[Out.D_OBS] = least
    z11 = least
    if options[0] == 0.0:   # from the transducer: the least raw range
        z11 = ranges[0]
        for i in range(1, ranges.shape[0]):
            if ranges[i] < z11:
                z11 = ranges[i]
    angles = out[Out.BETA:Out.BETA + 3]     # the schemas' headings, until β replaces them
    near, second = route[picked[0]], route[picked[1]]
    d1, d2 = _schemas(ex, ey, eth, near[0], near[1], second[0], second[1], points, n_points,
                      angles)
    v1, v2, v3 = angles[0], angles[1], angles[2]
    # navigation._readings, sensor-major (packed.cycle's flat order), then M zeros
    z13 = abs(_pymod(v3 - v1 + 180.0, 360.0) - 180.0)
    z23 = abs(_pymod(v3 - v2 + 180.0, 360.0) - 180.0)
    gap = d2 - d1
    z[0], z[1], z[2], z[3], z[4], z[5], z[6], z[7], z[8] = (z11, z11, z11, gap, gap, z13,
                                                            z13, z23, z23)
    z[9] = z[10] = z[11] = 0.0
    if not (_finite_sum(z, 9) and _finite_sum(angles, 3)):
        return -1
    (edges, segment, called, step_rows, step_q, form_rows, form_matrix, n_terms, any_l,
     priorities, limits, levels, divisors, n, m, per, ev, flags) = layout
    ok, new, _, _, _, beta, _, winner, o, cc = decide(
        z, memory, angles.copy(), np.zeros(0), edges, segment, called, step_rows, step_q,
        form_rows, form_matrix, n_terms, any_l, priorities, limits, levels, divisors, n, m,
        per, ev, flags)
    if not ok:
        return -1
    memory[:, :] = new
    j = m * per
    # navigation._oc: the mean O_i times the mean C_i, each summed in order from 0
    oc = (((0.0 + o[j]) + o[j + 1]) + o[j + 2]) / 3 * ((((0.0 + cc[j]) + cc[j + 1])
                                                       + cc[j + 2]) / 3)
    if options[1] == 0.0:
        oc = 1.0
    err = 0.0
    if beta[0] != 0.0 or beta[1] != 0.0 or beta[2] != 0.0:   # any(β): NaN counts
        err = _heading(beta, angles) - eth
    # navigation.velocity_command
    e = _pymod(err + 180.0, 360.0) - 180.0
    omega = oc * options[2] * e
    left = options[3] - abs(omega)
    v = oc * (0.0 if 0.0 > left else left)           # max(left, 0.0): left on a tie
    t_p = oc * options[4]
    out[Out.V], out[Out.OMEGA] = v, omega
    out[Out.T_P] = options[5] if options[5] > t_p else t_p
    out[Out.OC] = oc
    out[Out.BETA], out[Out.BETA + 1], out[Out.BETA + 2] = beta[0], beta[1], beta[2]
    return winner


# The constants of cycle() travel in two flat arrays (fewer arguments: numba's call costs
# per argument): ``floats`` and ``ints``, each array a slot of the header at the start of
# ``ints`` (offset, then up to three dimensions). The slots, in order:
FLOATS = ("mx", "my", "ux", "uy", "hx", "hy", "sonar", "mounts", "options", "route", "edges",
          "segment", "step_q", "form_matrix", "limits", "levels", "divisors")
INTS = ("called", "step_rows", "form_rows", "priorities", "scalars")
Slot = IntEnum("Slot", [name.upper() for name in FLOATS + INTS], start=0)
"""The slots by name (``Slot.MX`` …)."""


class Work(IntEnum):
    """Lengths in cycle()'s ``work`` array (the readings z, then the ranges, the echo points
    and ``out``)."""

    READINGS = 12   # M·(J_i + 1): Chapter 5's three behaviours of three sensors, M zeros


def pack(floats: dict, ints: dict):
    """The ``floats`` and ``ints`` arrays (by slot name) as cycle()'s two flat arrays."""
    head = 4 * (len(FLOATS) + len(INTS))
    header, f_parts, i_parts, f_at, i_at = [], [], [], 0, head
    for name in FLOATS + INTS:
        a = np.asarray(floats[name] if name in floats else ints[name])
        header += [f_at if name in floats else i_at, *a.shape, *[1] * (3 - a.ndim)]
        (f_parts if name in floats else i_parts).append(a.ravel())
        if name in floats:
            f_at += a.size
        else:
            i_at += a.size
    return (np.concatenate(f_parts).astype(float),
            np.concatenate([np.array(header), *i_parts]).astype(np.int64))


def work_size(sonars):
    """The length of cycle()'s ``work`` array for ``sonars`` sonars."""
    return Work.READINGS + 3 * sonars + Out.SIZE


def work_views(work, sonars):
    """The z, ranges, echo points and ``out`` parts of cycle()'s ``work`` array."""
    s, z = sonars, Work.READINGS
    return (work[:z], work[z:z + s], work[z + s:z + 3 * s].reshape((s, 2)),
            work[z + 3 * s:z + 3 * s + Out.SIZE])


def _slot(a, ints, i, d0, d1):
    """Slot ``i`` of ``a`` (floats or ints) as a (d0, d1) array, or its first d0·d1."""
    o = ints[4 * i]
    return a[o:o + d0 * d1].reshape((d0, d1))


def _vec(a, ints, i):
    """Slot ``i`` of ``a`` as a 1-D array (its whole length)."""
    o = ints[4 * i]
    return a[o:o + ints[4 * i + 1]]


def _dims(ints, i):
    return ints[4 * i + 1], ints[4 * i + 2], ints[4 * i + 3]


def cycle(planes, x, y, theta, ex, ey, eth, k, radius, gauss, u, dead, memory, floats, ints,
          work):
    """:func:`_cycle` with its constants in ``floats`` and ``ints`` (:func:`pack`) and its
    work arrays in ``work`` (:func:`work_views`): what a decision cycle passes."""
    s = ints[4 * Slot.HX + 1]
    r = ints[4 * Slot.UX + 2]
    rays = (_slot(floats, ints, Slot.MX, s, 1), _slot(floats, ints, Slot.MY, s, 1),
            _slot(floats, ints, Slot.UX, s, r), _slot(floats, ints, Slot.UY, s, r),
            _vec(floats, ints, Slot.HX), _vec(floats, ints, Slot.HY))
    d0, d1, d2 = _dims(ints, Slot.EDGES)
    o = ints[4 * Slot.EDGES]
    edges = floats[o:o + d0 * d1 * d2].reshape((d0, d1, d2))
    two = []
    for i in (Slot.SEGMENT, Slot.STEP_Q, Slot.FORM_MATRIX, Slot.LIMITS):
        a, b, _ = _dims(ints, i)
        two.append(_slot(floats, ints, i, a, b))
    index = []
    for i in (Slot.CALLED, Slot.STEP_ROWS, Slot.FORM_ROWS):
        a, b, _ = _dims(ints, i)
        index.append(_slot(ints, ints, i, a, b))
    sc = _vec(ints, ints, Slot.SCALARS)     # n_terms, any L, N, M, per, E, flags
    layout = (edges, two[0], index[0], index[1], two[1], index[2], two[2], sc[0], sc[1] != 0,
              _vec(ints, ints, Slot.PRIORITIES), two[3],
              _vec(floats, ints, Slot.LEVELS), _vec(floats, ints, Slot.DIVISORS),
              sc[2], sc[3], sc[4], sc[5],
              sc[6] | _packed_kernel.BEHAVIOR_FORMS)     # O and C: the behaviours' only
    route = _slot(floats, ints, Slot.ROUTE, ints[4 * Slot.ROUTE + 1], 2)
    z, ranges, points, out = work_views(work, s)
    return _cycle(planes, x, y, theta, rays, _vec(floats, ints, Slot.SONAR), gauss, u,
                  dead, ex, ey, eth, route, k, radius, _slot(floats, ints, Slot.MOUNTS, 4, s),
                  z, memory, _vec(floats, ints, Slot.OPTIONS), layout, ranges, points, out)


def _keyed_on(dispatcher, *modules):
    """``dispatcher`` with its cache keyed on the source of ``modules`` too: numba keys a
    cached kernel on its own file only, and this one compiles the kernels of those
    modules into itself (a change there must recompile it)."""
    stamps = tuple(hashlib.sha256(Path(m.__file__).read_bytes()).hexdigest() for m in modules)
    cache = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    if cache is not None and hasattr(cache, "_source_stamp"):
        cache._source_stamp = (cache._source_stamp, stamps)
    return dispatcher


_finite_sum = njit(inline="always")(_finite_sum)
_schemas = njit(inline="always")(_schemas)
_heading = njit(inline="always")(_heading)
_subgoals = njit(inline="always")(_subgoals)
_slot = njit(inline="always")(_slot)
_dims = njit(inline="always")(_dims)
_vec = njit(inline="always")(_vec)
work_size = njit(inline="always")(work_size)
work_views = njit(inline="always")(work_views)
_cycle = njit(_cycle)
kernel = _keyed_on(njit(cache=True)(cycle), _packed_kernel, _raycast_kernel)
