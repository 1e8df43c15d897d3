"""Many fuzzy automata stepped at once: one array operation per event and state.

A batch is B automata with the same transition structure (many robots, many
trials, many objects), each with its own state and its own event
possibilities. :class:`BatchFDES` steps them all with eq. 4.8 (the
observability-weighted step, the unobservable form of eq. 4.6 included) in a
few dozen numpy calls on contiguous arrays of length B, whatever B is.

It uses one exact shortcut. Where an event matrix is a fixed 0/1 pattern P
times one possibility c (eq. 4.11–4.12, every F_ij of the thesis):

1. the max-min powers of c·P only ever pick c, 1 or 0, so its unobservable
   form (eq. 4.6) is ``I ∪ c·R`` with R = where P's paths lead;
2. the weighted event of eq. 4.8 is ``(d·c)·P ∪ (1 − d)·I ∪ ((1 − d)·c)·R``;
3. multiplying by a number ≥ 0 is monotone (also after rounding), so
   ``max_n s_n · (k·P[n, m]) = k · max_{n: P[n, m]} s_n``: each term needs
   only the largest state component among the sources of m; and for the
   overall next state the identity terms of all events combine into one,
   ``max_e (1 − d_e)·s_m = (max_e (1 − d_e))·s_m``.

Every step is therefore the same float operations as the general formula
(:func:`fdes_theory.automaton.event_next_states` with
:func:`fdes_theory.structure.event_matrices`), reordered where the
reordering is exact: the results are the same numbers, not merely close
ones. ``tests/test_batch.py`` checks this against the general formula.

Examples
--------
>>> from fdes_theory.structure import reach_structure
>>> g = BatchFDES(reach_structure(3))
>>> s = np.array([[0.4, 0.7, 0.2], [0.1, 0.9, 0.1]])          # two automata
>>> c = np.array([[0.9, 0.3, 0.1], [0.2, 0.5, 0.8]])          # their event possibilities
>>> g.next_state(s, c).round(6)                                # Example 1 and another
array([[0.63, 0.21, 0.07],
       [0.18, 0.45, 0.72]])
>>> g.next_state(s, c, 0.8).round(6)                           # Example 2, d_e = 0.8
array([[0.504, 0.168, 0.056],
       [0.144, 0.36 , 0.576]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .algebra import unobservable
from .errors import FDESValueError, fuzzy_array
from .structure import _as_patterns

__all__ = ["BatchFDES"]


def _sources(p: np.ndarray) -> tuple:
    """For each event e and target m, the sources n with ``p[e, n, m]`` (tuples of ints)."""
    e_count, n = p.shape[0], p.shape[-1]
    return tuple(tuple(tuple(int(k) for k in np.flatnonzero(p[e, :, m])) for m in range(n))
                 for e in range(e_count))


@dataclass(frozen=True, eq=False)
class BatchFDES:
    """B automata of one transition structure, stepped together (eq. 4.4–4.8).

    Arrays are ``(B, N)`` for states and ``(B, E)`` for possibilities;
    degrees of observability d_e are ``(E,)`` (shared) or ``(B, E)``, or a
    scalar. The methods take and return float64 arrays; internally they work
    on one contiguous row of length B per state and per event.

    Parameters
    ----------
    structure
        A structure (networkx, see :mod:`fdes_theory.structure`) or E×N×N
        0/1 patterns. Event e of automaton b is ``c[b, e] · P[e]``.
    """

    structure: object

    def __post_init__(self):
        p = _as_patterns(self.structure, "structure")
        object.__setattr__(self, "structure", p)
        object.__setattr__(self, "_p", _sources(p))
        object.__setattr__(self, "_r", _sources(unobservable(p.astype(float)) > 0))

    @property
    def n_states(self) -> int:
        return self.structure.shape[-1]

    @property
    def n_events(self) -> int:
        return self.structure.shape[0]

    # -- checks at the boundary --------------------------------------------------------
    def _inputs(self, states, possibilities, degrees):
        n, e = self.n_states, self.n_events
        s = fuzzy_array(states, "states", ndim=2)
        c = fuzzy_array(possibilities, "possibilities", ndim=2)
        if s.dtype == object or c.dtype == object:
            raise FDESValueError("states, possibilities: expected floats (exact input: use "
                                 "fdes_theory.automaton.step)")
        if s.shape[1] != n:
            raise FDESValueError(f"states: expected shape (B, {n}), got {s.shape}")
        if c.shape != (s.shape[0], e):
            raise FDESValueError(f"possibilities: expected shape ({s.shape[0]}, {e}), "
                                 f"got {c.shape}")
        if degrees is None:
            return s, c, None
        d = fuzzy_array(degrees, "degrees", min_ndim=0)
        if d.dtype == object:
            raise FDESValueError("degrees: expected floats")
        if d.shape not in ((), (e,), (s.shape[0], e)):
            raise FDESValueError(f"degrees: expected a scalar, shape ({e},) or "
                                 f"({s.shape[0]}, {e}), got {d.shape}")
        return s, c, np.broadcast_to(d, c.shape)

    # -- the kernel ---------------------------------------------------------------------
    def _kernel(self, s_rows, c_rows, d_rows, *, per_event: bool):
        """Next states from rows: ``s_rows`` (N, B), ``c_rows`` and ``d_rows`` (E, B).

        Returns the overall next state (N, B) and, with ``per_event``, (E, N, B).
        """
        n, b = s_rows.shape
        zero = np.zeros(b)
        pooled = {}

        def pool(src):  # max_{n in src} s_n: 0 for no source, as a max-product gives
            if src not in pooled:
                if not src:
                    pooled[src] = zero
                elif len(src) == 1:
                    pooled[src] = s_rows[src[0]]
                else:
                    out = np.maximum(s_rows[src[0]], s_rows[src[1]])
                    for k in src[2:]:
                        np.maximum(out, s_rows[k], out=out)
                    pooled[src] = out
            return pooled[src]

        total = np.zeros((n, b))
        events = np.empty((len(self._p), n, b)) if per_event else None
        tmp = np.empty(b)
        for e, (p_e, r_e) in enumerate(zip(self._p, self._r, strict=True)):
            c = c_rows[e]
            if d_rows is None:
                k_obs = c                                  # d = 1: eq. 4.4
            else:
                d = d_rows[e]
                k_obs = d * c                              # d·c on P (eq. 4.8)
                k_self = 1 - d                             # (1 − d)·1 on I
                k_path = k_self * c                        # (1 − d)·c on R
            for m in range(n):
                out = events[e, m] if per_event else tmp
                np.multiply(k_obs, pool(p_e[m]), out=out)
                if d_rows is not None:
                    if per_event:
                        np.maximum(out, np.multiply(k_self, s_rows[m]), out=out)
                    np.maximum(out, np.multiply(k_path, pool(r_e[m])), out=out)
                np.maximum(total[m], out, out=total[m])       # eq. 4.5
        if d_rows is not None and not per_event:
            # the identity part of every event at once: max_e (1 − d_e)·s_m is
            # (max_e (1 − d_e))·s_m, exactly (multiplying by s_m ≥ 0 is monotone)
            k_self = np.subtract(1, d_rows).max(axis=0)
            for m in range(n):
                np.maximum(total[m], np.multiply(k_self, s_rows[m]), out=total[m])
        return total, events

    # -- public steps -------------------------------------------------------------------
    def next_state(self, states, possibilities, degrees=None) -> np.ndarray:
        """ṡ = max_e s ∘ α̃ᵉ (eq. 4.5, 4.8) for every automaton: shape (B, N).

        ``degrees=None`` means every event is observable (d_e = 1, eq. 4.4).
        """
        s, c, d = self._inputs(states, possibilities, degrees)
        rows = (np.ascontiguousarray(s.T), np.ascontiguousarray(c.T),
                None if d is None else np.ascontiguousarray(d.T))
        return self._kernel(*rows, per_event=False)[0].T.copy()

    def event_next_states(self, states, possibilities, degrees=None) -> np.ndarray:
        """ṡᵉ = s ∘ α̃ᵉ (eq. 4.4 or 4.8) for every automaton and event: shape (B, E, N)."""
        s, c, d = self._inputs(states, possibilities, degrees)
        rows = (np.ascontiguousarray(s.T), np.ascontiguousarray(c.T),
                None if d is None else np.ascontiguousarray(d.T))
        return self._kernel(*rows, per_event=True)[1].transpose(2, 0, 1).copy()

    def run(self, states, possibilities, degrees=None, *, normalize: bool = False):
        """Step every automaton through T cycles; ``possibilities`` has shape (T, B, E).

        Returns the states after each cycle, shape (T, B, N). ``normalize``
        rescales each state to a largest component of 1 after every cycle
        (zero stays zero), as :class:`~fdes_theory.behavior.Modulator` does.
        """
        c_all = fuzzy_array(possibilities, "possibilities", ndim=3)
        s, _, d = self._inputs(states, c_all[0], degrees)
        if c_all.dtype == object:
            raise FDESValueError("possibilities: expected floats")
        rows = np.ascontiguousarray(s.T)
        c_rows = np.ascontiguousarray(c_all.transpose(0, 2, 1))
        d_rows = None if d is None else np.ascontiguousarray(d.T)
        out = np.empty((len(c_all), *rows.shape))
        for t in range(len(c_all)):
            rows = self._kernel(rows, c_rows[t], d_rows, per_event=False)[0]
            if normalize:
                top = rows.max(axis=0)
                rows = np.divide(rows, top, out=np.zeros_like(rows), where=top > 0)
            out[t] = rows
        return out.transpose(0, 2, 1).copy()
