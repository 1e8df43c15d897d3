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


def decide(mod, state, readings, angles):
    """§4.4 Steps 1–5 and eq. 4.11–4.16, loop by loop, for a Modulator."""
    m = len(mod.behaviors)
    n = mod.behaviors[0].n_states
    sensor_states, gammas = [], []
    for b, s_ij, z in zip(mod.behaviors, state.sensors, readings):
        outs = []
        for f, s, zj in zip(b.sensors, s_ij, z):
            poss = [mf(zj) for mf in f.mfs]
            if mod.crisp:
                k = max(range(len(poss)), key=lambda e: (poss[e], -e))
                poss = [1.0 if e == k and poss[k] > 0 else 0.0 for e in range(len(poss))]
            events = [[[poss[e] if f.structure[e][a][c] else 0 for c in range(n)]
                       for a in range(n)] for e in range(len(poss))]
            d = None if f.degrees is None else list(f.degrees)
            out = step(list(s), events, d)[0]
            if mod.rescale == "per_sensor":  # largest possibility rescaled to 1 (zero stays 0)
                top = max(out)
                out = [v / top for v in out] if top > 0 else out
            outs.append(out)
        if mod.rescale == "per_behavior":    # one factor for all: their joint largest
            top = max(v for o in outs for v in o)
            outs = [[v / top for v in o] if top > 0 else o for o in outs]
        sensor_states.append(outs)
        if mod.combine == "mean":
            gammas.append([sum(o[k] for o in outs) / len(outs) for k in range(n)])
        else:
            gammas.append([max(o[k] for o in outs) for k in range(n)])

    def events_of(b, gamma):
        if mod.crisp:
            k = max(range(n), key=lambda e: (gamma[e], -e))
            gamma = [1.0 if e == k and gamma[k] > 0 else 0.0 for e in range(n)]
        return [[[gamma[e] if b.structure[e][a][c] else 0 for c in range(n)]
                 for a in range(n)] for e in range(n)]

    predicted = [step(list(s), events_of(b, g))[0]
                 for b, s, g in zip(mod.behaviors, state.behaviors, gammas)]
    ties = -1 if mod.step1_ties == "lower" else 1
    level = [max(range(n), key=lambda k: (p[k], ties * k)) for p in predicted]  # Step 1
    top = max(level)                                                       # Step 2
    winner = max((i for i in range(m) if level[i] == top),
                 key=lambda i: mod.behaviors[i].priority)                  # Step 3
    coop = []                                                              # Step 4
    for i in range(m):
        diff = abs((angles[i] - angles[winner] + 180) % 360 - 180)
        limit = mod.delta if mod.delta.ndim == 0 else mod.delta[winner][i]
        coop.append(i == winner or (mod.cooperate and diff <= limit + 1e-9))
    executed = []                                                          # Step 5
    for i, (b, s, g) in enumerate(zip(mod.behaviors, state.behaviors, gammas)):
        if coop[i]:
            ev = events_of(b, g)
        else:
            hi, lo = max(predicted[i]), min(predicted[i])
            ev = [[[(hi if e == 0 else lo) if b.structure[e][a][c] else 0 for c in range(n)]
                   for a in range(n)] for e in range(n)]
        executed.append(step(list(s), ev)[0])
    beta = [defuzzify(x) if (mod.cooperate or i == winner) else 0
            for i, x in enumerate(executed)]
    carried = predicted if mod.carry == "predicted" else executed
    if mod.rescale != "none":
        carried = [[v / max(x) for v in x] if max(x) > 0 else x for x in carried]
    return dict(sensors=sensor_states, gamma=gammas, predicted=predicted, winner=winner,
                cooperative=coop, executed=executed, beta=beta, carried=carried)
