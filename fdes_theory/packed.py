"""The fast form of the decision cycle (§4.4) for float models: one packed layout.

:func:`fdes_theory.behavior.decide` is defined by the *reference cycle* of
:mod:`fdes_theory.behavior`, written behaviour by behaviour and sensor by sensor
as §4.4 reads (Steps 1–5). For a float modulator this module computes the same
numbers, to the last bit, on one packed layout of all J + M automata of the
modulator (J sensor FDESs F_ij, M behaviours F_i, N states each), with the
automaton axis *last*: every maximum and sum of the cycle then runs over a
leading axis, which numpy does as one element-wise pass over contiguous rows,
and every product is formed on rows gathered by precomputed indices, so that
the numpy form takes about forty calls. With numba installed (the ``fast``
extra) and the environment variable ``FDES_NUMBA`` not ``0``, the same cycle
runs as one compiled kernel (:mod:`fdes_theory._packed_kernel`): the same
operations in the same order, in loops.

Every model the toolkit builds fits the layout; what differs between models is
padded, never sent elsewhere:

- behaviours with fewer sensors than the most (unequal J_i) get empty sensor
  columns, whose outputs are exactly 0 and add nothing to eq. 4.13 (the mean
  divides by each behaviour's own J_i);
- an F_ij with fewer events than E = max(N, every E_ij) gets empty events
  (pattern 0, d_e = 1), which add exact zeros to eq. 4.5 and eq. 4.9;
- membership functions that are not :class:`~fdes_theory.membership.PiecewiseLinear`
  (or whose breakpoints are too close for a finite slope) are called one by one,
  as the reference calls them, and their values put in place;
- any N (N = 1 included) and any J_i: every sum of the cycle is taken in the
  reference's order (sensor 1 … J_i, state 1 … N, event 1 … E).

The rearrangements are exact for possibilities and states in [0, 1]:

- an event with possibility c and 0/1 pattern P is c·P, so its max-product
  with a state is ``s ∘ (c·P) = max_n s_n·c·P`` and every product is the one
  the reference rounds;
- rounded multiplication by s ≥ 0 is monotone, so ``s·max(u, v) =
  max(s·u, s·v)`` exactly: the observability-weighted event of eq. 4.8,
  ``c·(d·P) ∪ (1 − d)·I ∪ c·((1 − d)·R)``, steps as the maximum of
  ``s ∘ (c·Q)`` with the constant ``Q = d·P ∪ (1 − d)·R`` and the diagonal
  term ``s·(1 − d)``, and ``x ∘ 1 ∘ xᵀ`` of eq. 4.9 is (max x)²;
- numpy adds up to seven numbers in order along any axis, and more than seven
  in order along a leading axis of a wider array; beyond that this module adds
  in explicit order.

:func:`cycle` returns None for input it does not recognise at a glance
(non-float readings or angles, states out of [0, 1], a membership value out of
[0, 1] or not a float) and, with ``rescale="none"``, when a vector of the cycle
has fallen below 2⁻⁵¹¹ (where the reference raises
:class:`~fdes_theory.errors.FDESUnderflowError`): the caller then runs the
reference, which checks the input in full and gives the same numbers or the
error. It has no other fallback.

This module knows nothing of :mod:`fdes_theory.behavior`'s classes (no import
circle): it reads the behaviours' attributes, and returns plain arrays that
:func:`~fdes_theory.behavior.decide` turns into a
:class:`~fdes_theory.behavior.Decision`.

Examples
--------
>>> from fdes_theory.behavior import decide, initial_state
>>> from fdes_theory.textbook import example_modulator
>>> mod = example_modulator()
>>> lay = mod._layout                         # built once, with the modulator
>>> (lay.n, lay.m, lay.per, lay.events)       # N, M, the most J_i, the most E
(3, 3, 2, 3)
>>> s = pack(initial_state(mod).sensors, initial_state(mod).behaviors, lay)
>>> out = cycle(lay, s, [[0.2, 0.9]] * 3, [0.0, 10.0, 90.0])
>>> out.winner, out.beta.round(3).tolist()
(2, [0.452, 0.452, 0.547])
"""

from __future__ import annotations

import functools
import math
import operator
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ._compiled import compiled_module
from .membership import PiecewiseLinear

__all__ = ["Layout", "Raw", "UNDERFLOW", "cycle", "layout", "pack"]

_TINY = 5e-324  # the least positive double: max(den, _TINY) is den for every den > 0
UNDERFLOW = math.ldexp(1.0, -511)
"""With ``rescale="none"`` a vector whose largest component is positive but below this
(≈ 1.5·10⁻¹⁵⁴) stops the cycle: its squares (eq. 4.9) and its products with another such
number leave the normal range of floating point."""
_FLOATS = (float, np.float64)
_max, _add = np.maximum.reduce, np.add.reduce  # the ufuncs themselves: no method wrappers
_IN_ORDER = 7  # numpy adds up to 7 numbers in order along any axis (8+: pairwise inner)

# the options as the kernel takes them: one int of flags, the rescaling a code
CRISP, MEAN, COOPERATE, CARRY_PREDICTED, TIES_HIGHER = 1, 2, 4, 8, 16
RESCALE_SHIFT = 5
RESCALES = ("per_sensor", "per_behavior", "none")


class Raw(NamedTuple):
    """What one packed cycle computes, in the packed layout (automaton axis last)."""

    memory: np.ndarray
    """(N, A): the states the next cycle starts from, every F_ij then every F_i."""
    gamma: np.ndarray
    """(N, M): γ_i^e (eq. 4.13)."""
    predicted: np.ndarray
    """(N, M): ṡ_i."""
    winner: int
    cooperative: np.ndarray
    """(M,) bool: [B̂]."""
    executed: np.ndarray
    """(N, M): ṡ̃_i."""
    beta: np.ndarray
    """(M,): β_i (eq. 4.16)."""
    observability: np.ndarray | None
    """(A,): O of every automaton (None if none has an L)."""
    controllability: np.ndarray | None
    """(A,): C of every automaton (None if none has a W)."""


@dataclass(frozen=True, eq=False)
class Layout:
    """A float modulator's constants in the packed layout (automaton axis last).

    Column ``a`` of every array is one automaton: sensor jj of behaviour i is
    column ``jj·M + i`` (sensor-major, so the sensors of one behaviour are a
    strided slice and γ sums leading rows), behaviour i is column ``J + i``
    with J = M·``per``. A behaviour with fewer than ``per`` sensors has empty
    columns (all zero) after its own. Products are formed on rows gathered by
    precomputed indices (``take``), so every numpy call works on equal shapes
    and reduces over its leading axis.
    """

    n: int
    m: int
    per: int
    """The most sensors of any behaviour (J_i ≤ per)."""
    counts: tuple
    """J_i of each behaviour."""
    events: int
    """E: the most events of any automaton (at least N)."""
    flags: int
    """The options as bits (``CRISP | MEAN | …``) and the rescaling's code."""
    crisp: bool
    mean: bool
    cooperate: bool
    carry_predicted: bool
    ties_higher: bool
    rescale: int
    """0 per_sensor, 1 per_behavior, 2 none."""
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
    called: np.ndarray
    """(K, 2): (event, column) of every membership function called one by one."""
    called_functions: tuple
    """… the K functions themselves."""
    step_poss: np.ndarray
    """Rows of the step products (slot k, event e, state t): the possibility row taken."""
    step_state: np.ndarray
    """… the state component taken (k, or t for the diagonal slot k = N)."""
    step_q: np.ndarray
    """… the constant factor: Q = d·P ∪ (1 − d)·R of F_ij (P of F_i) at [k, t] of event e,
    and 1 − d_e in the diagonal slot (0 for the F_i); shape (rows, A)."""
    slots: int
    """N + 1 with degrees of observability (the diagonal slot), else N."""
    form_left: np.ndarray
    """The products x_n·M[n, k]·y_k of eq. 4.9 and 4.10, as rows (pair p, term r) of one
    array; the row of the work array taken as x. The work array stacks ṡ^e (rows
    e·N + n), s (rows E·N + n) and ṡ (rows E·N + N + n); the terms are, for each event e,
    x∘L∘xᵀ and x∘1∘xᵀ (r = 2e, 2e + 1) where some L is given, then s∘W∘ṡᵀ (the last r)
    where some W is."""
    form_right: np.ndarray
    """… the row taken as y."""
    form_matrix: np.ndarray
    """(rows, A): M[n, k] (L, 1 or W), 0 where an automaton has none."""
    form_terms: int
    """R, the number of terms (0: no automaton has an L or a W)."""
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
    """The levels (n − 1)/(N − 1) of eq. 4.16 (1 for N = 1, as defuzzify)."""
    divisors: np.ndarray
    """(M,): J_i as floats, the divisors of the mean of eq. 4.13."""
    level_array: np.ndarray
    """… the levels as an array; also ``priority_array`` and ``limit_array`` (M, M), for
    the kernel."""
    priority_array: np.ndarray
    limit_array: np.ndarray
    event_index: np.ndarray
    """(E, 1): 0 … E − 1."""
    sensor_columns: tuple
    """Per behaviour, its sensors' columns (jj·M + i for jj < J_i)."""

    @functools.cached_property
    def kernel_constants(self) -> tuple:
        """The kernel's arguments after z, s, the angles and the called values (the segments'
        slopes, starts and heights as one array, the step rows' possibility and state rows as
        one, the form rows' left and right rows as one: fewer arguments to pass)."""
        return (self.edges, np.stack([self.slopes, self.starts, self.heights]), self.called,
                np.stack([self.step_poss, self.step_state]), self.step_q,
                np.stack([self.form_left, self.form_right]), self.form_matrix, self.form_terms,
                self.any_L, self.priority_array, self.limit_array, self.level_array,
                self.divisors, self.n, self.m, self.per, self.events, self.flags)

    @functools.cached_property
    def key(self) -> tuple:
        """(N, M, per, counts): what a packed memory made for this layout records."""
        return self.n, self.m, self.per, self.counts

    @functools.cached_property
    def zeros(self) -> list:
        """M zeros: the readings of the F_i's columns (unused)."""
        return [0.0] * self.m

    @functools.cached_property
    def equal_counts(self) -> bool:
        """Whether every behaviour has ``per`` sensors (no empty columns)."""
        return len(set(self.counts)) == 1

    @functools.cached_property
    def by_behavior(self):
        """The first J values of a list (sensor-major), a list per behaviour, as one call."""
        if self.equal_counts and self.m > 1:
            return operator.itemgetter(*[slice(i, self.m * self.per, self.m)
                                         for i in range(self.m)])
        cols = self.sensor_columns
        return lambda values: tuple([values[c] for c in cs] for cs in cols)


def layout(behaviors, delta, *, crisp: bool, combine: str, cooperate: bool, carry: str,
           rescale: str, step1_ties: str) -> Layout | None:
    """The packed constants of a modulator, or None for an exact model.

    ``behaviors`` are the modulator's (checked) behaviours, ``delta`` the checked δ,
    the keywords its options. Exact models (sympy d_e, L or W) take the reference.
    """
    sensors = [f for b in behaviors for f in b.sensors]
    automata = [*sensors, *behaviors]
    if any(x is not None and x.dtype == object
           for x in [*(f.degrees for f in sensors), *(g.L for g in automata),
                     *(g.W for g in automata)]):
        return None
    from .algebra import unobservable

    n, m = behaviors[0].n_states, len(behaviors)
    counts = tuple(len(b.sensors) for b in behaviors)
    per = max(counts)
    ev = max(n, *(f.structure.shape[0] for f in sensors))
    j = m * per
    # sensor-major order: column jj·M + i is sensor jj of behaviour i (None: an empty column)
    columns = [behaviors[i].sensors[jj] if jj < counts[i] else None
               for jj in range(per) for i in range(m)]
    patterns = np.zeros((j, ev, n, n))                        # padded: no transitions
    d = np.ones((j, ev))                                       # padded: d_e = 1, 1 − d_e = 0
    for col, f in enumerate(columns):
        if f is not None:
            e = f.structure.shape[0]
            patterns[col, :e] = f.structure
            if f.degrees is not None:
                d[col, :e] = f.degrees
    omd = 1 - d                                                                 # (J, E)
    paths = (unobservable(patterns) > 0).astype(float)
    own = np.zeros((m, ev, n, n))
    own[:, :n] = np.stack([b.structure for b in behaviors])
    q = np.concatenate([np.maximum(d[..., None, None] * patterns, omd[..., None, None] * paths),
                        own])
    slots = n + 1 if any(f.degrees is not None for f in sensors) else n
    diag = np.concatenate([omd, np.zeros((m, ev))])                            # (A, E)
    rows = [(k, e, t) for k in range(slots) for e in range(ev) for t in range(n)]
    step_q = np.array([q[:, e, k, t] if k < n else diag[:, e] for k, e, t in rows])
    step_poss = np.array([e if k < n else ev for k, e, t in rows])
    step_state = np.array([k if k < n else t for k, e, t in rows])

    edges, slopes, starts, heights, base, called = _segment_table(
        [None if f is None else f.mfs for f in columns], m, ev)
    form = _forms([*columns, *behaviors], n, ev)

    def by_behavior(flags):  # True when all are set (the common case, see _per_behavior)
        if all(flags):
            return True
        return tuple(tuple(flags[jj * m + i] for jj in range(counts[i])) for i in range(m))

    limits = (tuple(delta[w].tolist() for w in range(m)) if delta.ndim == 2
              else tuple([float(delta)] * m for _ in range(m)))
    levels = np.ones(1) if n == 1 else np.arange(n) / (n - 1)                  # as defuzzify()
    code = RESCALES.index(rescale)
    flags = ((CRISP if crisp else 0) | (MEAN if combine == "mean" else 0)
             | (COOPERATE if cooperate else 0) | (CARRY_PREDICTED if carry == "predicted" else 0)
             | (TIES_HIGHER if step1_ties == "higher" else 0) | code << RESCALE_SHIFT)
    present = [f is not None for f in columns]
    return Layout(
        n=n, m=m, per=per, counts=counts, events=ev, flags=flags, crisp=crisp,
        mean=combine == "mean", cooperate=cooperate, carry_predicted=carry == "predicted",
        ties_higher=step1_ties == "higher", rescale=code,
        edges=edges, slopes=slopes, starts=starts, heights=heights, base=base,
        called=np.array([(e, a) for e, a, _ in called], dtype=np.int64).reshape(-1, 2),
        called_functions=tuple(f for _, _, f in called),
        step_poss=step_poss, step_state=step_state, step_q=step_q, slots=slots,
        form_left=form[0], form_right=form[1], form_matrix=form[2], form_terms=form[3],
        has_L=by_behavior([p and f.L is not None for p, f in zip(present, columns)]),
        has_W=by_behavior([p and f.W is not None for p, f in zip(present, columns)]),
        any_L=any(g.L is not None for g in automata),
        any_W=any(g.W is not None for g in automata),
        behaviors_have_L=all(b.L is not None for b in behaviors),
        behaviors_have_W=all(b.W is not None for b in behaviors),
        priorities=[b.priority for b in behaviors], limits=limits,
        levels=levels.tolist(), divisors=np.array(counts, dtype=float),
        level_array=levels,
        priority_array=np.array([b.priority for b in behaviors], dtype=np.int64),
        limit_array=np.array(limits, dtype=float).reshape(m, m),
        event_index=np.arange(ev)[:, None],
        sensor_columns=tuple(tuple(jj * m + i for jj in range(counts[i])) for i in range(m)))


def _forms(automata, n, ev):
    """The rows of :attr:`Layout.form_left` …: (left, right, matrix, R); empty arrays and
    R = 0 when no automaton has an L or a W (``None`` in ``automata``: an empty column)."""
    zero, ones = np.zeros((n, n)), np.ones((n, n))
    real = [g for g in automata if g is not None]
    terms = []                            # (first row of x, first row of y, one M per automaton)
    if any(g.L is not None for g in real):
        L = [zero if g is None or g.L is None else g.L for g in automata]
        ones_ = [ones] * len(L)
        terms = [t for e in range(ev) for t in ((e * n, e * n, L), (e * n, e * n, ones_))]
    W = None
    if any(g.W is not None for g in real):
        W = [zero if g is None or g.W is None else g.W for g in automata]
        terms.append((ev * n, ev * n + n, W))
    if not terms:  # the kernel takes arrays even when there is nothing to compute
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, len(automata))), 0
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


def _points(f):
    """The breakpoints of a PiecewiseLinear as np.interp takes them, with the slopes of
    its segments; None if ``f`` is another callable or a slope is not finite."""
    if type(f) is not PiecewiseLinear:
        return None
    x, y = np.asarray(f.xs, float), np.asarray(f.ys, float)
    # distinct floats never subtract to 0 and the ys lie in [0, 1]: only overflow can occur
    with np.errstate(over="ignore"):
        slopes = (y[1:] - y[:-1]) / (x[1:] - x[:-1])
    return (x, y, slopes) if np.isfinite(slopes).all() else None


def _segment_table(mfs, m, ev):
    """Every f_ij^e as segments in the packed layout, row E and the M F_i columns the
    constant 1 (see :class:`Layout`); and the (event, column, function) of each function
    called one by one. ``mfs[col]`` are a column's functions (None: an empty column).

    A PiecewiseLinear with breakpoints x_0 … x_{k−1} has k + 1 segments, flat before
    x_0 and after x_{k−1}; in segment s a reading z takes ``slope·(z − start) + height``
    (np.interp's arithmetic). Every other function, an empty column and a padded event
    is the constant 0 in the table.
    """
    j = len(mfs)
    points = [[None] * ev if row is None else [_points(f) for f in row] + [None] * (ev - len(row))
              for row in mfs]
    called = [(e, col, f) for col, row in enumerate(mfs) if row is not None
              for e, f in enumerate(row) if points[col][e] is None]
    s = 1 + max([len(p[0]) for row in points for p in row if p is not None], default=1)
    a = j + m
    edges = np.full((s, ev + 1, a), np.inf)
    table = np.zeros((3, s, ev + 1, a))                   # slope, start, height
    edges[0] = -np.inf
    table[2, 0, :, j:] = table[2, 0, ev] = 1.0            # constant 1: 0·(z − 0) + 1
    for col, row in enumerate(points):
        for e, p in enumerate(row):
            if p is None:
                continue
            x, y, slopes = p
            k = len(x)
            edges[1:k + 1, e, col] = x
            table[1, :k + 1, e, col] = x[0], *x
            table[2, :k + 1, e, col] = y[0], *y
            table[0, 1:k, e, col] = slopes
    base = np.arange((ev + 1) * a).reshape(ev + 1, a) * s - 1
    return (edges, *(t.transpose(1, 2, 0).ravel() for t in table), base, called)


def _possibilities(lay: Layout, z):
    """(E + 1, A): f_ij^e(z_ij) for every tabled F_ij function (0 for the others), and 1 in
    row E and for every F_i, as np.interp computes it."""
    at = _add(lay.edges <= z, axis=0) + lay.base         # flat index of the segment
    return lay.slopes.take(at) * (z - lay.starts.take(at)) + lay.heights.take(at)


def _crisp(p, lay: Layout):
    """membership.crisp along axis 0: 1 at the first largest entry of each column where
    the column is not all zero, else 0."""
    index = lay.event_index if len(p) == lay.events else lay.event_index[:len(p)]
    return ((index == p.argmax(axis=0)) & (_max(p, axis=0) > 0)).astype(float)


def _in_order(x, axis: int):
    """The sum along ``axis`` in index order (numpy's own up to seven terms)."""
    k = x.shape[axis]
    if k <= _IN_ORDER:
        return _add(x, axis=axis)
    parts = np.moveaxis(x, axis, 0)
    total = parts[0] + parts[1]
    for part in parts[2:]:
        total = total + part
    return total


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


def pack(sensors, behaviors, lay: Layout, packed=None, *, check: bool = True):
    """The (N, A) packed states of a modulator's memory, or None if they are not float
    states in [0, 1] of the layout's shapes (``check=False``: the range is left to the
    kernel).

    ``sensors`` and ``behaviors`` are a :class:`~fdes_theory.behavior.ModulatorState`'s
    arrays; ``packed`` the packed array they are views of, if the previous cycle made
    them so (then nothing is copied).
    """
    n, m, per = lay.n, lay.m, lay.per
    if (packed is not None and (packed[1] is lay.key or packed[1] == lay.key)
            and behaviors.base is packed[0] and type(sensors) is tuple and len(sensors) == m
            and all(s.base is packed[0] for s in sensors)):
        s = packed[0]  # the views are ours: their shapes and dtype are too
    else:
        counts = lay.counts
        if (type(sensors) is not tuple or len(sensors) != m
                or not all(type(x) is np.ndarray and x.dtype == np.float64
                           and x.shape == (k, n) for x, k in zip(sensors, counts))
                or type(behaviors) is not np.ndarray or behaviors.dtype != np.float64
                or behaviors.shape != (m, n)):
            return None
        j = m * per
        if len(set(counts)) == 1:
            s = np.empty((n, j + m))
            s[:, :j].reshape(n, per, m)[...] = np.stack(sensors).transpose(2, 1, 0)
        else:
            s = np.zeros((n, j + m))                        # the empty columns stay zero
            for i, x in enumerate(sensors):
                s[:, i:i + (counts[i] - 1) * m + 1:m] = x.T
        s[:, j:] = behaviors.T
    return s if not check or (0 <= s.min() and s.max() <= 1) else None  # NaN fails too


def cycle(lay: Layout, s, readings, angles) -> Raw | None:
    """One decision cycle on the packed layout (the numbers of the reference), or None.

    ``s`` is the packed memory (:func:`pack`); ``readings[i][j]`` is z_ij and ``angles``
    the ∠A_i in degrees, as :func:`~fdes_theory.behavior.decide` takes them. None means:
    input not plainly valid, or (``rescale="none"``) a vector near underflow; the caller
    then runs the reference. With numba installed (the ``fast`` extra) the cycle runs as
    one compiled kernel (:mod:`fdes_theory._packed_kernel`), else as numpy calls; both
    give the same numbers. Set ``FDES_NUMBA=0`` to use numpy even with numba.
    """
    m, counts = lay.m, lay.counts
    if type(readings) not in (list, tuple) or len(readings) != m:
        return None
    for zi, k in zip(readings, counts):
        if type(zi) not in (list, tuple) or len(zi) != k:
            return None
    flat = _flat(lay, readings)
    if _floats(flat, len(flat)) is None:
        return None
    angles = _floats(angles, m)
    if angles is None:
        return None
    kernel = _KERNEL[0] if _KERNEL else _load_kernel()
    if lay.called_functions or kernel is None:
        return _run(lay, s, flat, angles, kernel)
    # the common case (_run without functions to call), compiled
    ok, new, gamma, predicted, executed, beta, coop, winner, o, c = kernel(
        np.array(flat + lay.zeros), s, np.array(angles), _NO_VALUES, *lay.kernel_constants)
    if not ok:
        return None
    return _raw((new, gamma, predicted, int(winner), coop, executed, beta,
                 o if lay.any_L else None, c if lay.any_W else None))


def _flat(lay: Layout, readings) -> list:
    """The readings sensor-major, as the columns (0.0 in the empty ones)."""
    if lay.equal_counts:
        return [v for zs in zip(*readings) for v in zs]
    counts = lay.counts
    return [readings[i][jj] if jj < counts[i] else 0.0 for jj in range(lay.per)
            for i in range(lay.m)]


def _run(lay: Layout, s, flat, angles, kernel) -> Raw | None:
    """The cycle on screened input (``flat``: the readings sensor-major, 0.0 in the empty
    columns; ``angles``: floats) in the compiled ``kernel``, or in numpy if it is None."""
    given = _called(lay, flat)
    if given is None:
        return None
    if kernel is not None:
        return _cycle_compiled(kernel, lay, s, flat, angles, given)
    if not (0 <= s.min() and s.max() <= 1):  # NaN fails too
        return None
    return _cycle_numpy(lay, s, flat, angles, given)


def _called(lay: Layout, flat):
    """The values of the functions called one by one (an empty array if none), or None
    if one is not a float in [0, 1] (the reference then reports it)."""
    if not lay.called_functions:
        return _NO_VALUES
    values = []
    for (_, col), f in zip(lay.called.tolist(), lay.called_functions):
        v = f(flat[col])
        if type(v) not in _FLOATS or not 0 <= v <= 1:
            return None
        values.append(float(v))
    return np.array(values)


_NO_VALUES = np.zeros(0)
_raw = functools.partial(tuple.__new__, Raw)  # Raw(*values) without the keyword handling
_KERNEL = []  # [the compiled kernel, or None] once looked up


def _load_kernel():
    """The compiled kernel, or None without numba (or with ``FDES_NUMBA=0``)."""
    module = compiled_module("_packed_kernel")
    _KERNEL[:] = [None if module is None else module.kernel]
    return _KERNEL[0]


def _cycle_compiled(kernel, lay: Layout, s, flat, angles, given) -> Raw | None:
    """The cycle in :mod:`fdes_theory._packed_kernel`'s compiled loops."""
    ok, new, gamma, predicted, executed, beta, coop, winner, o, c = kernel(
        np.array(flat + lay.zeros), s, np.array(angles), given, *lay.kernel_constants)
    if not ok:
        return None
    return _raw((new, gamma, predicted, int(winner), coop, executed, beta,
                 o if lay.any_L else None, c if lay.any_W else None))


def _cycle_numpy(lay: Layout, s, flat, angles, given) -> Raw | None:
    """The cycle in numpy calls on the packed layout."""
    n, m, per, ev = lay.n, lay.m, lay.per, lay.events
    j = m * per
    a = j + m
    # 1. Prediction: every F_ij and F_i steps at once (eq. 4.11, 4.8, 4.4). F_i takes its
    # patterns P with possibility 1: s ∘ (c·P) = c·(s ∘ P) exactly, so these serve its
    # prediction and its execution. Each row of the products is s_k·(c_e·Q[k, t]).
    z = np.array(flat + lay.zeros)
    poss = _possibilities(lay, z)                          # (E + 1, A)
    if len(given):
        poss[lay.called[:, 0], lay.called[:, 1]] = given
    if not (0 <= poss.min() and poss.max() <= 1):        # NaN fails, as may rounding by a hair
        return None
    if lay.crisp:
        poss[:ev] = _crisp(poss[:ev], lay)
        poss[:, j:] = 1.0
    prod = poss.take(lay.step_poss, axis=0)
    prod *= lay.step_q
    prod *= s.take(lay.step_state, axis=0)
    en = ev * n
    work = np.empty((en + 2 * n, a))                      # ṡ^e, s, ṡ: see Layout.form_left
    step = _max(prod.reshape(lay.slots, en, a), axis=0, out=work[:en])
    events = step.reshape(ev, n, a)                        # (E, N, A): ṡ^e of each
    work[en:en + n] = s
    nxt = _max(events, axis=0, out=work[en + n:])          # (N, A), eq. 4.5
    raw = nxt[:, :j]
    if lay.rescale == 0:                                   # per_sensor
        outputs = raw / np.maximum(_max(raw, axis=0), _TINY)
    elif lay.rescale == 1:                                 # per_behavior: their joint maximum
        top = _max(raw.reshape(n * per, m), axis=0)
        outputs = raw / np.tile(np.maximum(top, _TINY), per)
    else:
        outputs = raw.copy()
    # ... their outputs combine into γ_i (eq. 4.13), in the reference's order ...
    rows = outputs.reshape(n, per, m)
    if lay.mean:
        gamma = _in_order(rows, 1) / lay.divisors
    else:
        gamma = _max(rows, axis=1)
    own = _crisp(gamma, lay) if lay.crisp else gamma        # (N, M), eq. 4.17
    reach = events[:n, :, j:]                               # (N, N, M): s_i ∘ P_i^e
    chosen = own[:, None, :] * reach
    predicted = _max(chosen, axis=0)                        # (N, M)

    # 2. Control: the Arbiter (Steps 1–4, as behavior._arbitrate) ...
    if lay.ties_higher:
        level = (n - 1 - predicted[::-1].argmax(axis=0)).tolist()
    else:
        level = predicted.argmax(axis=0).tolist()
    top_level = max(level)
    prio = lay.priorities
    winner = max((i for i, k in enumerate(level) if k == top_level), key=prio.__getitem__)
    if lay.cooperate:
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
    if lay.rescale == 2:
        if _near_underflow(raw) or _near_underflow(predicted) or _near_underflow(executed):
            return None                                     # the reference raises
        scaled, kept = executed, predicted if lay.carry_predicted else executed
    else:
        scaled = executed / np.maximum(_max(executed, axis=0), _TINY)
        kept = (predicted / np.maximum(_max(predicted, axis=0), _TINY) if lay.carry_predicted
                else scaled)
    beta = []                                               # eq. 4.16, as defuzzify() adds
    levels = lay.levels
    for mu in executed.T.tolist():
        total, weighted = mu[0], mu[0] * levels[0]
        for v, level_n in zip(mu[1:], levels[1:], strict=True):
            total, weighted = total + v, weighted + v * level_n
        beta.append(weighted / total if total != 0 else 0.0)
    if not lay.cooperate:
        beta = [b if i == winner else 0.0 for i, b in enumerate(beta)]
    beta = np.array(beta)

    # Observability and controllability (eq. 4.9, 4.10) of all J + M automata at once:
    # every F_ij on its step, every F_i on its executed step (C: rescaled as kept).
    o = c = None
    if lay.form_terms:
        nxt[:, j:] = scaled                                 # F_ij: ṡ_ij before rescaling
        form = work.take(lay.form_left, axis=0)
        form *= lay.form_matrix
        form *= work.take(lay.form_right, axis=0)
        terms = _max(form.reshape(-1, lay.form_terms, a), axis=0)          # (R, A)
        if lay.any_L:
            # Σ_e x∘L∘xᵀ and Σ_e x∘1∘xᵀ: axis 0 of a contiguous (E, 2, A) array is the outer
            # loop of numpy's reduction, which adds in index order for any E
            sums = _add(terms[:2 * ev].reshape(ev, 2, a), axis=0)
            o = 1 - sums[0] / np.maximum(sums[1], _TINY)    # O = 1 where the sums vanish
        if lay.any_W:
            c = 1 - terms[-1]
    new = np.empty((n, a))                                  # the memory, packed
    new[:, :j] = outputs
    new[:, j:] = kept
    return _raw((new, gamma, predicted, winner, np.array(coop), executed, beta, o, c))


def _near_underflow(x) -> bool:
    """Whether a column of ``x`` has a largest component in (0, :data:`UNDERFLOW`)."""
    top = _max(x, axis=0)
    return bool(((top > 0) & (top < UNDERFLOW)).any())
