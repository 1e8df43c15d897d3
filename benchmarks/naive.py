"""The straightforward FDES: loops over events and matrix entries, as scikit-fuzzy composes.

This is the baseline of the benchmarks, not part of the package. It is what a
careful first implementation from the equations looks like: numpy arrays,
one matrix entry at a time (scikit-fuzzy's ``maxprod_composition`` computes
``t[i, j] = max(s[i, :] * r[:, j])`` in a double loop), the unobservable
form of eq. 4.6 as the literal union of max-min powers, one automaton after
another. It computes the same decision cycle as :func:`fdes_theory.behavior.decide`
(the benchmark checks that before timing it).
"""

from __future__ import annotations

import numpy as np


def maxprod_composition(s, r):
    """t[i, j] = max_k s[i, k] · r[k, j] (eq. 4.4), entry by entry."""
    s, r = np.atleast_2d(s), np.atleast_2d(r)
    t = np.zeros((s.shape[0], r.shape[1]))
    for i in range(s.shape[0]):
        for j in range(r.shape[1]):
            t[i, j] = (s[i, :] * r[:, j]).max()
    return t


def maxmin_composition(s, r):
    """t[i, j] = max_k min(s[i, k], r[k, j]) (eq. 4.7), entry by entry."""
    t = np.zeros((s.shape[0], r.shape[1]))
    for i in range(s.shape[0]):
        for j in range(r.shape[1]):
            t[i, j] = np.fmin(s[i, :], r[:, j]).max()
    return t


def unobservable(a):
    """I ∪ a ∪ a⊗a ∪ … ∪ aᴺ (eq. 4.6), the powers one after another."""
    n = a.shape[0]
    out, power = np.eye(n), a
    for _ in range(n):
        out = np.fmax(out, power)
        power = maxmin_composition(power, a)
    return out


def event_matrix(pattern, c):
    """α = c where the pattern allows a transition, entry by entry (eq. 4.11–4.12)."""
    n = pattern.shape[0]
    a = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            if pattern[i, j]:
                a[i, j] = c
    return a


def fdes_step(s, events, degrees=None):
    """Per-event next states and the next state (eq. 4.4, 4.5, 4.8), event by event."""
    per_event = []
    for e, a in enumerate(events):
        if degrees is not None:
            d, u = degrees[e], unobservable(a)
            w = np.zeros_like(a)
            for i in range(a.shape[0]):
                for j in range(a.shape[1]):
                    w[i, j] = max(d * a[i, j], (1 - d) * u[i, j])
            a = w
        per_event.append(maxprod_composition(s, a)[0])
    nxt = np.zeros(len(s))
    for x in per_event:
        nxt = np.fmax(nxt, x)
    return per_event, nxt


def form(x, m, y):
    """x ∘ m ∘ yᵀ (eq. 4.9, 4.10)."""
    return maxprod_composition(maxprod_composition(x, m), np.atleast_2d(y).T)[0, 0]


def observability(per_event, L):
    """O of eq. 4.9 (1 when every next state is zero)."""
    ones = np.ones_like(L)
    num = sum(form(x, L, x) for x in per_event)
    den = sum(form(x, ones, x) for x in per_event)
    return 1.0 if den == 0 else 1 - num / den


def controllability(s, s_next, W):
    """C of eq. 4.10."""
    return 1 - form(s, W, s_next)


def crisp(p):
    """Only the most possible event, with possibility 1 (eq. 4.17)."""
    out = np.zeros(len(p))
    k = int(np.argmax(p))
    if p[k] > 0:
        out[k] = 1.0
    return out


def normalize(s):
    top = s.max()
    return s / top if top > 0 else s


def defuzzify(s):
    """β of eq. 4.16."""
    n, total = len(s), s.sum()
    if total == 0:
        return 0.0
    return 1.0 if n == 1 else sum(s[k] * k / (n - 1) for k in range(n)) / total


def decide(mod, state, readings, angles):
    """One decision cycle (§4.4 Steps 1–5, eq. 4.11–4.16, O and C), automaton by automaton."""
    bs = mod.behaviors
    m, n = len(bs), bs[0].n_states
    conv = crisp if mod.crisp else (lambda p: p)
    sensors, gammas, sens_obs, sens_ctl = [], [], [], []
    for b, s_ij, z in zip(bs, state.sensors, readings):
        outs, obs, ctl = [], [], []
        for f, s, zj in zip(b.sensors, s_ij, z):
            poss = conv(np.array([mf(zj) for mf in f.mfs]))
            events = [event_matrix(f.structure[e], poss[e]) for e in range(len(poss))]
            per_event, nxt = fdes_step(s, events, f.degrees)
            obs.append(None if f.L is None else observability(per_event, f.L))
            ctl.append(None if f.W is None else controllability(s, nxt, f.W))
            outs.append(normalize(nxt) if mod.rescale == "per_sensor" else nxt)
        out = np.array(outs)
        if mod.rescale == "per_behavior":        # one factor for all of a behaviour's F_ij
            out = out / out.max() if out.max() > 0 else out
        sensors.append(out)
        sens_obs.append(obs)
        sens_ctl.append(ctl)
        gammas.append(out.mean(axis=0) if mod.combine == "mean" else out.max(axis=0))

    def events_of(b, poss):
        return [event_matrix(b.structure[e], poss[e]) for e in range(n)]

    predicted = [fdes_step(s, events_of(b, conv(g)))[1]
                 for b, s, g in zip(bs, state.behaviors, gammas)]
    level = [int(np.argmax(p)) for p in predicted]                      # Step 1
    top = max(level)                                                    # Step 2
    winner = max((i for i in range(m) if level[i] == top),
                 key=lambda i: bs[i].priority)                          # Step 3
    coop = []                                                           # Step 4
    for i in range(m):
        diff = abs((angles[i] - angles[winner] + 180) % 360 - 180)
        limit = mod.delta if mod.delta.ndim == 0 else mod.delta[winner][i]
        coop.append(i == winner or (mod.cooperate and diff <= limit + 1e-9))
    executed, obs, ctl = [], [], []                                     # Step 5
    for i, (b, s, g) in enumerate(zip(bs, state.behaviors, gammas)):
        if coop[i]:
            poss = conv(g)
        else:
            poss = np.full(n, predicted[i].min())
            poss[0] = predicted[i].max()
        per_event, nxt = fdes_step(s, events_of(b, poss))
        executed.append(nxt)
        kept = normalize(nxt) if mod.rescale != "none" else nxt
        obs.append(None if b.L is None else observability(per_event, b.L))
        ctl.append(None if b.W is None else controllability(s, kept, b.W))
    beta = [defuzzify(x) if (mod.cooperate or i == winner) else 0.0
            for i, x in enumerate(executed)]
    return dict(sensors=sensors, gamma=gammas, predicted=predicted, winner=winner,
                cooperative=coop, executed=executed, beta=np.array(beta),
                observability=obs, controllability=ctl, sensor_observability=sens_obs,
                sensor_controllability=sens_ctl)
