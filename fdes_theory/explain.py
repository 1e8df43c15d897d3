"""Explanations: which term of the max-product produced each number (eq. 4.4–4.8, §4.4).

Every component of a next state is a maximum of products (eq. 4.4, 4.5):
``ṡ[m] = max_{e, n} s[n] · α^e[n, m]``, with α^e replaced by its
observability-weighted form ``d_e·α^e ∪ d_e^c·ά^e`` under eq. 4.8. The
maximising term (current state n, event e) *is* the reason the component has
its value, and it reproduces the component exactly: the product is the very
number the maximum selects, in floats as in exact arithmetic.

:func:`explain_next_state` returns those terms for one step of a fuzzy
automaton. :func:`explain_decision` follows one decision cycle of the
behaviour modulator (§4.4, Fig. 4.4) through its chain: sensor reading z_ij →
membership function f_ij^e → event possibility of F_ij → output ṡ_ij → event
possibility γ_i^e of F_i (eq. 4.13) → prediction ṡ_i → the Arbiter's Steps 1–4
→ executed state ṡ̃_i → β_i (eq. 4.16).

Conventions: indices are 0-based (the thesis's state 1 is index 0); a tie
between terms is broken towards the first maximiser in (event, from_state)
order, i.e. the lowest event, then the lowest current state; under eq. 4.8 a
term whose observable part d_e·α^e equals its unobservable part d_e^c·ά^e is
labelled ``"observable"`` (the event seen happening explains it as well as an
undetected chain, and is the simpler account); a zero component has no
explanation (None): every term is 0 there.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx
import numpy as np

from .algebra import unobservable
from .automaton import _check_model
from .behavior import (
    Decision,
    _behavior_events,
    _rescale_outputs,
    combine_outputs,
    deactivating_events,
    decide,
    defuzzify,
)
from .errors import FDESValueError
from .membership import _memberships
from .membership import crisp as crisp_possibilities
from .structure import event_matrices

__all__ = [
    "BehaviorExplanation",
    "DecisionExplanation",
    "SensorExplanation",
    "Term",
    "draw_explanation",
    "explain_decision",
    "explain_next_state",
]


@dataclass(frozen=True)
class Term:
    """The maximising term ``s[from_state] · α^event[from_state, to_state]`` of one component."""

    from_state: int
    event: int
    value: object
    """The product, equal to the component it explains."""
    state_value: object
    """s[from_state], the current membership the term starts from."""
    possibility: object
    """The (observability-weighted) transition possibility α^event[from_state, to_state]."""
    part: str
    """``"event"`` (no degrees of observability given: eq. 4.4), ``"observable"``
    (d_e·α^e of eq. 4.8) or ``"unobservable"`` (d_e^c·ά^e of eq. 4.8). When the
    two parts give the same possibility, ``"observable"``."""
    path: tuple | None = None
    """For an unobservable term, the states of a chain of undetected occurrences of
    the event that realises ά^e[from_state, to_state] (eq. 4.6–4.7: its weakest link
    is that entry; ``(n,)`` for the identity part); None otherwise."""

    def as_dict(self, *, exact: bool = False) -> dict:
        """``{"from_state", "event", "value"}``, the ``step --explain`` entry."""
        return {"from_state": self.from_state, "event": self.event,
                "value": str(self.value) if exact else float(self.value)}


def _argmax(values):
    """Index of the first largest entry of a flat list (works for sympy numbers too)."""
    return max(range(len(values)), key=values.__getitem__)


def _level(values, modulator) -> int:
    """Step 1's state of a prediction: its first largest entry, or its last under
    ``step1_ties="higher"``."""
    if modulator.step1_ties == "higher":
        return len(values) - 1 - _argmax(values[::-1])
    return _argmax(values)


def explain_next_state(state, events, degrees=None) -> tuple:
    """For each component of the next state (eq. 4.5 or 4.8), its maximising term.

    Parameters
    ----------
    state : array_like, shape (N,)
    events : array_like, shape (E, N, N)
    degrees : array_like, shape (E,), optional
        Degrees of observability d_e; the terms then run through the
        observable or the unobservable part of eq. 4.8.

    Returns
    -------
    tuple of Term or None, length N
        ``None`` where the component is 0 (no term is positive there). Ties: the
        lowest event, then the lowest current state; a term whose observable and
        unobservable parts are equal is ``"observable"``.

    Examples
    --------
    Example 1 (§4.3.1): ṡ = [0.63, 0.21, 0.07]; 0.63 comes from state 2 (index
    1, membership 0.7) under α¹ (possibility 0.9).

    >>> from fdes_theory.textbook import EXAMPLE1 as ex
    >>> [(t.from_state, t.event, round(float(t.value), 6)) for t in
    ...  explain_next_state(ex.state, ex.events)]
    [(1, 0, 0.63), (1, 1, 0.21), (1, 2, 0.07)]
    >>> explain_next_state(ex.state, ex.events, ex.degrees)[2].part
    'observable'

    With d = 1/2 on a self-loop of possibility 1, seeing the event (d·α = 1/2)
    and missing it (d^c·ά = 1/2, the identity part) tie: the term is observable.

    >>> explain_next_state([1.0, 0.0], [[[1.0, 0.0], [0.0, 0.0]]], [0.5])[0].part
    'observable'
    """
    state, events, degrees = _check_model(state, events, degrees)
    if state.ndim != 1 or events.ndim != 3:
        raise FDESValueError(f"state, events: expected one state (N,) and one stack of events "
                             f"(E, N, N), got shapes {state.shape} and {events.shape}")
    if degrees is None:
        matrices, parts = events, None
    else:
        d = degrees[:, None, None]
        closure = unobservable(events)
        seen, unseen = d * events, (1 - d) * closure
        matrices = np.maximum(seen, unseen)   # eq. 4.8, as observable_events() computes it
        parts = seen >= unseen
    n = events.shape[-1]
    products = state[None, :, None] * matrices                         # (E, N, N)
    out = []
    for m in range(n):
        column = products[:, :, m].ravel().tolist()
        k = _argmax(column)
        if not column[k] > 0:
            out.append(None)
            continue
        e, frm = divmod(k, n)
        part = "event" if parts is None else ("observable" if parts[e, frm, m] else
                                              "unobservable")
        path = (None if part != "unobservable"
                else _widest_path(events[e], int(frm), m, closure[e, frm, m]))
        out.append(Term(int(frm), int(e), column[k], state[frm], matrices[e, frm, m], part,
                        path))
    return tuple(out)


def _widest_path(a, start, end, width):
    """States of a path start → end whose every transition in ``a`` is ≥ ``width``.

    ά[n, m] of eq. 4.6 is the widest (max-min) path from n to m, so such a path
    exists; the shortest one is returned.
    """
    if start == end:
        return (start,)
    g = nx.DiGraph()
    g.add_nodes_from(range(a.shape[-1]))
    g.add_edges_from((x, y) for x in range(a.shape[-1]) for y in range(a.shape[-1])
                     if a[x, y] != 0 and a[x, y] >= width)
    return tuple(nx.shortest_path(g, start, end))


# --- the decision cycle -----------------------------------------------------------------


@dataclass(frozen=True)
class SensorExplanation:
    """F_ij in one cycle: reading → memberships → event possibilities → output."""

    reading: object
    possibilities: np.ndarray
    """f_ij^e(z_ij) for each event e (crisp under the DES coordinator, Remark 1)."""
    terms: tuple
    """The maximising term of each component of F_ij's next state (eq. 4.8)."""
    output: np.ndarray
    """ṡ_ij as F_i receives it (rescaled as ``Modulator.rescale`` says)."""


@dataclass(frozen=True)
class BehaviorExplanation:
    """B_i in one cycle: its F_ij, γ_i, prediction, the Arbiter's verdict, execution, β_i."""

    name: str
    priority: int
    sensors: tuple
    gamma: np.ndarray
    """γ_i^e (eq. 4.13)."""
    gamma_source: tuple
    """For each event e of F_i, the sensor j whose output ṡ_ij[e] is largest (it
    decides γ_i^e under ``combine="max"`` and contributes most to the mean)."""
    predicted: np.ndarray
    predicted_terms: tuple
    level: int
    """Step 1: the state where ṡ_i is largest (ties: as ``Modulator.step1_ties``)."""
    cooperative: bool
    """In [B̂] (Step 4): it keeps its own events (Theorem 1)."""
    angle_gap_deg: float
    """|∠A_i − ∠Â| on the circle (Step 4)."""
    executed: np.ndarray
    executed_terms: tuple
    """The terms of ṡ̃_i, under its own events or the deactivating ones (eq. 4.14–4.15)."""
    beta: object

    def strongest(self) -> tuple:
        """The chain behind the largest component of ṡ̃_i, as ``(k, term, sensor, sensor_term)``.

        ``k`` is the executed state's most possible component, ``term`` its
        maximising term in F_i; when the behaviour kept its own events,
        ``sensor`` is the F_ij that contributed most to that event's γ and
        ``sensor_term`` the term behind that output (else both are None).
        """
        k = _argmax(self.executed.tolist())
        term = self.executed_terms[k]
        if term is None or not self.cooperative:
            return k, term, None, None
        j = self.gamma_source[term.event]
        return k, term, j, self.sensors[j].terms[term.event]


@dataclass(frozen=True)
class DecisionExplanation:
    """One decision cycle, explained behaviour by behaviour (§4.4)."""

    decision: Decision
    behaviors: tuple
    winner: int
    top_level: int
    """Step 2: the highest level any behaviour reached."""
    contenders: tuple
    """The behaviours at ``top_level`` (Step 3 picks the highest priority among them)."""

    def summary(self) -> str:
        """A few plain-English lines: why B̂ won, and what drove each β."""
        bs = self.behaviors
        w = bs[self.winner]
        names = ", ".join(bs[i].name for i in self.contenders)
        lines = [f"winner {w.name}: its prediction peaks in state {self.top_level + 1} "
                 f"({float(w.predicted[self.top_level]):.3g}), the highest level reached "
                 f"(Steps 1-2); among [{names}] it has the highest priority {w.priority} (Step 3)"]
        for b in bs:
            k, term, j, st = b.strongest()
            head = (f"  {b.name}: {'cooperative' if b.cooperative else 'deactivated'} "
                    f"(angle gap {b.angle_gap_deg:.1f} deg), beta {float(b.beta):.3g}")
            if term is None:
                lines.append(head + ", all executed memberships 0")
                continue
            head += (f"; executed state {k + 1} = {float(term.value):.3g} from state "
                     f"{term.from_state + 1} ({float(term.state_value):.3g}) under event "
                     f"{term.event + 1} ({float(term.possibility):.3g})")
            if j is not None:
                s = b.sensors[j]
                head += (f"; gamma^{term.event + 1} = {float(b.gamma[term.event]):.3g}, "
                         f"led by sensor {j + 1} (reading {float(s.reading):.4g})")
                if st is not None:
                    head += (f", whose output came from MF {st.event + 1} "
                             f"(possibility {float(s.possibilities[st.event]):.3g})")
            lines.append(head)
        return "\n".join(lines)


def _angle_gap(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


def explain_decision(modulator, state, readings, angles) -> DecisionExplanation:
    """Explain one decision cycle: the same inputs as :func:`~fdes_theory.behavior.decide`.

    The numbers are recomputed along the general (behaviour-by-behaviour)
    path, so every term reproduces the component it explains exactly; the
    :class:`~fdes_theory.behavior.Decision` of :func:`decide` is attached.

    Examples
    --------
    >>> from fdes_theory.behavior import initial_state
    >>> from fdes_theory.textbook import example_modulator
    >>> mod = example_modulator()
    >>> x = explain_decision(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    >>> x.winner, x.top_level, x.contenders
    (2, 2, (0, 1, 2))
    >>> print(x.summary().splitlines()[0][:58])
    winner B3: its prediction peaks in state 3 (0.466), the hi
    """
    d = decide(modulator, state, readings, angles)   # validates every input
    angles = np.asarray(angles, dtype=float)
    crisp = modulator.crisp
    behaviors = []
    for i, (b, s_ij, z_i, s_i) in enumerate(zip(modulator.behaviors, state.sensors, readings,
                                                  state.behaviors, strict=True)):
        sensors, nexts = [], []
        # The vectors take the number type of the decision's (exact when a state or a reading
        # is): a component without a term is the decision's 0, the others their terms' values.
        zero = 0 * d.sensor_outputs[i].flat[0]
        for f, s, z in zip(b.sensors, s_ij, z_i, strict=True):
            poss = _memberships(f.mfs, z)
            if crisp:
                poss = crisp_possibilities(poss)
            events = event_matrices(f.structure, poss)
            terms = explain_next_state(s, events, f.degrees)
            nxt = np.array([t.value if t is not None else zero for t in terms])
            sensors.append((z, poss, terms))
            nexts.append(nxt)
        out = _rescale_outputs(np.stack(nexts), modulator.rescale)
        gamma = combine_outputs(out, modulator.combine)
        source = tuple(_argmax(out[:, e].tolist()) for e in range(out.shape[1]))
        own = _behavior_events(b, gamma, crisp)
        p_terms = explain_next_state(s_i, own)
        predicted = d.predicted[i]
        coop = bool(d.cooperative[i])
        ev = own if coop else deactivating_events(b.structure, predicted)
        x_terms = explain_next_state(s_i, ev)
        zero = 0 * d.executed[i, 0]
        executed = np.array([t.value if t is not None else zero for t in x_terms])
        beta = defuzzify(executed)
        if not modulator.cooperate and i != d.winner:
            beta = 0 * beta
        behaviors.append(BehaviorExplanation(
            b.name, b.priority,
            tuple(SensorExplanation(z, p, t, o)
                  for (z, p, t), o in zip(sensors, out, strict=True)),
            gamma, source, predicted, p_terms, _level(predicted.tolist(), modulator), coop,
            float(_angle_gap(angles[i], angles[d.winner])), executed, x_terms, beta))
    levels = [b.level for b in behaviors]
    top = max(levels)
    return DecisionExplanation(d, tuple(behaviors), int(d.winner), int(top),
                               tuple(i for i, k in enumerate(levels) if k == top))


def draw_explanation(g, state, terms, *, ax=None, events=None, color="tab:red"):
    """A state graph (:func:`~fdes_theory.plotting.draw_structure`) with the explaining
    transitions highlighted: one arrow per non-zero component, from its term's state,
    labelled with the event and the value it gives. Returns the matplotlib Axes.

    ``g`` is the structure of the events the terms came from (with eq. 4.8's
    unobservable part a term may use a path or a self-loop that ``g`` lacks;
    it is drawn all the same, dashed).
    """
    import matplotlib.pyplot as plt

    from .plotting import draw_structure

    ax = draw_structure(g, state, ax=ax, events=events)
    pos = {k: (float(k), 0.0) for k in g.nodes}
    for m, t in enumerate(terms):
        if t is None:
            continue
        a = t.from_state
        style = "dashed" if t.part == "unobservable" else "solid"
        label = f"α{t.event + 1}: {float(t.value):.3g}"
        if a == m:
            ax.add_patch(plt.Circle((a, 0.16), 0.12, fill=False, lw=2.5, color=color,
                                    ls=style))
            ax.annotate(label, (a, 0.4), ha="center", fontsize=8, color=color)
            continue
        h = nx.DiGraph([(a, m)])
        nx.draw_networkx_edges(h, pos, [(a, m)], ax=ax, connectionstyle="arc3,rad=0.35",
                               arrows=True, node_size=900, arrowstyle="-|>", width=2.5,
                               edge_color=color, style=style)
        up = -1 if m > a else 1   # as draw_structure: left to right below, back above
        ax.annotate(label, ((a + m) / 2, up * (0.175 * abs(m - a) + 0.12)),
                    ha="center", va="center", fontsize=8, color=color)
    return ax
