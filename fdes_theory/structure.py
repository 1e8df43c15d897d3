"""Transition structures: which transitions each event can cause.

A structure is a :class:`networkx.MultiDiGraph` on the states ``0 … N−1`` with
one edge ``n → m`` per event that allows that transition; the edge's ``event``
attribute is the 0-based event index and the graph's ``n_events`` attribute the
number of events E. Its dense form is the boolean *pattern* array ``P`` of
shape (E, N, N); an event matrix is a pattern times a possibility (eq. 4.11,
4.12).

Most structures of the thesis come from one rule (Fig. 5.3, 5.18, 6.2, 7.5):
from state k, event e leads to ``clamp(e, k − down, k + up)``, so each event
pulls the activity towards its own level by at most ``down`` levels down or
``up`` levels up per step.
"""

from __future__ import annotations

from collections.abc import Iterable

import networkx as nx
import numpy as np

from .errors import FDESTypeError, FDESValueError, count, fuzzy_array, is_integer, is_sequence

__all__ = [
    "event_matrices",
    "from_edges",
    "from_patterns",
    "inconsistency_matrix",
    "patterns",
    "reach_structure",
    "response_delays",
    "satisfies_assumption4",
    "undesired_transitions",
]


def from_edges(n_states: int, edges: Iterable[tuple[int, int, int]], *,
               n_events: int | None = None) -> nx.MultiDiGraph:
    """A structure from explicit ``(from_state, to_state, event)`` triples (0-based).

    Examples
    --------
    >>> g = from_edges(2, [(0, 1, 0), (1, 1, 0), (1, 0, 1)])
    >>> g.graph["n_events"], sorted(g.edges(data="event"))
    (2, [(0, 1, 0), (1, 0, 1), (1, 1, 0)])
    """
    n = count(n_states, "n_states", least=1)
    if not isinstance(edges, Iterable) or isinstance(edges, str | bytes | dict):
        raise FDESTypeError(f"edges: expected an iterable of (from_state, to_state, event) "
                            f"triples, got {type(edges).__name__}")
    edges = list(edges)
    for k, edge in enumerate(edges):
        if not (isinstance(edge, tuple | list | np.ndarray) and len(edge) == 3
                and all(is_integer(v) for v in edge)):
            raise FDESTypeError(f"edges[{k}]: expected (from_state, to_state, event) integers, "
                                f"got {edge!r}")
        if not (0 <= edge[0] < n and 0 <= edge[1] < n) or edge[2] < 0:
            raise FDESValueError(f"edges[{k}]: states must lie in 0…{n - 1} and events be ≥ 0, "
                                 f"got {edge!r}")
    used = 1 + max((int(e) for _, _, e in edges), default=-1)
    n_events = used if n_events is None else count(n_events, "n_events", least=1)
    if n_events < used or n_events < 1:
        raise FDESValueError(f"n_events: expected at least {max(used, 1)}, got {n_events}")
    g = nx.MultiDiGraph(n_events=n_events)
    g.add_nodes_from(range(n))
    for a, b, e in edges:
        if not g.has_edge(a, b, key=int(e)):
            g.add_edge(int(a), int(b), key=int(e), event=int(e))
    return g


def reach_structure(n_states: int, *, down: int = 1, up: int = 1,
                    n_events: int | None = None) -> nx.MultiDiGraph:
    """The reach rule: from state k, event e leads to ``clamp(e, k − down, k + up)``.

    ``down=1, up=1`` with N = 3 is Fig. 5.3 (and Example 1's structure);
    ``up=n_states`` lets an event raise the activity at once (Fig. 7.5, F_i1).
    By default there is one event per state, E = N.

    Examples
    --------
    >>> patterns(reach_structure(3)).astype(int)[0]
    array([[1, 0, 0],
           [1, 0, 0],
           [0, 1, 0]])
    """
    n = count(n_states, "n_states", least=1)
    down, up = count(down, "down"), count(up, "up")
    n_events = n if n_events is None else count(n_events, "n_events", least=1)
    if n_events > n:
        raise FDESValueError(f"n_events: the reach rule has at most one event per state "
                             f"({n}), got {n_events}")
    edges = [(k, min(max(e, k - down), k + up), e) for e in range(n_events) for k in range(n)]
    return from_edges(n, edges, n_events=n_events)


def patterns(g: nx.MultiDiGraph) -> np.ndarray:
    """The boolean pattern array ``P[e, n, m]`` of a structure.

    Examples
    --------
    >>> patterns(from_edges(2, [(0, 1, 0)])).tolist()
    [[[False, True], [False, False]]]
    """
    return _graph_patterns(g, "g")


def _graph_patterns(g, name):
    if not isinstance(g, nx.MultiDiGraph) or "n_events" not in g.graph:
        raise FDESTypeError(f"{name}: expected a structure (a MultiDiGraph from from_edges, "
                            "reach_structure or from_patterns)")
    n_events, n = g.graph["n_events"], g.number_of_nodes()
    if not is_integer(n_events) or n_events < 1:
        raise FDESValueError(f"{name}: expected the graph attribute n_events to be a whole "
                             f"number ≥ 1, got {n_events!r}")
    if not all(is_integer(v) and 0 <= v < n for v in g.nodes):
        raise FDESValueError(f"{name}: expected the states 0…{n - 1} as nodes, "
                             f"got {list(g.nodes)}")
    p = np.zeros((n_events, n, n), dtype=bool)
    for a, b, e in g.edges(data="event"):
        if not (is_integer(e) and 0 <= e < n_events):
            raise FDESValueError(f"{name}: expected an event in 0…{n_events - 1} on every edge, "
                                 f"got event={e!r} on the edge {a} → {b}")
        p[e, a, b] = True
    return p


def _as_patterns(structure, name: str) -> np.ndarray:
    """Boolean E×N×N patterns from a structure, a boolean array or an array of 0/1 numbers.

    The shared check of every argument that takes patterns; ``name`` is the
    argument's name for messages.
    """
    if isinstance(structure, nx.Graph):
        return _graph_patterns(structure, name)
    if not (isinstance(structure, np.ndarray) and structure.dtype == bool):
        return fuzzy_array(structure, name, ndim=3, square=True) != 0
    p = structure
    if p.ndim != 3 or p.shape[1] != p.shape[2] or 0 in p.shape:
        raise FDESValueError(f"{name}: expected E×N×N patterns with E, N ≥ 1, "
                             f"got shape {p.shape}")
    return p


def from_patterns(p) -> nx.MultiDiGraph:
    """The structure whose event ``e`` allows ``n → m`` wherever ``p[e, n, m]`` is non-zero.

    Examples
    --------
    >>> g = reach_structure(4, up=2)
    >>> bool((patterns(from_patterns(patterns(g))) == patterns(g)).all())
    True
    """
    p = _as_patterns(p, "p")
    e, a, b = np.nonzero(p)
    return from_edges(p.shape[-1], zip(a.tolist(), b.tolist(), e.tolist(), strict=True),
                      n_events=p.shape[0])


def event_matrices(g_or_patterns, possibilities):
    """Event matrices from a structure and one possibility per event (eq. 4.11, 4.12).

    ``possibilities`` has shape (..., E); the result (..., E, N, N) holds the
    possibility of event e wherever its pattern allows a transition and 0
    elsewhere. Exact possibilities give exact matrices.

    Examples
    --------
    >>> event_matrices(reach_structure(3), [0.9, 0.3, 0.1])[1]
    array([[0. , 0.3, 0. ],
           [0. , 0.3, 0. ],
           [0. , 0.3, 0. ]])
    """
    p = (_as_patterns(g_or_patterns, "g_or_patterns") if isinstance(g_or_patterns, np.ndarray)
         else patterns(g_or_patterns))
    poss = fuzzy_array(possibilities, "possibilities")
    if poss.shape[-1] != p.shape[0]:
        raise FDESValueError(f"possibilities: expected one per event ({p.shape[0]}), "
                             f"got {poss.shape[-1]}")
    zero = 0 if poss.dtype != object else poss.flat[0] * 0
    return np.where(p, poss[..., :, None, None], zero)


def undesired_transitions(g: nx.MultiDiGraph) -> np.ndarray:
    """W from a structure (§4.5.4): 1 where no event leads directly from n to m.

    Examples
    --------
    Example 8: the structure of Fig. 4.7(a) forbids 1 ↔ 3.

    >>> undesired_transitions(reach_structure(3)).astype(int)
    array([[0, 0, 1],
           [0, 0, 0],
           [1, 0, 0]])
    """
    return (~patterns(g).any(axis=0)).astype(float)


def inconsistency_matrix(overlaps) -> np.ndarray:
    """L from the overlaps of adjacent membership functions (eq. 4.18, 4.19).

    ``overlaps[k]`` is λ between states k and k + 1 (N − 1 values). For states
    further apart, λ is the product of the adjacent overlaps between them
    (eq. 4.19), and ``l[n, m] = |n − m| / (N − 1) · (1 − λ[n, m])``.

    Examples
    --------
    Example 8 (§4.5.4), λ₂₁ = λ₃₂ = 0.5:

    >>> inconsistency_matrix([0.5, 0.5])
    array([[0.  , 0.25, 0.75],
           [0.25, 0.  , 0.25],
           [0.75, 0.25, 0.  ]])
    """
    if is_sequence(overlaps) and len(overlaps) == 0 and np.ndim(overlaps) == 1:
        return np.zeros((1, 1))  # a single state is consistent with itself
    lam = fuzzy_array(overlaps, "overlaps", ndim=1)
    n = lam.shape[0] + 1
    L = np.zeros((n, n), dtype=lam.dtype)
    for a in range(n):
        for b in range(a + 1, n):
            L[a, b] = L[b, a] = (b - a) * (1 - np.prod(lam[a:b])) / (n - 1)
    return L


def satisfies_assumption4(g: nx.MultiDiGraph) -> bool:
    """Assumption 4 (§4.4): N repetitions of event e end in state e from any state.

    Checked on the crisp structure: after N steps under event e alone, the
    states reachable from every starting state are exactly ``{e}``.

    Examples
    --------
    >>> satisfies_assumption4(reach_structure(5, up=2))
    True
    >>> satisfies_assumption4(from_edges(2, [(0, 0, 0), (1, 1, 0), (0, 1, 1), (1, 1, 1)]))
    False
    """
    p = patterns(g)
    n = p.shape[-1]
    for e in range(p.shape[0]):
        reach = np.eye(n, dtype=bool)
        for _ in range(n):
            reach = (reach[:, :, None] & p[e][None, :, :]).any(axis=1)
        expected = np.zeros((n, n), dtype=bool)
        if e < n:
            expected[:, e] = True
        if not (reach == expected).all():
            return False
    return True


def response_delays(g: nx.MultiDiGraph) -> tuple[int, int]:
    """Decision cycles to activate (state 1 → N) and deactivate (N → 1) a behaviour (§5.9).

    Counted on the crisp structure with the driving event alone (event N to
    activate, event 1 to deactivate): the length of the shortest path of that
    event's edges. Fig. 5.18(a) (successive states only) is the slowest,
    N − 1 cycles each way; Fig. 5.18(b) activates in one cycle and deactivates
    in N − 1. Raises when the target cannot be reached.

    Examples
    --------
    >>> response_delays(reach_structure(5)), response_delays(reach_structure(5, up=5))
    ((4, 4), (1, 4))
    """
    p = patterns(g)
    n = p.shape[-1]
    if p.shape[0] < n:
        raise FDESValueError(f"g: expected one event per state (E = N = {n}), got E = {p.shape[0]}")
    out = []
    for event, start, target in ((n - 1, 0, n - 1), (0, n - 1, 0)):
        h = nx.DiGraph([(a, b) for a, b, e in g.edges(data="event") if e == event])
        try:
            out.append(nx.shortest_path_length(h, start, target) if n > 1 else 0)
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            raise FDESValueError(f"g: event {event} never leads from state {start} to "
                                 f"{target}") from None
    return tuple(out)
