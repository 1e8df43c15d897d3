"""The packed decision cycle of :mod:`fdes_theory.packed` as one compiled kernel (optional numba).

Imported only when numba is installed (the ``fast`` extra) and ``FDES_NUMBA`` is not
``0``; :data:`kernel` is then :func:`cycle` compiled (``cache=True``: compiled once per
machine, then loaded from ``__pycache__``). It performs the same float operations in the
same order as the numpy form of :func:`fdes_theory.packed.cycle` (plain loops, no
fast-math, so no fused multiply-adds): the results are the same to the last bit, which
the tests check against the reference cycle of :mod:`fdes_theory.behavior`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_TINY = 5e-324
_UNDERFLOW = math.ldexp(1.0, -511)     # packed.UNDERFLOW
# packed.CRISP, MEAN, COOPERATE, CARRY_PREDICTED, TIES_HIGHER, RESCALE_SHIFT
_CRISP, _MEAN, _COOPERATE, _CARRY_PREDICTED, _TIES_HIGHER, _RESCALE_SHIFT = 1, 2, 4, 8, 16, 5
BEHAVIOR_FORMS = 128
"""A flag above the rescaling's two bits that only a caller of the kernel sets (the
Chapter 5 episode's compiled cycle): O and C of the behaviours only, 1 for every F_ij."""


def _pymod(x, y):
    """Python's float ``x % y`` (CPython's float_rem), for y > 0."""
    mod = np.fmod(x, y)  # exact (fmod always is)
    if mod != 0.0:
        if (y < 0.0) != (mod < 0.0):
            mod += y
    else:
        mod = math.copysign(0.0, y)
    return mod


def _crisp(x, rows, cols):
    """In place, each of the first ``cols`` columns of ``x`` (``rows`` rows): 1 at its first
    largest entry if that is > 0, 0 elsewhere (Remark 1, eq. 4.17)."""
    for a in range(cols):
        best = 0
        for e in range(1, rows):
            if x[e, a] > x[best, a]:
                best = e
        top = x[best, a]
        for e in range(rows):
            x[e, a] = 1.0 if (e == best and top > 0.0) else 0.0


def _fail():
    """The kernel's result when it declines (the caller then runs the reference)."""
    empty = np.empty((0, 0))
    return (False, empty, empty, empty, empty, np.empty(0), np.zeros(0, dtype=np.bool_), 0,
            np.empty(0), np.empty(0))


def _near_underflow(x, rows, first, cols):
    """Whether a column ``first`` … ``first + cols − 1`` of ``x`` has its largest
    component in (0, packed.UNDERFLOW)."""
    for a in range(first, first + cols):
        top = x[0, a]
        for t in range(1, rows):
            if x[t, a] > top:
                top = x[t, a]
        if top > 0.0 and top < _UNDERFLOW:
            return True
    return False


def cycle(z, s, angles, given, edges, segment, called, step_rows, step_q, form_rows,
          form_matrix, n_terms, any_l, priorities, limits, levels, divisors, n, m, per, ev,
          flags):
    """One decision cycle on the packed layout (see :class:`fdes_theory.packed.Layout`).

    ``segment`` stacks the layout's slopes, starts and heights, ``step_rows`` its
    step_poss and step_state, ``form_rows`` its form_left and form_right.

    Returns ``(ok, memory, gamma, predicted, executed, beta, coop, winner, O, C)``;
    ``ok`` is False when a state or a membership value falls outside [0, 1], or under
    ``rescale="none"`` a vector falls below packed.UNDERFLOW (the caller then runs the
    reference, which handles or reports it).
    """
    crisp = (flags & _CRISP) != 0
    mean = (flags & _MEAN) != 0
    cooperate = (flags & _COOPERATE) != 0
    carry_predicted = (flags & _CARRY_PREDICTED) != 0
    higher = (flags & _TIES_HIGHER) != 0
    rescale = (flags >> _RESCALE_SHIFT) & 3
    forms_from = m * per if (flags & BEHAVIOR_FORMS) != 0 else 0   # the first column with O, C
    a_n = z.shape[0]
    j = m * per
    e1 = ev + 1
    en = ev * n
    segments = edges.shape[0]
    for t in range(n):  # states in [0, 1] (NaN fails), else the reference
        for a in range(a_n):
            if not (s[t, a] >= 0.0 and s[t, a] <= 1.0):
                return _fail()
    # eq. 4.11: f_ij^e(z_ij), np.interp's arithmetic (row E and the F_i's columns: 1)
    poss = np.empty((e1, a_n))
    for e in range(e1):
        for a in range(a_n):
            cnt = 0
            for k in range(segments):
                if edges[k, e, a] <= z[a]:
                    cnt += 1
            at = (e * a_n + a) * segments + cnt - 1
            v = segment[0, at] * (z[a] - segment[1, at]) + segment[2, at]
            if not (v >= 0.0 and v <= 1.0):
                return _fail()
            poss[e, a] = v
    for q in range(called.shape[0]):  # the functions called one by one (checked values)
        poss[called[q, 0], called[q, 1]] = given[q]
    if crisp:  # Remark 1: 1 at the first largest possibility, if any is > 0
        _crisp(poss, ev, j)
    # the work array: ṡ^e (rows e·N + t), s (E·N + t), ṡ (E·N + N + t)
    work = np.empty((en + 2 * n, a_n))
    rows = step_rows.shape[1]
    for q in range(en):
        for a in range(a_n):
            best = (poss[step_rows[0, q], a] * step_q[q, a]) * s[step_rows[1, q], a]
            for r in range(q + en, rows, en):
                v = (poss[step_rows[0, r], a] * step_q[r, a]) * s[step_rows[1, r], a]
                if v > best:
                    best = v
            work[q, a] = best
    for t in range(n):
        for a in range(a_n):
            work[en + t, a] = s[t, a]
            best = work[t, a]
            for e in range(1, ev):
                v = work[e * n + t, a]
                if v > best:
                    best = v
            work[en + n + t, a] = best                      # eq. 4.5
    # the F_ij outputs, rescaled: per column, per behaviour jointly, or not
    memory = np.empty((n, a_n))
    if rescale == 0:
        for a in range(j):
            top = work[en + n, a]
            for t in range(1, n):
                if work[en + n + t, a] > top:
                    top = work[en + n + t, a]
            den = top if top > _TINY else _TINY
            for t in range(n):
                memory[t, a] = work[en + n + t, a] / den
    elif rescale == 1:
        for i in range(m):
            top = work[en + n, i]
            for k in range(per):
                for t in range(n):
                    if work[en + n + t, k * m + i] > top:
                        top = work[en + n + t, k * m + i]
            den = top if top > _TINY else _TINY
            for k in range(per):
                for t in range(n):
                    memory[t, k * m + i] = work[en + n + t, k * m + i] / den
    else:
        for a in range(j):
            for t in range(n):
                memory[t, a] = work[en + n + t, a]
    # eq. 4.13: γ_i over the sensors of B_i (columns jj·M + i), in order
    gamma = np.empty((n, m))
    for e in range(n):
        for i in range(m):
            g = memory[e, i]
            for k in range(1, per):
                v = memory[e, k * m + i]
                if mean:
                    g = g + v
                elif v > g:
                    g = v
            gamma[e, i] = g / divisors[i] if mean else g
    own = gamma.copy()
    if crisp:  # eq. 4.17
        _crisp(own, n, m)
    predicted = np.empty((n, m))
    for i in range(m):
        for t in range(n):
            best = own[0, i] * work[t, j + i]
            for e in range(1, n):
                v = own[e, i] * work[e * n + t, j + i]
                if v > best:
                    best = v
            predicted[t, i] = best
    # the Arbiter, Steps 1–4 (as behavior._arbitrate)
    top_level = 0
    level = np.empty(m, dtype=np.int64)
    for i in range(m):
        best = 0
        for t in range(1, n):
            if predicted[t, i] > predicted[best, i] or (
                    higher and predicted[t, i] == predicted[best, i]):
                best = t
        level[i] = best
        if best > top_level:
            top_level = best
    winner = -1
    for i in range(m):
        if level[i] == top_level and (winner < 0 or priorities[i] > priorities[winner]):
            winner = i
    coop = np.zeros(m, dtype=np.bool_)
    for i in range(m):
        if i == winner:
            coop[i] = True
        elif cooperate:
            d = abs(_pymod(angles[i] - angles[winner] + 180.0, 360.0) - 180.0)
            coop[i] = d <= limits[winner, i] + 1e-9
    # Action execution: [B̂] with its own events, the others with deactivating ones
    executed = np.empty((n, m))
    ev_i = np.empty(n)
    for i in range(m):
        if coop[i]:
            for e in range(n):
                ev_i[e] = own[e, i]
        else:
            hi = predicted[0, i]
            lo = predicted[0, i]
            for t in range(1, n):
                if predicted[t, i] > hi:
                    hi = predicted[t, i]
                if predicted[t, i] < lo:
                    lo = predicted[t, i]
            ev_i[0] = hi
            for e in range(1, n):
                ev_i[e] = lo
        for e in range(n):
            for t in range(n):
                work[e * n + t, j + i] = ev_i[e] * work[e * n + t, j + i]
        for t in range(n):
            best = work[t, j + i]
            for e in range(1, n):
                if work[e * n + t, j + i] > best:
                    best = work[e * n + t, j + i]
            executed[t, i] = best
    if rescale == 2 and (_near_underflow(memory, n, 0, j) or _near_underflow(predicted, n, 0, m)
                         or _near_underflow(executed, n, 0, m)):
        return _fail()  # the reference raises FDESUnderflowError
    beta = np.empty(m)
    for i in range(m):
        den_x = 1.0   # the executed state's divisor, and the kept state's
        den_k = 1.0
        if rescale != 2:
            top = executed[0, i]
            for t in range(1, n):
                if executed[t, i] > top:
                    top = executed[t, i]
            den_x = top if top > _TINY else _TINY
            top = predicted[0, i]
            for t in range(1, n):
                if predicted[t, i] > top:
                    top = predicted[t, i]
            den_k = (top if top > _TINY else _TINY) if carry_predicted else den_x
        total = executed[0, i]
        weighted = executed[0, i] * levels[0]
        for t in range(n):
            x = executed[t, i] / den_x if rescale != 2 else executed[t, i]
            kept = predicted[t, i] if carry_predicted else executed[t, i]
            memory[t, j + i] = kept / den_k if rescale != 2 else kept
            work[en + n + t, j + i] = x                     # for C: the rescaled executed state
            if t > 0:
                total = total + executed[t, i]
                weighted = weighted + executed[t, i] * levels[t]
        b = weighted / total if total != 0.0 else 0.0
        beta[i] = b if (cooperate or i == winner) else 0.0
    # eq. 4.9 and 4.10 on the rows of Layout.form_left
    obs = np.ones(a_n)
    ctl = np.ones(a_n)
    if n_terms:
        terms = np.empty((n_terms, a_n))
        pairs = form_rows.shape[1] // n_terms
        for r in range(n_terms):
            for a in range(forms_from, a_n):
                best = (work[form_rows[0, r], a] * form_matrix[r, a]) * work[form_rows[1, r], a]
                for p in range(1, pairs):
                    x = p * n_terms + r
                    v = (work[form_rows[0, x], a] * form_matrix[x, a]) * work[form_rows[1, x], a]
                    if v > best:
                        best = v
                terms[r, a] = best
        for a in range(forms_from, a_n):
            if any_l:
                num = terms[0, a]
                den_o = terms[1, a]
                for e in range(1, ev):
                    num = num + terms[2 * e, a]
                    den_o = den_o + terms[2 * e + 1, a]
                obs[a] = 1 - num / (den_o if den_o > _TINY else _TINY)
            ctl[a] = 1 - terms[n_terms - 1, a]
    return True, memory, gamma, predicted, executed, beta, coop, winner, obs, ctl


_pymod = njit(inline="always")(_pymod)
_crisp = njit(inline="always")(_crisp)  # compiled into the kernel, not loaded apart
_near_underflow = njit(inline="always")(_near_underflow)
_fail = njit(_fail)
kernel = njit(cache=True)(cycle)
