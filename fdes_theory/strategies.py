"""Hypothesis strategies for FDES objects, for testing your own models.

Each strategy draws valid objects of this toolkit: possibilities, state
vectors, event matrices, transition structures, membership functions and whole
automata, as floats or (``exact=True``) as sympy Rationals.

Examples
--------
A law of your own model, checked on many automata:

>>> from hypothesis import given, settings
>>> from fdes_theory import strategies as fst
>>> @settings(max_examples=20)
... @given(fst.automata(max_states=4))
... def test_next_state_is_fuzzy(g):
...     s = g.step().next_state
...     assert ((0 <= s) & (s <= 1)).all()
>>> test_next_state_is_fuzzy()
"""

from __future__ import annotations

import numpy as np
import sympy
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from .automaton import FuzzyAutomaton
from .membership import PiecewiseLinear
from .structure import from_patterns, reach_structure, undesired_transitions

__all__ = [
    "automata",
    "event_matrices",
    "fuzzy_arrays",
    "fuzzy_values",
    "fuzzy_vectors",
    "inconsistency_matrices",
    "membership_functions",
    "modulators",
    "overlaps",
    "reach_structures",
    "readings",
    "structures",
]


def fuzzy_values(*, exact: bool = False, max_denominator: int = 12):
    """Possibilities in [0, 1]: floats, or Rationals with small denominators."""
    if exact:
        return st.integers(1, max_denominator).flatmap(
            lambda q: st.integers(0, q).map(lambda p: sympy.Rational(p, q)))
    return st.floats(0, 1, allow_nan=False, allow_infinity=False)


def fuzzy_arrays(shape, *, exact: bool = False):
    """Arrays of possibilities of a fixed ``shape`` (float64, or object of Rationals)."""
    if exact:
        size = int(np.prod(shape))
        return st.lists(fuzzy_values(exact=True), min_size=size, max_size=size).map(
            lambda v: np.array(v, dtype=object).reshape(shape))
    return hnp.arrays(np.float64, shape, elements=fuzzy_values())


def _size(value, lo, hi):
    return st.just(value) if value is not None else st.integers(lo, hi)


def fuzzy_vectors(n: int | None = None, *, max_states: int = 6, exact: bool = False):
    """State vectors of length ``n`` (drawn in 1…``max_states`` when not given)."""
    return _size(n, 1, max_states).flatmap(lambda k: fuzzy_arrays((k,), exact=exact))


def event_matrices(n: int, n_events: int | None = None, *, max_events: int = 5,
                   exact: bool = False, sparse: bool = True):
    """Stacks of E event matrices, shape (E, n, n).

    ``sparse=True`` zeroes a random pattern of entries, as real structures do.
    """
    def build(e):
        vals = fuzzy_arrays((e, n, n), exact=exact)
        if not sparse:
            return vals
        return st.tuples(vals, hnp.arrays(bool, (e, n, n))).map(
            lambda t: np.where(t[1], t[0], t[0] * 0))
    return _size(n_events, 1, max_events).flatmap(build)


def structures(n_states: int | None = None, n_events: int | None = None, *,
               max_states: int = 6, max_events: int = 5):
    """Arbitrary transition structures (networkx MultiDiGraphs)."""
    return st.tuples(_size(n_states, 1, max_states), _size(n_events, 1, max_events)).flatmap(
        lambda ne: hnp.arrays(bool, (ne[1], ne[0], ne[0]))).map(from_patterns)


def reach_structures(*, max_states: int = 6):
    """Structures of the reach rule (Fig. 5.3, 7.5) with random N, down ≥ 1 and up ≥ 1."""
    return st.integers(1, max_states).flatmap(lambda n: st.builds(
        reach_structure, st.just(n), down=st.integers(1, max(n, 1)), up=st.integers(1, max(n, 1))))


def inconsistency_matrices(n: int, *, exact: bool = False):
    """Symmetric matrices with zero diagonal, like L of §4.5.3."""
    def sym(m):
        m = np.maximum(m, m.T) if m.dtype != object else _sym_exact(m)
        np.fill_diagonal(m, m.flat[0] * 0)
        return m
    return fuzzy_arrays((n, n), exact=exact).map(sym)


def _sym_exact(m):
    out = m.copy()
    for a in range(m.shape[0]):
        for b in range(m.shape[0]):
            out[a, b] = max(m[a, b], m[b, a])
    return out


def membership_functions(*, lo: float = 0.0, hi: float = 10.0, max_points: int = 5):
    """Piecewise-linear membership functions with breakpoints in [lo, hi]."""
    return st.integers(1, max_points).flatmap(lambda k: st.tuples(
        st.lists(st.floats(lo, hi), min_size=k, max_size=k, unique=True).map(sorted),
        st.lists(fuzzy_values(), min_size=k, max_size=k),
    )).map(lambda xy: PiecewiseLinear(tuple(xy[0]), tuple(xy[1])))


def overlaps(*, exact: bool = False, max_denominator: int = 20):
    """Overlaps λ of neighbouring membership functions (§4.5.3), across the open (0, 1).

    Floats lie in [0.05, 0.95]: strictly inside (0, 1), so the functions of a
    :func:`~fdes_theory.membership.partition` leave no gap, and no λ is so small
    that its products underflow. ``exact=True`` draws Rationals p/q in (0, 1).
    """
    if exact:
        return st.integers(2, max_denominator).flatmap(
            lambda q: st.integers(1, q - 1).map(lambda p: sympy.Rational(p, q)))
    return st.floats(0.05, 0.95)


@st.composite
def automata(draw, *, max_states: int = 5, max_events: int = 4, exact: bool = False,
             observability: bool = True):
    """Whole :class:`FuzzyAutomaton` objects with events, degrees d_e, L and W."""
    n = draw(st.integers(1, max_states))
    events = draw(event_matrices(n, max_events=max_events, exact=exact))
    e = events.shape[0]
    degrees = draw(fuzzy_arrays((e,), exact=exact)) if observability else None
    L = draw(inconsistency_matrices(n, exact=exact))
    W = draw(hnp.arrays(bool, (n, n))).astype(float)
    if exact:
        W = W.astype(int).astype(object)
    return FuzzyAutomaton(events, draw(fuzzy_arrays((n,), exact=exact)), degrees, L=L, W=W)


@st.composite
def modulators(draw, *, max_behaviors: int = 4, max_states: int = 4, max_sensors: int = 3,
               crisp: bool = False, cooperate: bool = True, min_states: int = 2,
               options: bool = False, gaps: bool = False, zero_states: bool = False,
               sensor_events: bool = False, sensor_measures: bool = False, overlap=None):
    """Behaviour modulators (§4.4) over reach structures, with partition MFs on [0, 1].

    Each F_ij uses the N triangles of :func:`~fdes_theory.membership.partition`,
    in increasing or reversed order (higher readings raise or lower the
    activity, as in §5.3), random d_e, and random initial states. The triangles
    cross at height ``overlap`` (λ); by default λ is drawn by :func:`overlaps`,
    once per modulator. Each behaviour draws its own number of sensors J_i
    (1 … ``max_sensors``).

    The keywords widen what is drawn (all off by default):

    - ``min_states``: the fewest states N (1 is allowed: one state, one event);
    - ``options``: the modulator's options drawn too: ``combine``, ``carry``,
      ``rescale`` and ``step1_ties`` (see :class:`~fdes_theory.behavior.Modulator`);
    - ``gaps``: some F_ij get membership functions with gaps, readings where
      every possibility is 0;
    - ``zero_states``: some initial states are all zero;
    - ``sensor_events``: some F_ij have a number of events E ≠ N (arbitrary
      structures with 1 … N + 2 events);
    - ``sensor_measures``: each F_ij may get its own L and W (as in Chapter 5).

    Examples
    --------
    >>> from hypothesis import HealthCheck, given, settings
    >>> from fdes_theory import strategies as fst
    >>> from fdes_theory.behavior import decide, initial_state
    >>> from fdes_theory.errors import FDESUnderflowError
    >>> @settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    ... @given(fst.modulators(options=True, gaps=True, min_states=1), st.data())
    ... def test_beta_is_in_0_1(mod, data):
    ...     z, angles = data.draw(fst.readings(mod))
    ...     try:
    ...         d = decide(mod, initial_state(mod), z, angles)
    ...     except FDESUnderflowError:  # rescale="none" on states drawn near 2**-511
    ...         return
    ...     assert ((0 <= d.beta) & (d.beta <= 1)).all()
    >>> test_beta_is_in_0_1()
    """
    from .behavior import CARRY, RESCALE, STEP1_TIES, Behavior, Modulator, SensorFDES

    n = draw(st.integers(min_states, max_states))
    m = draw(st.integers(1, max_behaviors))
    rule = st.builds(reach_structure, st.just(n), down=st.integers(1, n), up=st.integers(1, n))
    lam = draw(overlaps()) if overlap is None else overlap

    def state():
        if zero_states and draw(st.integers(0, 3)) == 0:
            return np.zeros(n)
        return draw(fuzzy_arrays((n,)))

    behaviors = []
    for i in range(m):
        sensors = []
        for _ in range(draw(st.integers(1, max_sensors))):
            g = draw(rule)
            e = n
            if sensor_events and draw(st.booleans()):
                e = draw(st.integers(1, n + 2))
                g = draw(structures(n_states=n, n_events=e))
            mfs = _gapped(e) if gaps and draw(st.booleans()) else _covering(e, lam)
            order = mfs if draw(st.booleans()) else mfs[::-1]
            L = W = None
            if sensor_measures:
                L = draw(inconsistency_matrices(n)) if draw(st.booleans()) else None
                W = draw(hnp.arrays(bool, (n, n))).astype(float) if draw(st.booleans()) else None
            sensors.append(SensorFDES(g, order, state(), degrees=draw(fuzzy_arrays((e,))),
                                      L=L, W=W))
        g = draw(rule)
        behaviors.append(Behavior(f"B{i + 1}", i + 1, tuple(sensors), g, state(),
                                  L=draw(inconsistency_matrices(n)),
                                  W=undesired_transitions(g)))
    delta = draw(st.floats(0, 180))
    extra = {}
    if options:
        extra = {"combine": draw(st.sampled_from(["mean", "max"])),
                 "carry": draw(st.sampled_from(CARRY)),
                 "rescale": draw(st.sampled_from(RESCALE)),
                 "step1_ties": draw(st.sampled_from(STEP1_TIES))}
    return Modulator(tuple(behaviors), delta=delta, crisp=crisp, cooperate=cooperate, **extra)


def _covering(e, overlap=0.5):
    """e membership functions covering [0, 1] (a partition crossing at ``overlap``; one
    shoulder if e = 1)."""
    from .membership import partition, triangle

    return (triangle(0.0, 0.0, 1.0),) if e == 1 else partition(0.0, 1.0, e, overlap=overlap)


def _gapped(e):
    """e narrow triangles on [0, 1] with gaps between them (shoulders at the ends)."""
    from .membership import triangle

    if e == 1:
        return (triangle(0.25, 0.5, 0.75),)
    step = 1.0 / (e - 1)
    peaks = [k * step for k in range(e)]
    half = 0.3 * step
    return tuple(triangle(p if k == 0 else p - half, p, p if k == e - 1 else p + half)
                 for k, p in enumerate(peaks))


def readings(modulator, *, lo: float = 0.0, hi: float = 1.0):
    """One decision cycle's inputs for ``modulator``: (readings, angles in degrees)."""
    per_behavior = [st.lists(st.floats(lo, hi), min_size=len(b.sensors),
                             max_size=len(b.sensors)) for b in modulator.behaviors]
    m = len(modulator.behaviors)
    return st.tuples(st.tuples(*per_behavior),
                     st.lists(st.floats(-180, 180), min_size=m, max_size=m))
