"""The packed fast path of :func:`~fdes_theory.behavior.decide` (float models, §4.4).

:func:`~fdes_theory.behavior.decide` is defined behaviour by behaviour and
sensor by sensor (``behavior._decide_general``). For a float modulator this
module computes the same numbers, to the last bit, on one packed layout of all
J + M automata of the modulator (J sensor FDESs F_ij, M behaviours F_i, N
states and E = N events each), with the automaton axis *last*: every maximum
and sum of the cycle then runs over a leading axis, which numpy does as one
element-wise pass over contiguous rows (a short inner axis costs several times
more per call), and every product is formed on rows gathered by precomputed
indices, so that the numpy form takes about forty calls. With numba installed
(the ``fast`` extra) the same cycle runs as one compiled kernel
(``fdes_theory._kernel``): the same operations in the same order, in loops.

The rearrangements are exact for possibilities and states in [0, 1]:

- an event with possibility c and 0/1 pattern P is c·P, so its max-product
  with a state is ``s ∘ (c·P) = max_n s_n·c·P`` and every product is the one
  the general formula rounds;
- rounded multiplication by s ≥ 0 is monotone, so ``s·max(u, v) =
  max(s·u, s·v)`` exactly: the observability-weighted event of eq. 4.8,
  ``c·(d·P) ∪ (1 − d)·I ∪ c·((1 − d)·R)``, steps as the maximum of
  ``s ∘ (c·Q)`` with the constant ``Q = d·P ∪ (1 − d)·R`` and the diagonal
  term ``s·(1 − d)``, and ``x ∘ 1 ∘ xᵀ`` of eq. 4.9 is (max x)²;
- sums over at most seven terms are sequential in numpy whatever the axis, so
  the packed layout adds in the general path's order (this is why the path
  needs N ≤ 7 and at most seven sensors per behaviour; every model of the
  thesis has N = 3 or 5).

It applies to float modulators whose behaviours all have the same number of
sensors (Chapter 5: three each; Chapter 7: six) and whose F_ij all have E = N
events; :func:`decide` returns None for anything else, and for any input it
does not recognise at a glance (non-float readings, states out of [0, 1], a
membership value rounded out of [0, 1]), and the caller then takes the
general checks and the previous paths, which give the same numbers.

The memory the path returns (``Decision.state``) holds its arrays as views of
one packed (N, J + M) array, so the next cycle reads it without copying; a
state built any other way is packed on entry.
"""

from __future__ import annotations

import functools
import math
import operator
import os
from dataclasses import dataclass, fields

import numpy as np

from .behavior import Decision, ModulatorState, _Stacked

__all__ = ["Layout", "decide", "layout"]

_TINY = 5e-324  # the least positive double: max(den, _TINY) is den for every den > 0
_FLOATS = (float, np.float64)
_max, _add = np.maximum.reduce, np.add.reduce  # the ufuncs themselves: no method wrappers
_MAX_TERMS = 7  # numpy sums up to 7 numbers in order along any axis (8+: pairwise inner)


@dataclass(frozen=True, eq=False)
class Layout:
    """A float modulator's constants in the packed layout (automaton axis last).

    Column ``a`` of every array is one automaton: sensor jj of behaviour i is
    column ``jj·M + i`` (sensor-major, so the sensors of one behaviour are a
    strided slice and γ sums leading rows), behaviour i is column ``J + i``.
    Products are formed on rows gathered by precomputed indices (``take``), so
    every numpy call works on equal shapes and reduces over its leading axis.
    """

    n: int
    m: int
    per: int
    """J_i, the same for every behaviour."""
    edges: np.ndarray
    """(S, E + 1, A): where each segment of f_ij^e starts (−inf first, +inf when unused);
    row E is the constant 1 (as are the F_i's columns), for the products below."""
    slopes: np.ndarray
    """((E + 1)·A·S,): the slope of every segment, flat (function by function); also
    ``starts``, ``heights``."""
    starts: np.ndarray
    heights: np.ndarray
    base: np.ndarray
    """(E + 1, A): flat index of segment 0 of each function, minus 1 (the count of edges
    ≤ z is at least 1)."""
    step_poss: np.ndarray
    """Rows of the step products (slot n, event e, state m): the possibility row taken."""
    step_state: np.ndarray
    """… the state component taken (n, or m for the diagonal slot n = N)."""
    step_q: np.ndarray
    """… the constant factor: Q = d·P ∪ (1 − d)·R of F_ij (P of F_i) at [n, m] of event e,
    and 1 − d_e in the diagonal slot (0 for the F_i); shape (rows, A)."""
    slots: int
    """N + 1 with degrees of observability (the diagonal slot), else N."""
    form_left: np.ndarray | None
    """The products x_n·M[n, k]·y_k of eq. 4.9 and 4.10, as rows (pair p, term r) of one
    array; the row of the work array taken as x (None if no automaton has L or W). The
    work array stacks ṡ^e (rows e·N + n), s (rows E·N + n) and ṡ (rows E·N + N + n); the
    terms are, for each event e, x∘L∘xᵀ and x∘1∘xᵀ (r = 2e, 2e + 1) where some L is
    given, then s∘W∘ṡᵀ (the last r) where some W is."""
    form_right: np.ndarray | None
    """… the row taken as y."""
    form_matrix: np.ndarray | None
    """(rows, A): M[n, k] (L, 1 or W), 0 where an automaton has none."""
    form_terms: int
    """R, the number of terms."""
    has_L: tuple | bool
    """Per behaviour, which of its sensors have an L; True when all have."""
    has_W: tuple | bool
    any_L: bool
    """Whether some automaton has an L (else every O is None); also ``any_W``."""
    any_W: bool
    behaviors_have_L: bool
    behaviors_have_W: bool
    priorities: list
    limits: tuple
    """limits[w][i]: δ when B_w wins and B_i is compared (Step 4)."""
    levels: list
    """The levels (n − 1)/(N − 1) of eq. 4.16."""
    level_array: np.ndarray
    """… as an array; also ``priority_array`` and ``limit_array`` (M, M), for the kernel."""
    priority_array: np.ndarray
    limit_array: np.ndarray
    events: np.ndarray
    """(E, 1): 0 … E − 1."""

    @functools.cached_property
    def kernel_constants(self) -> tuple:
        """The kernel's arguments after z, s and the angles, up to ``per`` (see
        :func:`_decide_compiled`)."""
        return (self.edges, self.slopes, self.starts, self.heights, self.step_poss,
                self.step_state, self.step_q, self.form_left, self.form_right,
                self.form_matrix, self.form_terms, self.any_L, self.priority_array,
                self.limit_array, self.level_array, self.n, self.m, self.per)

    @functools.cached_property
    def by_behavior(self):
        """``_per_behavior(values, True, m, J)`` as one call: the first J (sensor-major)
        values, a list per behaviour."""
        return operator.itemgetter(*[slice(i, self.m * self.per, self.m)
                                     for i in range(self.m)])


def layout(behaviors, stacked: _Stacked | None, delta) -> Layout | None:
    """The packed constants of a modulator, or None when the packed path does not apply.

    ``stacked`` are the constants of the previous batched path (None for
    exact models and for F_ij with E ≠ N); ``delta`` the checked δ.
    """
    if stacked is None or stacked.memberships is None:
        return None
    counts = {len(b.sensors) for b in behaviors}
    n, m = behaviors[0].n_states, len(behaviors)
    per = counts.pop()
    if counts or not (2 <= n <= _MAX_TERMS and per <= _MAX_TERMS):
        return None
    from .algebra import unobservable

    # sensor-major order: column jj·M + i is sensor jj of behaviour i
    sensors = [stacked.sensors[i * per + jj] for jj in range(per) for i in range(m)]
    automata = [*sensors, *behaviors]
    patterns = np.stack([f.structure for f in sensors]).astype(float)          # (J, E, N, N)
    d = np.stack([np.ones(n) if f.degrees is None else f.degrees for f in sensors])
    omd = 1 - d                                                                 # (J, E)
    paths = (unobservable(patterns) > 0).astype(float)
    q = np.concatenate([np.maximum(d[..., None, None] * patterns, omd[..., None, None] * paths),
                        np.stack([b.structure for b in behaviors]).astype(float)])
    slots = n + 1 if any(f.degrees is not None for f in sensors) else n
    diag = np.concatenate([omd, np.zeros((m, n))])                              # (A, E)
    rows = [(k, e, t) for k in range(slots) for e in range(n) for t in range(n)]
    step_q = np.array([q[:, e, k, t] if k < n else diag[:, e] for k, e, t in rows])
    step_poss = np.array([e if k < n else n for k, e, t in rows])
    step_state = np.array([k if k < n else t for k, e, t in rows])

    edges, slopes, starts, heights, base = _segment_table([f.mfs for f in sensors], m)
    form = _forms(automata, n)

    def by_behavior(flags):  # True when all are set (the common case, see _per_behavior)
        return all(flags) or tuple(tuple(flags[jj * m + i] for jj in range(per))
                                   for i in range(m))

    limits = (tuple(delta[w].tolist() for w in range(m)) if delta.ndim == 2
              else tuple([float(delta)] * m for _ in range(m)))
    if form[0] is None:  # the kernel takes arrays even when there is nothing to compute
        form = np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, m * per + m)), 0
    return Layout(
        n=n, m=m, per=per, edges=edges, slopes=slopes, starts=starts, heights=heights,
        base=base, step_poss=step_poss, step_state=step_state, step_q=step_q, slots=slots,
        form_left=form[0], form_right=form[1], form_matrix=form[2], form_terms=form[3],
        has_L=by_behavior([f.L is not None for f in sensors]),
        has_W=by_behavior([f.W is not None for f in sensors]),
        any_L=any(g.L is not None for g in automata),
        any_W=any(g.W is not None for g in automata),
        behaviors_have_L=all(b.L is not None for b in behaviors),
        behaviors_have_W=all(b.W is not None for b in behaviors),
        priorities=[b.priority for b in behaviors], limits=limits,
        levels=(np.arange(n) / (n - 1)).tolist(),                                # as defuzzify()
        level_array=np.arange(n) / (n - 1),
        priority_array=np.array([b.priority for b in behaviors], dtype=np.int64),
        limit_array=np.array(limits, dtype=float).reshape(m, m),
        events=np.arange(n)[:, None])


def _forms(automata, n):
    """The rows of :attr:`Layout.form_left` …: (left, right, matrix, R), or Nones and 0."""
    zero, ones = np.zeros((n, n)), np.ones((n, n))
    terms = []                            # (first row of x, first row of y, one M per automaton)
    if any(g.L is not None for g in automata):
        L = [zero if g.L is None else g.L for g in automata]
        terms += [t for e in range(n) for t in ((e * n, e * n, L), (e * n, e * n, [ones] * len(L)))]
    W = None
    if any(g.W is not None for g in automata):
        W = [zero if g.W is None else g.W for g in automata]
        terms.append((n * n, n * n + n, W))
    if not terms:
        return None, None, None, 0
    everywhere = [(a, b) for a in range(n) for b in range(n)]
    # s∘W∘ṡᵀ needs only the pairs where some W is non-zero (a zero product cannot raise the
    # maximum of products ≥ 0); x∘1∘xᵀ needs every pair. Repeating a pair changes no maximum.
    w_pairs = [] if W is None else [(a, b) for a, b in everywhere if any(w[a, b] for w in W)]
    pairs = everywhere if len(terms) > 1 else w_pairs or [(0, 0)]
    rows = []
    for p, pair in enumerate(pairs):
        for x, y, mats in terms:
            a, b = (w_pairs or [(0, 0)])[p % max(len(w_pairs), 1)] if mats is W else pair
            rows.append((x + a, y + b, [mat[a, b] for mat in mats]))
    left, right, matrix = zip(*rows, strict=True)
    return np.array(left), np.array(right), np.array(matrix, dtype=float), len(terms)


def _segment_table(mfs, m):
    """Every f_ij^e (PiecewiseLinear) as segments in the packed layout; a row E and M
    columns of the constant 1 (see :class:`Layout`).

    The segments are those of ``behavior._piecewise_table`` (np.interp's arithmetic):
    a function with breakpoints x_0 … x_{k−1} has k + 1 segments, flat before x_0 and
    after x_{k−1}; in segment s a reading z takes ``slope·(z − start) + height``.
    """
    j, e = len(mfs), len(mfs[0])
    points = [[(np.asarray(f.xs, float), np.asarray(f.ys, float)) for f in row] for row in mfs]
    s = 1 + max(len(x) for row in points for x, _ in row)
    a = j + m
    edges = np.full((s, e + 1, a), np.inf)
    table = np.zeros((3, s, e + 1, a))                    # slope, start, height
    edges[0] = -np.inf
    table[2, 0, :, j:] = table[2, 0, e] = 1.0             # constant 1: 0·(z − 0) + 1
    with np.errstate(over="ignore"):
        for col, row in enumerate(points):
            for ev, (x, y) in enumerate(row):
                k = len(x)
                edges[1:k + 1, ev, col] = x
                table[1, :k + 1, ev, col] = x[0], *x
                table[2, :k + 1, ev, col] = y[0], *y
                table[0, 1:k, ev, col] = (y[1:] - y[:-1]) / (x[1:] - x[:-1])
    # the caller checked (behavior._piecewise_table) that every slope is finite
    base = np.arange((e + 1) * a).reshape(e + 1, a) * s - 1
    return (edges, *(t.transpose(1, 2, 0).ravel() for t in table), base)


def _possibilities(lay: Layout, z):
    """(E + 1, A): f_ij^e(z_ij) for every F_ij, and 1 in row E and for every F_i, as
    np.interp computes it."""
    at = _add(lay.edges <= z, axis=0) + lay.base         # flat index of the segment
    return lay.slopes.take(at) * (z - lay.starts.take(at)) + lay.heights.take(at)


def _crisp(p, lay: Layout):
    """membership.crisp along axis 0: 1 at the first largest entry of each column where
    the column is not all zero, else 0."""
    return ((lay.events == p.argmax(axis=0)) & (_max(p, axis=0) > 0)).astype(float)


def _floats(values, k):
    """``values`` as a list of ``k`` finite Python floats, or None."""
    if type(values) is np.ndarray:
        if values.dtype != np.float64 or values.shape != (k,):
            return None
        values = values.tolist()
    elif type(values) not in (list, tuple) or len(values) != k:
        return None
    # the sum of finite floats is finite unless it overflows (then: None, the slow checks)
    if all(type(v) is float for v in values):
        return list(values) if math.isfinite(sum(values)) else None
    if all(type(v) in _FLOATS for v in values):
        values = [float(v) for v in values]  # numpy floats, as Python floats
        return values if math.isfinite(sum(values)) else None
    return None


def _packed_state(state, lay: Layout, check: bool = True):
    """The (N, A) packed states of ``state``, or None if they are not float states in [0, 1]
    of this modulator's shapes (``check=False``: the range is left to the kernel)."""
    if type(state) is not ModulatorState:
        return None
    n, m, per = lay.n, lay.m, lay.per
    packed = state.__dict__.get("_packed")
    sensors, behaviors = state.sensors, state.behaviors
    if (packed is not None and packed[1] == (n, m, per) and behaviors.base is packed[0]
            and type(sensors) is tuple and len(sensors) == m
            and all(s.base is packed[0] for s in sensors)):
        s = packed[0]  # the views are ours: their shapes and dtype are too
    else:
        if (type(sensors) is not tuple or len(sensors) != m
                or not all(type(x) is np.ndarray and x.dtype == np.float64
                           and x.shape == (per, n) for x in sensors)
                or type(behaviors) is not np.ndarray or behaviors.dtype != np.float64
                or behaviors.shape != (m, n)):
            return None
        j = m * per
        s = np.empty((n, j + m))
        s[:, :j].reshape(n, per, m)[...] = np.stack(sensors).transpose(2, 1, 0)
        s[:, j:] = behaviors.T
    return s if not check or (0 <= s.min() and s.max() <= 1) else None  # NaN fails too


def decide(modulator, state, readings, angles) -> Decision | None:
    """:func:`~fdes_theory.behavior.decide` on the packed layout, or None if it does not apply.

    None means: not a float modulator of the packed kind, or input that is not
    plainly valid (the caller then checks it in full and takes the other paths).
    With numba installed (the ``fast`` extra) the cycle runs as one compiled kernel
    (:mod:`fdes_theory._kernel`), else as numpy calls; both give the same numbers.
    Set the environment variable ``FDES_NUMBA=0`` to use numpy even with numba.
    """
    lay: Layout | None = modulator.__dict__.get("_layout")
    if lay is None:
        return None
    m, per = lay.m, lay.per
    if type(readings) not in (list, tuple) or len(readings) != m:
        return None
    for zi in readings:
        if type(zi) not in (list, tuple) or len(zi) != per:
            return None
    flat = [v for zs in zip(*readings) for v in zs]       # sensor-major, as the columns
    if _floats(flat, m * per) is None:
        return None
    angles = _floats(angles, m)
    if angles is None:
        return None
    kernel = _KERNEL[0] if _KERNEL else _load_kernel()
    s = _packed_state(state, lay, check=kernel is None)
    if s is None:
        return None
    if kernel is not None:
        return _decide_compiled(kernel, lay, modulator, s, flat, angles)
    return _decide_numpy(lay, modulator, s, flat, angles)


_KERNEL = []  # [the compiled kernel, or None] once looked up


def _load_kernel():
    """The compiled kernel, or None without numba (or with ``FDES_NUMBA=0``)."""
    kernel = None
    if os.environ.get("FDES_NUMBA", "1") != "0":
        try:
            from ._kernel import kernel
        except ImportError:  # numba is an optional extra
            kernel = None
    _KERNEL[:] = [kernel]
    return kernel


def _decide_compiled(kernel, lay: Layout, modulator, s, flat, angles):
    """The cycle in :mod:`fdes_theory._kernel`'s compiled loops."""
    ok, new, gamma, predicted, executed, beta, coop, winner, o, c = kernel(
        np.array(flat + [0.0] * lay.m), s, np.array(angles), *lay.kernel_constants,
        modulator.crisp, modulator.normalize, modulator.combine == "mean", modulator.cooperate)
    if not ok:
        return None
    return _decision(lay, new, gamma, predicted, int(winner), coop, executed, beta,
                     o if lay.any_L else None, c if lay.any_W else None)


def _decision(lay: Layout, new, gamma, predicted, winner, coop, executed, beta, o, c):
    """The Decision of a packed cycle; ``new`` is the packed memory, (N, J + M)."""
    n, m, per = lay.n, lay.m, lay.per
    j = m * per
    sensors = tuple(new[:, :j].reshape(n, per, m).transpose(2, 1, 0))  # (J_i, N) views
    memory = _new(ModulatorState, (sensors, new[:, j:].T))
    memory.__dict__["_packed"] = (new, (n, m, per))
    return _new(Decision, (
        memory, sensors, gamma.T, predicted.T, winner, coop, executed.T, beta,
        None if o is None or not lay.behaviors_have_L else o[j:],
        None if c is None or not lay.behaviors_have_W else c[j:],
        _nones(per, m) if o is None else _per_behavior(list(o), lay.has_L, m, j, lay),
        _nones(per, m) if c is None else _per_behavior(list(c), lay.has_W, m, j, lay)))


_FIELDS = {cls: tuple(f.name for f in fields(cls)) for cls in (Decision, ModulatorState)}


def _new(cls, values):
    """``cls(*values)`` for these frozen dataclasses (no __post_init__), without the
    per-field ``object.__setattr__`` of a frozen dataclass's __init__."""
    obj = object.__new__(cls)
    obj.__dict__.update(zip(_FIELDS[cls], values, strict=True))
    return obj


def _decide_numpy(lay: Layout, modulator, s, flat, angles):
    """The cycle in numpy calls on the packed layout."""
    n, m, per = lay.n, lay.m, lay.per
    j = m * per
    # 1. Prediction: every F_ij and F_i steps at once (eq. 4.11, 4.8, 4.4). F_i takes its
    # patterns P with possibility 1: s ∘ (c·P) = c·(s ∘ P) exactly, so these serve its
    # prediction and its execution. Each row of the products is s_n·(c_e·Q[n, m]).
    z = np.array(flat + [0.0] * m)
    poss = _possibilities(lay, z)                          # (E + 1, A)
    if not (0 <= poss.min() and poss.max() <= 1):        # NaN fails, as may rounding by a hair
        return None
    if modulator.crisp:
        poss[:n] = _crisp(poss[:n], lay)
        poss[:, j:] = 1.0
    prod = poss.take(lay.step_poss, axis=0)
    prod *= lay.step_q
    prod *= s.take(lay.step_state, axis=0)
    work = np.empty((n * n + 2 * n, j + m))                # ṡ^e, s, ṡ: see Layout.form_left
    step = _max(prod.reshape(lay.slots, n * n, j + m), axis=0, out=work[:n * n])
    events = step.reshape(n, n, j + m)                      # (E, N, A): ṡ^e of each
    work[n * n:n * n + n] = s
    nxt = _max(events, axis=0, out=work[n * n + n:])        # (N, A), eq. 4.5
    outputs = nxt[:, :j]
    if modulator.normalize:
        outputs = outputs / np.maximum(_max(outputs, axis=0), _TINY)
    else:
        outputs = outputs.copy()
    # ... their outputs combine into γ_i (eq. 4.13), in the general path's order ...
    rows = outputs.reshape(n, per, m)
    if modulator.combine == "mean":
        gamma = _add(rows, axis=1) / per
    else:
        gamma = _max(rows, axis=1)
    own = _crisp(gamma, lay) if modulator.crisp else gamma  # (E, M), eq. 4.17
    reach = events[:, :, j:]                                # (E, N, M): s_i ∘ P_i^e
    chosen = own[:, None, :] * reach
    predicted = _max(chosen, axis=0)                        # (N, M)

    # 2. Control: the Arbiter (Steps 1–4, as behavior._arbitrate) ...
    level = predicted.argmax(axis=0).tolist()
    top = max(level)
    prio = lay.priorities
    winner = max((i for i, k in enumerate(level) if k == top), key=prio.__getitem__)
    if modulator.cooperate:
        limits, aw = lay.limits[winner], angles[winner]
        coop = [i == winner or abs((angles[i] - aw + 180.0) % 360.0 - 180.0) <= limits[i] + 1e-9
                for i in range(m)]
    else:
        coop = [i == winner for i in range(m)]
    # ... and the F_i outside [B̂] get deactivating events (eq. 4.14–4.15): the largest
    # component of ṡ_i for event 1, the smallest for the others. 3. Action execution.
    if all(coop):
        reach[...] = chosen
        executed = predicted.copy()
    else:
        p = predicted.T.tolist()
        chosen = own.copy()
        for i in range(m):
            if not coop[i]:
                chosen[0, i], chosen[1:, i] = max(p[i]), min(p[i])
        np.multiply(chosen[:, None, :], reach, out=reach)
        executed = _max(reach, axis=0)
    kept = executed / np.maximum(_max(executed, axis=0), _TINY) if modulator.normalize else executed
    beta = []                                               # eq. 4.16, as defuzzify() adds
    for mu in executed.T.tolist():
        total, weighted = mu[0], mu[0] * 0.0
        for v, level_n in zip(mu[1:], lay.levels[1:], strict=True):
            total, weighted = total + v, weighted + v * level_n
        beta.append(weighted / total if total != 0 else 0.0)
    if not modulator.cooperate:
        beta = [b if i == winner else 0.0 for i, b in enumerate(beta)]
    beta = np.array(beta)

    # Observability and controllability (eq. 4.9, 4.10) of all J + M automata at once:
    # every F_ij on its step, every F_i on its executed step.
    o = c = None
    if lay.form_terms:
        nxt[:, j:] = kept                                   # F_ij: ṡ_ij before normalising
        form = work.take(lay.form_left, axis=0)
        form *= lay.form_matrix
        form *= work.take(lay.form_right, axis=0)
        terms = _max(form.reshape(-1, lay.form_terms, j + m), axis=0)     # (R, A)
        if lay.any_L:
            sums = _add(terms[:2 * n].reshape(n, 2, j + m), axis=0)    # Σ_e x∘L∘xᵀ, Σ_e x∘1∘xᵀ
            o = 1 - sums[0] / np.maximum(sums[1], _TINY)    # O = 1 where the sums vanish
        if lay.any_W:
            c = 1 - terms[-1]
    new = np.empty((n, j + m))                              # the memory, packed
    new[:, :j] = outputs
    new[:, j:] = kept
    return _decision(lay, new, gamma, predicted, winner, np.array(coop), executed, beta, o, c)


def _nones(per, m):
    return tuple([None] * per for _ in range(m))


def _per_behavior(values, has, m, j, lay: Layout | None = None):
    """The first ``j`` (sensor-major) ``values`` per behaviour, None where the automaton
    has no L (or W)."""
    if has is True:
        if lay is not None and m > 1:
            return lay.by_behavior(values)
        return tuple(map(values.__getitem__, [slice(i, j, m) for i in range(m)]))
    return tuple([v if h else None for v, h in zip(values[i:j:m], has[i], strict=True)]
                 for i in range(m))
