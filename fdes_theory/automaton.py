"""The fuzzy automaton of Definition 2: one step, observability, controllability.

``step`` is the one call most users need: from a state vector and a stack of
event matrices it returns every quantity of §4.3.1 (eq. 4.4–4.10).

Zero denominators are given a defined answer, documented in each function:
an all-zero set of next states is *observable* (O = 1: nothing is
inconsistent), and an all-zero state defuzzifies to β = 0 (no activity).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .algebra import fuzzy_or, max_product, max_product_form, unobservable
from .errors import FDESValueError, count, fuzzy_array

__all__ = [
    "FuzzyAutomaton",
    "Step",
    "controllability",
    "event_next_states",
    "next_state",
    "normalize",
    "observability",
    "observable_events",
    "run",
    "step",
]


def _check_model(state, events, degrees=None, state_name="state"):
    state = fuzzy_array(state, state_name)
    events = fuzzy_array(events, "events", min_ndim=3, square=True)
    n = events.shape[-1]
    if state.shape[-1] != n:
        raise FDESValueError(f"{state_name}: expected {n} components to match the {n}×{n} "
                             f"events, got {state.shape[-1]}")
    batch = events.shape[:-3]
    if degrees is not None:
        degrees = fuzzy_array(degrees, "degrees")
        if degrees.shape[-1] != events.shape[-3]:
            raise FDESValueError(
                f"degrees: expected one degree per event ({events.shape[-3]}), "
                f"got {degrees.shape[-1]}")
        batch = _broadcast("degrees", degrees.shape[:-1], "events", batch)
    _broadcast(state_name, state.shape[:-1], "events", batch)
    return state, events, degrees


def _broadcast(name, batch, other, other_batch):
    """The common batch shape of two arguments' leading axes, or an error naming both."""
    if batch == other_batch:  # the common case, without numpy
        return batch
    try:
        return np.broadcast_shapes(batch, other_batch)
    except ValueError:
        raise FDESValueError(f"{name}: expected leading (batch) axes that broadcast with those "
                             f"of {other}, got {batch} and {other_batch}") from None


def observable_events(events, degrees):
    """The observability-weighted events ``d·α ∪ (1 − d)·ά`` of eq. 4.8.

    ``events`` has shape ``(..., E, N, N)`` and ``degrees`` (the d_e) ``(..., E)``.
    """
    d = degrees[..., :, None, None]
    return fuzzy_or(d * events, (1 - d) * unobservable(events))


def event_next_states(state, events, degrees=None):
    """Next state for each event, ``ṡᵉ = s ∘ αᵉ`` (eq. 4.4), or eq. 4.8 given ``degrees``.

    Parameters
    ----------
    state : array_like, shape (..., N)
    events : array_like, shape (..., E, N, N)
    degrees : array_like, shape (..., E), optional
        Degrees of observability d_e; ``None`` means every event is fully
        observable (d_e = 1), which reduces eq. 4.8 to eq. 4.4.

    Returns
    -------
    ndarray, shape (..., E, N)

    Examples
    --------
    Example 1 (§4.3.1):

    >>> from fdes_theory.textbook import EXAMPLE1
    >>> event_next_states(EXAMPLE1.state, EXAMPLE1.events).round(6)
    array([[0.63, 0.18, 0.  ],
           [0.  , 0.21, 0.  ],
           [0.  , 0.04, 0.07]])
    """
    state, events, degrees = _check_model(state, events, degrees)
    if degrees is not None:
        events = observable_events(events, degrees)
    return max_product(state[..., None, :], events)


def next_state(state, events, degrees=None):
    """Overall next state ``ṡ = max_e ṡᵉ`` (eq. 4.5).

    Examples
    --------
    >>> from fdes_theory.textbook import EXAMPLE1
    >>> next_state(EXAMPLE1.state, EXAMPLE1.events).round(6)
    array([0.63, 0.21, 0.07])
    """
    return event_next_states(state, events, degrees).max(axis=-2)


def observability(event_states, L):
    """State-based observability ``O`` (eq. 4.9) of the per-event next states.

    ``event_states`` has shape ``(..., E, N)`` and ``L`` ``(..., N, N)``: the
    leading (batch) axes of L broadcast with those of ``event_states`` before
    the event axis, one L for every event of a batch element.

    ``O = 1 − Σ_e ṡᵉ∘L∘ṡᵉᵀ / Σ_e ṡᵉ∘ṡᵉᵀ``. Each term of the numerator is at
    most the matching term of the denominator (entries of L are ≤ 1), so
    O ∈ [0, 1]. When every ṡᵉ is zero both sums vanish; O is then defined as 1
    (no two states are possible together, so nothing is inconsistent).

    Examples
    --------
    >>> s = np.array([[0.5, 0.5]])
    >>> float(observability(s, np.array([[0, 1], [1, 0]])))
    0.0
    >>> float(observability(np.zeros((1, 2)), np.ones((2, 2))))
    1.0
    """
    event_states = fuzzy_array(event_states, "event_states", min_ndim=2)
    L = fuzzy_array(L, "L", min_ndim=2, square=True)
    _same_n(L, event_states.shape[-1], "L")
    _broadcast("L", L.shape[:-2], "event_states", event_states.shape[:-2])
    L = L[..., None, :, :]  # one L for all the events of a batch element
    num = max_product_form(event_states, L, event_states).sum(axis=-1)
    den = max_product_form(event_states, _ones_like(L), event_states).sum(axis=-1)
    return _one_minus_ratio(num, den)


def _one_minus_ratio(num, den):
    if np.ndim(den) == 0:
        return 1 - num / den if den != 0 else 1 + 0 * den
    out = np.ones_like(den)
    nz = den != 0
    out[nz] = 1 - num[nz] / den[nz]
    return out


def _ones_like(m):
    return np.ones_like(m) if m.dtype != object else np.full(m.shape, 1, dtype=object)


def _same_n(m, n, name):
    if m.shape[-1] != n:
        raise FDESValueError(f"{name}: expected a {n}×{n} matrix, got shape {m.shape}")


def controllability(state, next_state, W):
    """State-based controllability ``C = 1 − s ∘ W ∘ ṡᵀ`` (eq. 4.10).

    W marks undesired transitions (1) and desired ones (0); C lies in [0, 1]
    and C = 1 when W = 0.

    Examples
    --------
    Example 3 (§4.3.1), with the next state as printed:

    >>> W = [[0, 0, 1], [0, 0, 0], [1, 0, 0]]
    >>> round(float(controllability([0.4, 0.7, 0.2], [0.504, 0.168, 0.12], W)), 6)
    0.8992
    """
    state = fuzzy_array(state, "state")
    next_state = fuzzy_array(next_state, "next_state")
    W = fuzzy_array(W, "W", min_ndim=2, square=True)
    n = state.shape[-1]
    if next_state.shape[-1] != n:
        raise FDESValueError(f"next_state: expected {n} components like state, "
                             f"got {next_state.shape[-1]}")
    _same_n(W, n, "W")
    batch = _broadcast("next_state", next_state.shape[:-1], "state", state.shape[:-1])
    _broadcast("W", W.shape[:-2], "state and next_state", batch)
    return 1 - max_product_form(state, W, next_state)


@dataclass(frozen=True)
class Step:
    """Everything one transition of a fuzzy automaton produces (§4.3.1)."""

    next_state: np.ndarray
    """ṡ, eq. 4.5 (or its observability-weighted form)."""
    event_next_states: np.ndarray
    """ṡᵉ for each event, shape (..., E, N)."""
    observability: np.ndarray | None
    """O of eq. 4.9, or None when no L was given."""
    controllability: np.ndarray | None
    """C of eq. 4.10, or None when no W was given."""


def step(state, events, degrees=None, *, L=None, W=None) -> Step:
    """One transition with all its measures (eq. 4.4–4.10).

    Examples
    --------
    Examples 1–3 of §4.3.1 in one call:

    >>> from fdes_theory.textbook import EXAMPLE1 as ex
    >>> r = step(ex.state, ex.events, [0.8] * 3, L=ex.L, W=ex.W)
    >>> r.next_state.round(6)
    array([0.504, 0.168, 0.056])
    >>> round(float(r.observability), 4), round(float(r.controllability), 4)
    (0.8873, 0.8992)
    """
    es = event_next_states(state, events, degrees)
    s_next = es.max(axis=-2)
    obs = None if L is None else observability(es, L)
    ctl = None if W is None else controllability(state, s_next, W)
    return Step(s_next, es, obs, ctl)


@dataclass(frozen=True)
class FuzzyAutomaton:
    """A fuzzy automaton G = (S, Σ, ξ, s₀) of Definition 2 with fixed events.

    Parameters
    ----------
    events : array_like, shape (E, N, N)
        The event matrices αᵉ, possibilities already in them.
    initial_state : array_like, shape (N,)
    degrees : array_like, shape (E,), optional
        Degrees of observability d_e (eq. 4.8); ``None`` for fully observable.
    L, W : array_like, shape (N, N), optional
        Inconsistency and undesired-transition matrices (eq. 4.9, 4.10).

    Examples
    --------
    >>> g = FuzzyAutomaton([[[0, 1], [1, 0]]], [1.0, 0.0])
    >>> g.run(3).tolist()
    [[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 1.0]]
    """

    events: np.ndarray
    initial_state: np.ndarray
    degrees: np.ndarray | None = None
    L: np.ndarray | None = None
    W: np.ndarray | None = None

    def __post_init__(self):
        ev = fuzzy_array(self.events, "events", ndim=3, square=True)
        s = fuzzy_array(self.initial_state, "initial_state", ndim=1)
        d = None if self.degrees is None else fuzzy_array(self.degrees, "degrees", ndim=1)
        s, ev, d = _check_model(s, ev, d, "initial_state")
        n = ev.shape[-1]
        for name in ("L", "W"):
            m = getattr(self, name)
            if m is not None:
                m = fuzzy_array(m, name, ndim=2, square=True)
                _same_n(m, n, name)
                object.__setattr__(self, name, m)
        object.__setattr__(self, "events", ev)
        object.__setattr__(self, "initial_state", s)
        object.__setattr__(self, "degrees", d)

    @property
    def n_states(self) -> int:
        return self.events.shape[-1]

    @property
    def n_events(self) -> int:
        return self.events.shape[-3]

    def step(self, state=None) -> Step:
        """One transition from ``state`` (default: the initial state)."""
        state = self.initial_state if state is None else state
        return step(state, self.events, self.degrees, L=self.L, W=self.W)

    def run(self, n_steps: int, state=None) -> np.ndarray:
        """The trajectory s₀, s₁, …, s_n as an array of shape (n_steps + 1, N)."""
        n_steps = count(n_steps, "n_steps")
        s = self.initial_state if state is None else _check_model(state, self.events)[0]
        out = [s]
        for _ in range(n_steps):
            s = next_state(s, self.events, self.degrees)
            out.append(s)
        return np.stack(out)


def normalize(state):
    """Rescale state vectors so the most possible state has possibility 1.

    An all-zero vector stays zero. Exact input stays exact.

    Examples
    --------
    >>> normalize(np.array([0.1, 0.4, 0.2])).tolist()
    [0.25, 1.0, 0.5]
    """
    top = state.max(axis=-1, keepdims=True)
    if state.dtype == object:
        return np.array([[v / t if t != 0 else v for v in row] for row, t in
                         zip(state.reshape(-1, state.shape[-1]), top.reshape(-1))],
                        dtype=object).reshape(state.shape)
    return np.divide(state, top, out=np.zeros_like(state), where=top > 0)


def run(state, events, n_steps: int, degrees=None) -> np.ndarray:
    """Trajectory of repeated steps with fixed events; see :meth:`FuzzyAutomaton.run`."""
    state, events, degrees = _check_model(state, events, degrees)
    return FuzzyAutomaton(events, state, degrees).run(n_steps)
