"""A plain, loop-by-loop model of the FDES algebra, written from the equations.

Nothing here is vectorised or clever: it is the oracle that the fast code in
``fdes_theory`` is checked against (state machine and property tests).
"""

from __future__ import annotations


def max_product(s, a):  # eq. 4.4
    n, m = len(a), len(a[0])
    return [max(s[k] * a[k][j] for k in range(n)) for j in range(m)]


def max_min(a, b):  # eq. 4.7
    return [[max(min(a[i][k], b[k][j]) for k in range(len(b))) for j in range(len(b[0]))]
            for i in range(len(a))]


def union(a, b):
    return [[max(x, y) for x, y in zip(ra, rb)] for ra, rb in zip(a, b)]


def unobservable(a):  # eq. 4.6 literally: I ∪ a ∪ a⊗a ∪ … ∪ a^N
    n = len(a)
    out = [[1 if i == j else 0 for j in range(n)] for i in range(n)]
    power = a
    for _ in range(n):
        out = union(out, power)
        power = max_min(power, a)
    return out


def event_step(s, a, d=None):  # eq. 4.4 or 4.8
    if d is not None:
        u = unobservable(a)
        a = [[max(d * a[i][j], (1 - d) * u[i][j]) for j in range(len(a))] for i in range(len(a))]
    return max_product(s, a)


def step(s, events, degrees=None):  # eq. 4.5
    per = [event_step(s, a, None if degrees is None else degrees[e])
           for e, a in enumerate(events)]
    return [max(col) for col in zip(*per)], per


def form(x, m, y):
    return max(x[i] * m[i][j] * y[j] for i in range(len(x)) for j in range(len(y)))


def observability(per_event, L):  # eq. 4.9
    ones = [[1] * len(L) for _ in L]
    num = sum(form(s, L, s) for s in per_event)
    den = sum(form(s, ones, s) for s in per_event)
    return 1 if den == 0 else 1 - num / den


def controllability(s, s_next, W):  # eq. 4.10
    return 1 - form(s, W, s_next)


def defuzzify(s):  # eq. 4.16
    n = len(s)
    total = sum(s)
    if total == 0:
        return 0
    if n == 1:
        return 1
    return sum(s[k] * k / (n - 1) for k in range(n)) / total
