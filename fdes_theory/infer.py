"""Inferring what the lost figures held: structures and states consistent with printed numbers.

The thesis's figures (transition diagrams, initial states) were lost; its
examples still print the numbers those figures produced. Given such numbers —
a next state, an output of F_ij or F_i — this module searches the transition
structures and current states that reproduce them, exactly (sympy Rationals,
tolerance 0) or within a tolerance such as the half unit of the last printed
digit.

The search rests on one classical fact about fuzzy relational equations: for a
max-product equation ``s ∘ A = t`` the set of solutions s in [0, 1]^N, when
not empty, has a greatest element, ``ŝ[n] = min(1, min_{k: A[n,k] > 0} t[k] /
A[n, k])`` (the Goguen implication; Sanchez 1976 for max-min, the same
argument for max-product), so the equation is solvable exactly when ŝ ∘ A =
t. The max-product is monotone in s, and with a tolerance the same holds with
``t + tol`` in the implication and ``ŝ ∘ A ≥ t − tol`` as the test. Several
printed vectors from one state (say ṡ¹, ṡ², ṡ³) are one equation whose
columns are stacked side by side.

Structures are searched in three ways: the reach family of the thesis's
diagrams (:func:`search` over :func:`reach_family`, every ``down`` and
``up``); every structure at all from a known state, exhaustively with pruning
for N ≤ 3 (:func:`search_patterns` per event, :func:`count_structures` for
the overall next state); and every structure at all from an unknown state,
where the question has a closed form (:func:`any_structure`): a positive
component t must equal some state membership times some event's
possibility, so the numbers ``t / c_e`` must be at most 1 and take at most N
distinct values.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .algebra import max_product
from .automaton import observable_events
from .errors import FDESValueError, count, fuzzy_array, real_number
from .structure import event_matrices, reach_structure

__all__ = [
    "Match",
    "any_structure",
    "count_structures",
    "greatest_state",
    "reach_family",
    "search",
    "search_patterns",
]


def _tol(tol):
    t = real_number(tol, "tol", "a tolerance ≥ 0")
    if t < 0:
        raise FDESValueError(f"tol: expected a tolerance ≥ 0, got {tol!r}")
    return t


def _within(x, t, tol):
    return bool(np.all(np.abs(np.asarray(x - t, dtype=object if x.dtype == object else float))
                       <= tol))


def greatest_state(matrix, target, *, tol=0):
    """The greatest s in [0, 1]^N with ``s ∘ matrix = target`` (within ``tol``), or None.

    ``matrix`` is N×K and ``target`` has K components (stack several
    equations from the same state side by side). Exact input with ``tol=0``
    decides exactly; with floats give a small ``tol`` (``t / a · a`` may round
    below t).

    Examples
    --------
    Example 1 (§4.3.1): the state behind ṡ¹ = [0.63, 0.18, 0] under α¹ alone is
    not unique (state 1 only needs s₁ ≤ 0.7); the greatest one is returned.

    >>> from fdes_theory.textbook import EXAMPLE1 as ex
    >>> greatest_state(ex.events[0], [0.63, 0.18, 0]).round(6).tolist()
    [0.7, 0.7, 0.2]
    >>> greatest_state(ex.events[0], [0.95, 0, 0]) is None
    True
    """
    a = fuzzy_array(matrix, "matrix", ndim=2)
    t = fuzzy_array(target, "target", ndim=1)
    if t.shape[0] != a.shape[1]:
        raise FDESValueError(f"target: expected {a.shape[1]} components to match the matrix, "
                             f"got {t.shape[0]}")
    tol = _tol(tol)
    exact = a.dtype == object or t.dtype == object
    one = 1 if not exact else a.flat[0] * 0 + 1
    s = []
    for n in range(a.shape[0]):
        v = one
        for k in range(a.shape[1]):
            if a[n, k] != 0:
                v = min(v, (t[k] + tol) / a[n, k])
        s.append(v)
    s = np.array(s, dtype=object if exact else float)
    got = max_product(s, a)
    if all(got[k] >= t[k] - tol for k in range(t.shape[0])):
        return s
    return None


@dataclass(frozen=True)
class Match:
    """One candidate structure tried by :func:`search`."""

    label: str
    """Which structure, e.g. ``"reach(down=1, up=1)"`` or ``"pattern 137"``."""
    state: object
    """The greatest consistent current state, the given one if it fits, or None."""
    produced: object
    """What that state produces (None when no state fits)."""

    @property
    def consistent(self) -> bool:
        return self.state is not None


def reach_family(n_states: int, n_events: int | None = None):
    """Every reach structure on N states: ``(label, structure)`` for down, up in 1…N − 1.

    Examples
    --------
    >>> [label for label, _ in reach_family(3)]
    ['reach(down=1, up=1)', 'reach(down=1, up=2)', 'reach(down=2, up=1)', \
'reach(down=2, up=2)']
    """
    n = count(n_states, "n_states", least=1)
    steps = range(1, max(n - 1, 1) + 1)
    return [(f"reach(down={d}, up={u})", reach_structure(n, down=d, up=u, n_events=n_events))
            for d in steps for u in steps]


def _matrix(structure, possibilities, degrees, per_event):
    ev = event_matrices(structure, possibilities)
    if degrees is not None:
        ev = observable_events(ev, fuzzy_array(degrees, "degrees", ndim=1))
    if per_event:
        return np.concatenate(list(ev), axis=1)               # N × (E·N): ṡ¹ | ṡ² | …
    out = ev[0]
    for m in ev[1:]:
        out = np.maximum(out, m)                              # s ∘ (∪_e α^e) = max_e s ∘ α^e
    return out


def search(possibilities, target, structures, *, degrees=None, state=None, tol=0,
           per_event=False) -> list[Match]:
    """Try each ``(label, structure)``: which reproduce ``target`` from some (or the given) state?

    Parameters
    ----------
    possibilities : array_like, shape (E,)
        The events' possibilities (printed, e.g. f_ij^e(z_ij) or γ_i^e).
    target : array_like, shape (N,) or (E, N)
        The printed next state (eq. 4.5), or with ``per_event=True`` the printed
        ṡ^e of every event.
    structures
        ``(label, structure)`` pairs, e.g. :func:`reach_family`.
    degrees : array_like, shape (E,), optional
        d_e of eq. 4.8.
    state : array_like, shape (N,), optional
        A known current state; otherwise the greatest consistent one is sought.
    tol : float
        Allowed deviation per component (0: exact).

    Examples
    --------
    Example 1's printed ṡ¹, ṡ², ṡ³ with its printed state: only the reach
    structure of Fig. 5.3 (down = up = 1) fits.

    >>> from fdes_theory.textbook import EXAMPLE1 as ex, PRINTED
    >>> ms = search(ex.possibilities, PRINTED["ex1.event_next_states"], reach_family(3),
    ...             state=ex.state, per_event=True, tol=1e-9)
    >>> [m.label for m in ms if m.consistent]
    ['reach(down=1, up=1)']
    """
    poss = fuzzy_array(possibilities, "possibilities", ndim=1)
    t = fuzzy_array(target, "target", ndim=2 if per_event else 1)
    flat = t.reshape(-1)
    tol = _tol(tol)
    given = None if state is None else fuzzy_array(state, "state", ndim=1)
    out = []
    for label, g in structures:
        a = _matrix(g, poss, degrees, per_event)
        if a.shape[1] != flat.shape[0]:
            raise FDESValueError(f"target: expected {a.shape[1]} values for the structure "
                                 f"{label}, got {flat.shape[0]}")
        if given is not None:
            got = max_product(given, a)
            ok = _within(got, flat, tol)
            out.append(Match(label, given if ok else None, got.reshape(t.shape) if ok else None))
            continue
        s = greatest_state(a, flat, tol=tol)
        out.append(Match(label, s, None if s is None else max_product(s, a).reshape(t.shape)))
    return out


def _small_state_and_target(state, target, what: str):
    """``state`` and ``target`` as fuzzy vectors of one length N ≤ 3 (exhaustive searches)."""
    s = fuzzy_array(state, "state", ndim=1)
    t = fuzzy_array(target, "target", ndim=1)
    n = s.shape[0]
    if n > 3:
        raise FDESValueError(f"state: exhaustive {what} search is for N ≤ 3, got N = {n}")
    if t.shape[0] != n:
        raise FDESValueError(f"target: expected {n} components, got {t.shape[0]}")
    return s, t


def search_patterns(possibility, target, state, *, degree=None, tol=0) -> list[int]:
    """Every pattern of one event (all 2^(N·N) of them) that maps ``state`` to ``target``.

    One event's next state ṡ^e depends on its own pattern only, so the printed
    ṡ^e of each event can be searched separately, eq. 4.8's unobservable
    closure included. Patterns are numbered by their bits, row-major
    (bit ``n·N + m`` allows n → m). Small N only (N ≤ 3: 512 patterns).

    Examples
    --------
    Example 1's ṡ² = [0, 0.21, 0] under α² (possibility 0.3) from [0.4, 0.7, 0.2]:
    state 2 must lead to state 2, nothing may lead to states 1 and 3, and states 1
    and 3 may or may not lead to state 2 (their terms are smaller): 4 patterns,
    Fig. 4.2's among them.

    >>> ps = search_patterns(0.3, [0, 0.21, 0], [0.4, 0.7, 0.2], tol=1e-9)
    >>> len(ps), (0b010010010 in ps)
    (4, True)
    """
    s, t = _small_state_and_target(state, target, "pattern")
    n = s.shape[0]
    tol = _tol(tol)
    poss = fuzzy_array([possibility], "possibility", ndim=1)
    deg = None if degree is None else fuzzy_array([degree], "degree", ndim=1)
    found = []
    for code in range(2 ** (n * n)):
        bits = np.array([(code >> k) & 1 for k in range(n * n)], dtype=bool).reshape(1, n, n)
        a = _matrix(bits, poss, deg, per_event=True)
        if _within(max_product(s, a), t, tol):
            found.append(code)
    return found


def count_structures(possibilities, target, state, *, degrees=None, tol=0) -> int:
    """How many of all 2^(E·N·N) structures map ``state`` to the overall next state ``target``.

    Exhaustive with pruning, for N ≤ 3: each event's 2^(N·N) patterns give
    its candidate ṡ^e (eq. 4.4 or 4.8); those exceeding ``target + tol``
    anywhere cannot take part in the maximum of eq. 4.5 and are dropped; the
    rest are merged event by event as element-wise maxima, keeping each
    distinct vector once with the number of pattern combinations behind it.
    The count is the number of structures whose next state lies within
    ``tol`` of ``target``.

    Examples
    --------
    Example 1 from its printed state: how many structures, besides Fig. 4.2's,
    give the printed ṡ = [0.63, 0.21, 0.07]?

    >>> from fdes_theory.textbook import EXAMPLE1 as ex
    >>> count_structures(ex.possibilities, [0.63, 0.21, 0.07], ex.state, tol=1e-9)
    131072
    """
    s, t = _small_state_and_target(state, target, "structure")
    poss = fuzzy_array(possibilities, "possibilities", ndim=1)
    n = s.shape[0]
    deg = None if degrees is None else fuzzy_array(degrees, "degrees", ndim=1)
    if deg is not None and deg.shape[0] != poss.shape[0]:
        raise FDESValueError(f"degrees: expected one per event ({poss.shape[0]}), "
                             f"got {deg.shape[0]}")
    tol = _tol(tol)
    hi = [v + tol for v in t.tolist()]
    merged = {(0 * s[0],) * n: 1}      # the empty maximum: every component 0
    for e in range(poss.shape[0]):
        counts: dict = {}
        for code in range(2 ** (n * n)):
            bits = np.array([(code >> k) & 1 for k in range(n * n)],
                            dtype=bool).reshape(1, n, n)
            d = None if deg is None else deg[e:e + 1]
            v = tuple(max_product(s, _matrix(bits, poss[e:e + 1], d, True)).tolist())
            if all(x <= h for x, h in zip(v, hi, strict=True)):   # pruning
                counts[v] = counts.get(v, 0) + 1
        nxt: dict = {}
        for u, cu in merged.items():
            for v, cv in counts.items():
                w = tuple(max(a, b) for a, b in zip(u, v, strict=True))
                nxt[w] = nxt.get(w, 0) + cu * cv
        merged = nxt
    lo = [v - tol for v in t.tolist()]
    return sum(c for w, c in merged.items()
               if all(x >= low for x, low in zip(w, lo, strict=True)))


def _stab(intervals):
    """Fewest points hitting every closed interval (greedy by right end).

    Each point is then moved to the middle of the intervals it hits (their
    intersection), so a tolerance does not push it to an edge.
    """
    groups = []
    for lo, hi in sorted(intervals, key=lambda iv: iv[1]):
        if not groups or groups[-1][1] < lo:
            groups.append([lo, hi])
        else:
            groups[-1][0] = max(groups[-1][0], lo)
    return [(lo + hi) / 2 for lo, hi in groups]


def any_structure(possibilities, target, n_states: int, *, tol=0, per_event=False,
                  state=None):
    """Whether *some* structure (any pattern at all) and some state reproduce ``target``.

    Without degrees of observability: component m of ṡ^e is ``s[n] · c_e`` for
    the n the pattern chooses, or 0. So with the state unknown, each positive
    component needs a state membership ``t / c_e`` ≤ 1 for an event e it may
    come from (any e for the overall next state, its own for ṡ^e), and the
    state has only N components to offer. Returns a state that works (one
    with the fewest distinct positive memberships, the rest 0), or None when no
    structure can explain the numbers.

    Examples
    --------
    Example 4's printed ṡ_i = [0.0255, 0.196, 0.078] with γ = [0.085, 0.51, 0.26]:
    some structure explains it, with a state holding 0.3 and 0.196/0.51.

    >>> s = any_structure([0.085, 0.51, 0.26], [0.0255, 0.196, 0.078], 3, tol=1e-9)
    >>> sorted(round(float(v), 4) for v in s)
    [0.0, 0.3, 0.3843]
    >>> any_structure([0.42, 0.12, 0.12], [0.44, 0.35, 0.12], 3) is None
    True
    """
    poss = fuzzy_array(possibilities, "possibilities", ndim=1)
    t = fuzzy_array(target, "target", ndim=2 if per_event else 1)
    n = count(n_states, "n_states", least=1)
    tol = _tol(tol)
    given = None if state is None else fuzzy_array(state, "state", ndim=1)
    # For each positive component, the events it may come from.
    cells = []
    for idx in np.ndindex(t.shape):
        v = t[idx]
        if v - tol <= 0:
            continue  # the empty choice (no transition) gives 0, within tolerance
        events = [idx[0]] if per_event else range(poss.shape[0])
        cells.append([(v, poss[e]) for e in events if poss[e] > 0])
    if any(not c for c in cells):
        return None
    best = None
    for choice in itertools.product(*cells):
        intervals = []
        for v, c in choice:
            lo, hi = (v - tol) / c, min((v + tol) / c, 1)
            if lo > hi:
                break
            intervals.append((max(lo, 0 * lo), hi))
        else:
            if given is not None:
                vals = given.tolist()
                if all(any(lo <= x <= hi for x in vals) for lo, hi in intervals):
                    return given
                continue
            points = _stab(intervals)
            if len(points) <= n and (best is None or len(points) < len(best)):
                best = points
    if best is None:
        return None
    zero = 0 * poss[0]
    return np.array(best + [zero] * (n - len(best)), dtype=object if poss.dtype == object
                    else float)


# --- the errata page ------------------------------------------------------------------------

#: Half a unit of the last printed digit: the tolerance for a number printed with k decimals.
def printed_tolerance(decimals: int) -> float:
    """``0.5 · 10^−decimals``: a number printed with that many decimals is this close."""
    return 0.5 * 10.0 ** -count(decimals, "decimals")


def _fmt(v):
    return "[" + ", ".join(f"{float(x):.4g}" for x in np.ravel(v)) + "]"


def _pattern_code(p):
    """The bit number of :func:`search_patterns` for one N×N boolean pattern."""
    n = p.shape[-1]
    return sum(1 << (a * n + b) for a in range(n) for b in range(n) if p[a, b])


def textbook_verdicts() -> list[dict]:
    """For each disagreement on the errata page: could a lost figure explain the printed number?

    Returns one dict per case with ``key`` (as in ``textbook.PRINTED``),
    ``searched`` (what was tried), ``explained`` (True, False, or None where
    the question is about rounding rather than a figure: then ``rounding``
    says whether rounding explains it) and ``verdict`` (a sentence with the
    computed numbers). Tolerances are half a unit of the printed last digit.
    """
    from .behavior import deactivating_events, weighted_action
    from .structure import patterns
    from .textbook import EXAMPLE1 as ex
    from .textbook import EXAMPLE5, PRINTED

    out = []
    tol3 = printed_tolerance(3)
    fam = reach_family(3)
    fig42 = patterns(reach_structure(3))

    # Example 2: ṡ² with d_e = 0.8 (eq. 4.8), Example 1's printed state.
    printed = PRINTED["ex2.event_next_states"]
    counts = [len(search_patterns(ex.possibilities[e], printed[e], ex.state, degree=0.8,
                                  tol=tol3)) for e in range(3)]
    own = [_pattern_code(fig42[e]) in search_patterns(ex.possibilities[e], printed[e], ex.state,
                                                       degree=0.8, tol=tol3) for e in range(3)]
    free = [m.label for m in search(ex.possibilities, printed, fam, degrees=ex.degrees,
                                    per_event=True, tol=tol3) if m.consistent]
    out.append(dict(
        key="ex2.event_next_states", explained=counts[1] > 0 or bool(free),
        searched="all 512 patterns of each event (eq. 4.8, d = 0.8, Example 1's state); "
                 "every reach structure with any current state",
        verdict=(f"Patterns reproducing the printed ṡ¹, ṡ², ṡ³: {counts[0]}, {counts[1]}, "
                 f"{counts[2]} (Fig. 4.2's own among them: {', '.join(map(str, own))}). "
                 + ("No pattern of α² gives the printed ṡ² from this state, "
                    if counts[1] == 0 else "")
                 + ("and no reach structure with any state gives all three: the printed ṡ² "
                    "is a slip, not a lost figure." if not free else
                    f"reach structures that fit with some state: {', '.join(free)}."))))

    # Example 2: the overall next state (eq. 4.5).
    t = PRINTED["ex2.next_state"]
    known = [m.label for m in search(ex.possibilities, t, fam, degrees=ex.degrees,
                                     state=ex.state, tol=tol3) if m.consistent]
    unknown = [m for m in search(ex.possibilities, t, fam, degrees=ex.degrees, tol=tol3)
               if m.consistent]
    n_all = count_structures(ex.possibilities, t, ex.state, degrees=ex.degrees, tol=tol3)
    out.append(dict(
        key="ex2.next_state", explained=bool(known) or n_all > 0,
        searched="all 2^27 structures from Example 1's state; every reach structure from "
                 "any state",
        verdict=(f"From Example 1's printed state {n_all} of the 2^27 structures give it"
                 + (f"; from another state it could: {unknown[0].label} with "
                    f"s = {_fmt(unknown[0].state)} (the greatest such state), but the state "
                    f"is printed in Fig. 4.2's labels." if unknown else ", nor from any state.")
                 if not known else f"Reproduced by {', '.join(known)}.")))

    out.append(dict(
        key="ex2.observability", explained=counts[1] > 0,
        searched="follows from ṡ²",
        verdict="O is computed from the ṡ^e: it stands or falls with the printed ṡ² above."))

    den = PRINTED["ex2.observability_denominator_terms"]
    exact = [max(s) ** 2 for s in ex_event_states()]
    ok = all(abs(p - v) <= printed_tolerance(len(str(p).split(".")[1]))
             for p, v in zip(den, exact, strict=True))
    out.append(dict(
        key="ex2.observability_denominator_terms", explained=None, rounding=ok,
        searched="half a unit of each printed last digit",
        verdict=(f"Rounding: the exact terms {_fmt(exact)} round to the printed ones."
                 if ok else f"Not rounding: the exact terms are {_fmt(exact)}.")))

    # Example 4: F_i's next state; Fig. 4.3(b) (structure and current state) is lost.
    gamma, t4 = PRINTED["ex4.gamma"], PRINTED["ex4.next_state"]
    tol4 = printed_tolerance(4)
    reach4 = [m.label for m in search(gamma, t4, fam, tol=tol4) if m.consistent]
    s_any = any_structure(gamma, t4, 3, tol=tol4)
    out.append(dict(
        key="ex4.next_state", explained=bool(reach4) or s_any is not None,
        searched="every reach structure with any state; every structure at all",
        verdict=(f"Reach structures that fit: {', '.join(reach4) or 'none'}. "
                 + (f"Some other structure does, from a state such as s = {_fmt(s_any)}: "
                    f"{t4[1]} needs a membership {t4[1]}/{gamma[1]} = {t4[1] / gamma[1]:.4f}, "
                    f"not a number a figure would print, so a slip is likelier than a lost diagram."
                    if s_any is not None else "No structure at all does."))))

    # Example 5: B₁'s executed state under the deactivating events (eq. 4.14–4.15).
    pred = np.asarray(EXAMPLE5["predicted"][0], dtype=float)
    poss = deactivating_events(reach_structure(3), pred).max(axis=(1, 2))
    t5 = PRINTED["ex5.executed"][0]
    tol2 = printed_tolerance(2)
    s5 = any_structure(poss, t5, 3, tol=tol2)
    reach5 = [m.label for m in search(poss, t5, fam, tol=tol2) if m.consistent]
    out.append(dict(
        key="ex5.executed[0]", explained=s5 is not None or bool(reach5),
        searched="every structure at all, with any current state",
        verdict=("No structure and no state: 0.44 would need a membership "
                 f"0.44/{float(poss.max()):.2f} > 1." if s5 is None and not reach5 else
                 f"Explained by s = {_fmt(s5)}.")))

    # Example 5: B₂, B₃ cooperate, Theorem 1.
    pred23 = np.asarray(EXAMPLE5["predicted"][1:], dtype=float)
    ex23 = np.asarray(PRINTED["ex5.executed"][1:], dtype=float)
    same = bool(np.all(np.abs(pred23 - ex23) <= tol2))
    out.append(dict(
        key="ex5.executed[1:]", explained=same,
        searched="Theorem 1: both stages step the same state with the same events",
        verdict=("No structure: a step is a function of the state and the events, Theorem 1 "
                 "gives the prediction and the execution the same pair, so their results "
                 f"cannot differ (printed {_fmt(pred23)} and {_fmt(ex23)})." if not same else
                 "The printed values equal the predictions.")))

    # Example 5: the angle of A (eq. 4.1), β printed with 3 decimals.
    beta = np.asarray(PRINTED["ex5.beta"], dtype=float)
    corners = [weighted_action(beta + np.array(c) * tol3, EXAMPLE5["magnitudes"],
                               EXAMPLE5["angles"])[1]
               for c in itertools.product([-1, 1], repeat=3)]
    lo, hi = min(corners), max(corners)
    ang = PRINTED["ex5.action"][1]
    inside = lo - tol3 <= ang <= hi + tol3
    out.append(dict(
        key="ex5.action", explained=None, rounding=inside,
        searched="every β within half a unit of the printed 3 decimals (the angle is "
                 "monotone in each β_i there, so the box's corners bound it)",
        verdict=(f"Rounding: those β give angles from {lo:.3f}° to {hi:.3f}°, which "
                 f"contains the printed {ang}°." if inside else
                 f"Not rounding: those β give {lo:.3f}° to {hi:.3f}°.")))
    return out


def ex_event_states():
    """Example 2's ṡ^e recomputed exactly (eq. 4.8), for the denominator of eq. 4.9."""
    from .automaton import event_next_states
    from .textbook import example1

    e = example1(exact=True)
    return [list(map(float, s)) for s in event_next_states(e.state, e.events, e.degrees)]
