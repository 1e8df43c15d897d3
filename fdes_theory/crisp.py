"""The crisp skeleton of an FDES (Remark 1) and a cross-check against libFAUDES.

Forget the grades of an FDES and keep only *whether* a transition is possible:
event e leads from state n to state m when its (observability-weighted, eq.
4.8) matrix has a non-zero entry there; the initial states are the support of
the state vector. What remains is a nondeterministic finite automaton, the
plain DES that Remark 1 reduces the coordinator to. Because a product of
positive possibilities is positive, the skeleton tells exactly which states an
FDES can put possibility on after any sequence of events (tested).

This module computes the skeleton's reachable and co-reachable states and its
language up to a length with networkx and plain Python, and exports it to a
libFAUDES generator (the optional PyPI package ``faudes``; ``pip install
fdes_theory[faudes]``) so that an established DES library can check the same
numbers, and the supervisory-control reading of the Arbiter (which events it
may withhold: controllable; which it cannot: uncontrollable) can be checked
with libFAUDES's controllability test and supremal controllable sublanguage.

Event and state names in libFAUDES are 1-based as in the thesis: ``s1 … sN``,
``a1 … aE``. Everything else here is 0-based.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import networkx as nx
import numpy as np

from .automaton import FuzzyAutomaton, _check_model, observable_events
from .errors import FDESTypeError, FDESValueError, count, is_integer
from .structure import _as_patterns, from_edges

__all__ = [
    "Skeleton",
    "arbiter_plant",
    "coreachable",
    "faudes_available",
    "faudes_bounded_language",
    "faudes_coreachable",
    "faudes_is_controllable",
    "faudes_reachable",
    "faudes_supcon",
    "from_faudes",
    "is_controllable",
    "language",
    "post",
    "reachable",
    "skeleton",
    "to_faudes",
]


@dataclass(frozen=True)
class Skeleton:
    """A crisp (nondeterministic) automaton: states 0…N−1, events 0…E−1."""

    n_states: int
    n_events: int
    transitions: frozenset
    """(from_state, event, to_state) triples."""
    initial: frozenset
    marked: frozenset
    observable: tuple
    """Per event: True when d_e = 1 (or no degrees were given)."""

    @property
    def graph(self) -> nx.MultiDiGraph:
        """The skeleton as a structure (see :mod:`fdes_theory.structure`)."""
        return from_edges(self.n_states, [(a, b, e) for a, e, b in sorted(self.transitions)],
                          n_events=self.n_events)

    @property
    def deterministic(self) -> bool:
        """At most one initial state and one successor per (state, event)."""
        keys = [(a, e) for a, e, _ in self.transitions]
        return len(self.initial) <= 1 and len(keys) == len(set(keys))

    def successors(self, states, event) -> frozenset:
        """The states ``event`` leads to from any of ``states``."""
        states = set(states)
        return frozenset(b for a, e, b in self.transitions if e == event and a in states)


def _states(value, name, n):
    if not isinstance(value, Iterable) or isinstance(value, str | bytes):
        raise FDESTypeError(f"{name}: expected an iterable of states, got {type(value).__name__}")
    out = []
    for v in value:
        if not is_integer(v) or not 0 <= v < n:
            raise FDESValueError(f"{name}: expected states in 0…{n - 1}, got {v!r}")
        out.append(int(v))
    return frozenset(out)


def skeleton(events, initial_state, degrees=None, *, marked=None) -> Skeleton:
    """The crisp skeleton of an FDES (Remark 1): transitions where the possibility is > 0.

    Parameters
    ----------
    events : array_like, shape (E, N, N)
    initial_state : array_like, shape (N,)
        Its support (non-zero components) gives the initial states.
    degrees : array_like, shape (E,), optional
        With degrees of observability the transitions are those of eq. 4.8's
        weighted events; an event with d_e < 1 is unobservable in the skeleton.
    marked : iterable of int, optional
        Marked (goal) states for co-reachability; default every state.

    Examples
    --------
    Example 1 (Fig. 4.2): the reach structure, every state possible.

    >>> from fdes_theory.textbook import EXAMPLE1 as ex
    >>> sk = skeleton(ex.events, ex.state)
    >>> sorted(sk.initial), len(sk.transitions), sk.deterministic
    ([0, 1, 2], 9, False)
    """
    state, events, degrees = _check_model(initial_state, events, degrees, "initial_state")
    if state.ndim != 1 or events.ndim != 3:
        raise FDESValueError(f"initial_state, events: expected one state (N,) and one stack "
                             f"(E, N, N), got shapes {state.shape} and {events.shape}")
    weighted = events if degrees is None else observable_events(events, degrees)
    e, a, b = np.nonzero(weighted != 0)
    n = events.shape[-1]
    observable = (tuple(True for _ in range(events.shape[0])) if degrees is None
                  else tuple(bool(d == 1) for d in degrees))
    return Skeleton(n, events.shape[0],
                    frozenset(zip(a.tolist(), e.tolist(), b.tolist(), strict=True)),
                    frozenset(np.nonzero(state != 0)[0].tolist()),
                    frozenset(range(n)) if marked is None else _states(marked, "marked", n),
                    observable)


def skeleton_of(g: FuzzyAutomaton, *, marked=None) -> Skeleton:
    """:func:`skeleton` of a :class:`~fdes_theory.automaton.FuzzyAutomaton`."""
    if not isinstance(g, FuzzyAutomaton):
        raise FDESTypeError(f"g: expected a FuzzyAutomaton, got {type(g).__name__}")
    return skeleton(g.events, g.initial_state, g.degrees, marked=marked)


def _check(sk):
    if not isinstance(sk, Skeleton):
        raise FDESTypeError(f"sk: expected a Skeleton (from skeleton()), got {type(sk).__name__}")


def _digraph(sk) -> nx.DiGraph:
    g = nx.DiGraph()
    g.add_nodes_from(range(sk.n_states))
    g.add_edges_from((a, b) for a, _, b in sk.transitions)
    return g


def post(sk: Skeleton, states) -> frozenset:
    """The states some event leads to from ``states`` (one crisp step, any event)."""
    _check(sk)
    states = _states(states, "states", sk.n_states)
    return frozenset(b for a, _, b in sk.transitions if a in states)


def reachable(sk: Skeleton) -> frozenset:
    """States reachable from an initial state (networkx descendants).

    Examples
    --------
    >>> from fdes_theory.structure import event_matrices, reach_structure
    >>> sk = skeleton(event_matrices(reach_structure(4), [1, 0, 0, 0]), [0, 0, 0, 1])
    >>> sorted(reachable(sk))
    [0, 1, 2, 3]
    """
    _check(sk)
    g = _digraph(sk)
    return frozenset().union(*({i} | nx.descendants(g, i) for i in sk.initial))


def coreachable(sk: Skeleton) -> frozenset:
    """States from which a marked state is reachable (networkx ancestors)."""
    _check(sk)
    g = _digraph(sk)
    return frozenset().union(*({m} | nx.ancestors(g, m) for m in sk.marked))


def language(sk: Skeleton, max_length: int, *, marked: bool = False) -> frozenset:
    """The words of length ≤ ``max_length`` the skeleton generates (or marks).

    A word is a tuple of 0-based events; it is generated when some path of the
    (nondeterministic) skeleton spells it from an initial state, and marked
    when such a path ends in a marked state. No initial state: no word, not
    even the empty one.

    Examples
    --------
    >>> from fdes_theory.structure import event_matrices, reach_structure
    >>> sk = skeleton(event_matrices(reach_structure(2), [1, 0]), [0, 1])
    >>> sorted(language(sk, 2))
    [(), (0,), (0, 0)]
    """
    _check(sk)
    k = count(max_length, "max_length")
    out = set()
    frontier = [((), sk.initial)] if sk.initial else []
    for depth in range(k + 1):
        nxt = []
        for word, states in frontier:
            if not marked or states & sk.marked:
                out.add(word)
            if depth == k:
                continue
            for e in range(sk.n_events):
                succ = sk.successors(states, e)
                if succ:
                    nxt.append((word + (e,), succ))
        frontier = nxt
    return frozenset(out)


def is_controllable(plant: Skeleton, spec: Skeleton, controllable) -> bool:
    """Whether the language of ``spec`` is controllable for ``plant`` (Ramadge–Wonham).

    Both must be deterministic over the same events. The closed language K of
    ``spec`` is controllable when no uncontrollable event the plant allows
    after a word of K leads out of K: checked on the reachable pairs of the
    product of the two automata (networkx-free breadth-first search).
    """
    _check(plant)
    _check(spec)
    for name, g in (("plant", plant), ("spec", spec)):
        if not g.deterministic:
            raise FDESValueError(f"{name}: expected a deterministic skeleton")
    if plant.n_events != spec.n_events:
        raise FDESValueError(f"spec: expected {plant.n_events} events like the plant, "
                             f"got {spec.n_events}")
    cont = _events(controllable, "controllable", plant.n_events)
    p_next = {(a, e): b for a, e, b in plant.transitions}
    h_next = {(a, e): b for a, e, b in spec.transitions}
    if not (plant.initial and spec.initial):
        return True  # an empty K is controllable
    start = (next(iter(plant.initial)), next(iter(spec.initial)))
    seen, todo = {start}, [start]
    while todo:
        p, h = todo.pop()
        for e in range(plant.n_events):
            if (p, e) not in p_next:
                continue
            if (h, e) not in h_next:
                if e not in cont:
                    return False
                continue
            pair = (p_next[p, e], h_next[h, e])
            if pair not in seen:
                seen.add(pair)
                todo.append(pair)
    return True


def _events(value, name, n):
    if not isinstance(value, Iterable) or isinstance(value, str | bytes):
        raise FDESTypeError(f"{name}: expected an iterable of events, got {type(value).__name__}")
    out = set()
    for v in value:
        if not is_integer(v) or not 0 <= v < n:
            raise FDESValueError(f"{name}: expected events in 0…{n - 1}, got {v!r}")
        out.add(int(v))
    return frozenset(out)


def arbiter_plant(structure, initial: int, *, allowed=None) -> Skeleton:
    """F_i's structure as a crisp plant from state ``initial``, optionally only ``allowed`` moves.

    ``allowed(n, e, m)`` keeps a transition (a specification is a plant with
    fewer transitions); under the DES coordinator one event fires per cycle,
    so a structure of the reach rule gives a deterministic plant.

    Examples
    --------
    >>> from fdes_theory.structure import reach_structure
    >>> p = arbiter_plant(reach_structure(3), 1)
    >>> p.deterministic, sorted(reachable(p))
    (True, [0, 1, 2])
    """
    p = _as_patterns(structure, "structure")
    n = p.shape[-1]
    if not is_integer(initial) or not 0 <= initial < n:
        raise FDESValueError(f"initial: expected a state in 0…{n - 1}, got {initial!r}")
    e, a, b = np.nonzero(p)
    trans = [(x, y, z) for x, y, z in zip(a.tolist(), e.tolist(), b.tolist(), strict=True)
             if allowed is None or allowed(x, y, z)]
    return Skeleton(n, p.shape[0], frozenset(trans), frozenset({int(initial)}),
                    frozenset(range(n)), tuple(True for _ in range(p.shape[0])))


# --- libFAUDES --------------------------------------------------------------------------


def faudes_available() -> bool:
    """Whether the optional ``faudes`` package imports."""
    try:
        import faudes  # noqa: F401
    except ImportError:
        return False
    return True


def _faudes():
    try:
        import faudes
    except ImportError:
        raise FDESValueError("faudes: the optional package is not installed "
                             "(pip install faudes)") from None
    faudes.Verbosity(0)
    return faudes


def to_faudes(sk: Skeleton, *, controllable=None):
    """The skeleton as a libFAUDES ``System`` (a generator with event attributes).

    States are named ``s1 … sN`` and events ``a1 … aE``; ``controllable``
    (0-based events, default none) marks the events a supervisor may disable,
    and events with d_e < 1 are unobservable.
    """
    _check(sk)
    f = _faudes()
    cont = frozenset() if controllable is None else _events(controllable, "controllable",
                                                            sk.n_events)
    g = f.System()
    for k in range(sk.n_states):
        g.InsState(f"s{k + 1}")
    for e in range(sk.n_events):
        name = f"a{e + 1}"
        if e in cont:
            g.InsControllableEvent(name)
        else:
            g.InsUncontrollableEvent(name)
        if not sk.observable[e]:
            g.ClrObservable(name)
    for a, e, b in sorted(sk.transitions):
        g.SetTransition(f"s{a + 1}", f"a{e + 1}", f"s{b + 1}")
    for k in sorted(sk.initial):
        g.SetInitState(f"s{k + 1}")
    for k in sorted(sk.marked):
        g.SetMarkedState(f"s{k + 1}")
    return g


def _index(name, prefix):
    if not name.startswith(prefix) or not name[len(prefix):].isdigit():
        raise FDESValueError(f"gen: expected names {prefix}1, {prefix}2, …, got {name!r}")
    return int(name[len(prefix):]) - 1


def from_faudes(gen, n_states: int, n_events: int) -> Skeleton:
    """A libFAUDES generator with names ``s1 …``, ``a1 …`` back as a :class:`Skeleton`."""
    gen = _faudes().Generator(gen)  # a plain copy: a System's transition set does not iterate
    trans = frozenset((_index(gen.StateName(t.X1), "s"), _index(gen.EventName(t.Ev), "a"),
                       _index(gen.StateName(t.X2), "s")) for t in gen.TransRel())
    return Skeleton(n_states, n_events, trans,
                    frozenset(_index(gen.StateName(x), "s") for x in gen.InitStates()),
                    frozenset(_index(gen.StateName(x), "s") for x in gen.MarkedStates()),
                    tuple(True for _ in range(n_events)))


def faudes_reachable(sk: Skeleton) -> frozenset:
    """:func:`reachable`, computed by libFAUDES (``AccessibleSet``)."""
    g = to_faudes(sk)
    return frozenset(_index(g.StateName(x), "s") for x in g.AccessibleSet())


def faudes_coreachable(sk: Skeleton) -> frozenset:
    """:func:`coreachable`, computed by libFAUDES (``CoaccessibleSet``)."""
    g = to_faudes(sk)
    return frozenset(_index(g.StateName(x), "s") for x in g.CoaccessibleSet())


def _bounded(f, n_events, k):
    """A libFAUDES generator of every word of length ≤ k (a chain, all states marked)."""
    c = f.Generator()
    for e in range(n_events):
        c.InsEvent(f"a{e + 1}")
    for d in range(k + 1):
        c.InsState(f"d{d}")
        c.SetMarkedState(f"d{d}")
    c.SetInitState("d0")
    for d in range(k):
        for e in range(n_events):
            c.SetTransition(f"d{d}", f"a{e + 1}", f"d{d + 1}")
    return c


def faudes_bounded_language(sk: Skeleton, max_length: int, *, marked: bool = False) -> frozenset:
    """:func:`language`, computed by libFAUDES.

    libFAUDES makes the skeleton deterministic (subset construction), intersects
    its language with that of a chain accepting every word of length ≤
    ``max_length``, and the words are read off the (acyclic) result.
    """
    _check(sk)
    k = count(max_length, "max_length")
    f = _faudes()
    if not sk.initial:
        return frozenset()
    g = to_faudes(sk if marked else Skeleton(sk.n_states, sk.n_events, sk.transitions,
                                              sk.initial, frozenset(range(sk.n_states)),
                                              sk.observable))
    det = f.Generator()
    f.Deterministic(g, det)
    both = f.Generator()
    f.LanguageIntersection(det, _bounded(f, sk.n_events, k), both)
    nxt = {}
    for t in both.TransRel():
        nxt.setdefault(t.X1, []).append((_index(both.EventName(t.Ev), "a"), t.X2))
    marks = {x for x in both.MarkedStates()}
    out, todo = set(), [((), x) for x in both.InitStates()]
    while todo:
        word, x = todo.pop()
        if x in marks:
            out.add(word)
        todo += [(word + (e,), y) for e, y in nxt.get(x, ())]
    return frozenset(out)


def faudes_is_controllable(plant: Skeleton, spec: Skeleton, controllable) -> bool:
    """:func:`is_controllable`, computed by libFAUDES (``IsControllable``)."""
    f = _faudes()
    g, h = to_faudes(plant, controllable=controllable), to_faudes(spec)
    return bool(f.IsControllable(g, h))


def faudes_supcon(plant: Skeleton, spec: Skeleton, controllable) -> Skeleton:
    """The supremal controllable sublanguage of ``spec`` for ``plant`` (libFAUDES ``SupCon``),
    as a skeleton on the *product* states (renamed s1 …)."""
    f = _faudes()
    g, h = to_faudes(plant, controllable=controllable), to_faudes(spec)
    sup = f.Generator()
    f.SupCon(g, h, sup)
    names = {x: f"s{k + 1}" for k, x in enumerate(sup.States())}
    ren = f.Generator()
    for e in range(plant.n_events):
        ren.InsEvent(f"a{e + 1}")
    for x in sup.States():
        ren.InsState(names[x])
    for t in sup.TransRel():
        ren.SetTransition(names[t.X1], sup.EventName(t.Ev), names[t.X2])
    for x in sup.InitStates():
        ren.SetInitState(names[x])
    for x in sup.MarkedStates():
        ren.SetMarkedState(names[x])
    return from_faudes(ren, len(names), plant.n_events)
