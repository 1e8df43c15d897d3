"""Bad input to every public entry point gets a clear error that names the argument.

One table, ``CASES``: each row calls a public function with one malformed
argument (every other argument valid) and expects an
:class:`~fdes_theory.errors.FDESError` subclass whose one-line message starts
with the argument's name. Rows marked ``xfail(strict=True)`` are known library
bugs (a raw numpy/Python error or a silent answer); the reason says what
happens today. Below the table, edge cases that must get a defined answer.
"""

from fractions import Fraction

import networkx as nx
import numpy as np
import pytest
import sympy

from fdes_theory.automaton import (
    FuzzyAutomaton,
    controllability,
    event_next_states,
    next_state,
    observability,
    step,
)
from fdes_theory.behavior import (
    Behavior,
    DecisionTree,
    Modulator,
    ModulatorState,
    SensorFDES,
    arbitrate,
    deactivating_events,
    decide,
    defuzzify,
    des,
    initial_state,
    weighted_action,
)
from fdes_theory.errors import FDESError, FDESTypeError, FDESValueError, exact, fuzzy_array
from fdes_theory.membership import (
    PiecewiseLinear,
    crisp,
    inconsistency_from_memberships,
    memberships,
    overlap,
    partition,
    trapezoid,
    triangle,
)
from fdes_theory.model import model_from_dict
from fdes_theory.structure import (
    event_matrices,
    from_edges,
    from_patterns,
    inconsistency_matrix,
    patterns,
    reach_structure,
    response_delays,
    undesired_transitions,
)
from fdes_theory.textbook import EXAMPLE1, example_modulator

NAN, INF = float("nan"), float("inf")
TE, VE = FDESTypeError, FDESValueError

# Examples 1–3 (§4.3.1): every row starts from this valid model and breaks one thing.
S0, EV, D = EXAMPLE1.state.tolist(), EXAMPLE1.events.tolist(), EXAMPLE1.degrees.tolist()
L, W = EXAMPLE1.L.tolist(), EXAMPLE1.W.tolist()
ES = [[0.504, 0.144, 0.04], [0.08, 0.168, 0.04], [0.08, 0.14, 0.056]]  # ṡᵉ of Example 2
S1 = [0.504, 0.168, 0.056]
EV_1 = [EV[0], [[0, 0.3, 0], [0, 0.3], [0, 0.3, 0]], EV[2]]  # events[1] ragged

G = reach_structure(3)
MFS = partition(0.0, 1.0, 3)
F = triangle(0, 1, 2)
SENSOR = SensorFDES(G, MFS, [0.1, 0.9, 0.1])
SENSOR2 = SensorFDES(reach_structure(2), partition(0.0, 1.0, 2), [1.0, 0.0])
B1 = Behavior("B1", 1, (SENSOR,), G, [0.1, 0.9, 0.1])
B2 = Behavior("B2", 2, (SENSOR,), G, [0.1, 0.9, 0.1])
B_N2 = Behavior("B2", 2, (SENSOR2,), reach_structure(2), [1.0, 0.0])
MOD = example_modulator()  # 3 behaviours, 2 sensors each
MS = initial_state(MOD)
Z = [[0.2, 0.9]] * 3
ANG = [0.0, 10.0, 90.0]
PRED = [[0.12, 0.35, 0.42], [0.1, 0.2, 0.6], [0.25, 0.72, 0.1]]  # Example 5
PRIO, ANG5 = [1, 2, 3], [25.0, 65.0, 60.0]


def deep(depth, v=0.5):
    for _ in range(depth):
        v = [v]
    return v


def graph(n_events=1, nodes=(0, 1), **edge):
    g = nx.MultiDiGraph(n_events=n_events)
    g.add_nodes_from(nodes)
    g.add_edge(nodes[0], nodes[1], **edge)
    return g


def model(**change):
    """The Example 1–3 model as a dict, with fields changed (``None`` removes one)."""
    d = {"state": S0, "events": EV, "observability_degrees": D, "L": L, "W": W}
    d.update(change)
    return {k: v for k, v in d.items() if v is not None}


def mfd(exact=False, **change):
    return lambda: model_from_dict(model(**change), exact=exact)


def case(id_, exc, match, f, *args, bug=None, **kwargs):
    marks = () if bug is None else pytest.mark.xfail(strict=True, reason=bug)
    return pytest.param(f, args, kwargs, exc, match, id=id_, marks=marks)


RAW_TYPE = "raw TypeError from Python instead of an FDESError"
RAW_NUMPY = "raw ValueError from numpy instead of an FDESError"
SILENT = "accepted silently: returns an answer instead of raising"

CASES = [
    # --- errors.fuzzy_array ---------------------------------------------------------------
    case("fuzzy_array-string", TE, r"^x: expected an array of numbers", fuzzy_array, "0.5", "x"),
    case("fuzzy_array-None", TE, r"^x: expected an array of numbers", fuzzy_array, None, "x"),
    case("fuzzy_array-dict", TE, r"^x: expected an array of numbers", fuzzy_array, {"a": 1}, "x"),
    case("fuzzy_array-set", TE, r"^x: expected an array of numbers", fuzzy_array, {0.5}, "x"),
    case("fuzzy_array-bool", TE, r"^x: expected numbers, got bool", fuzzy_array, True, "x"),
    case("fuzzy_array-bool-entry", TE, r"^x: expected numbers, got bool",
         fuzzy_array, [0.5, True], "x"),
    case("fuzzy_array-numpy-bool-array", TE, r"^x: expected numbers, got bool",
         fuzzy_array, np.array([True, False]), "x"),
    case("fuzzy_array-string-entry", TE, r"^x: expected numbers, got str",
         fuzzy_array, [0.5, "0.5"], "x"),
    case("fuzzy_array-None-entry", TE, r"^x: expected numbers", fuzzy_array, [None], "x"),
    case("fuzzy_array-complex-entry", TE, r"^x: expected numbers", fuzzy_array, [1j], "x"),
    case("fuzzy_array-dict-entry", TE, r"^x: expected numbers", fuzzy_array, [{}], "x"),
    case("fuzzy_array-sympy-symbol", TE, r"^x: expected real numbers",
         fuzzy_array, [sympy.Symbol("z")], "x"),
    case("fuzzy_array-sympy-nan", TE, r"^x: expected real numbers", fuzzy_array, [sympy.nan], "x"),
    case("fuzzy_array-sympy-oo", TE, r"^x: expected real numbers", fuzzy_array, [sympy.oo], "x"),
    case("fuzzy_array-scalar", VE, r"^x: expected at least 1 dimensions", fuzzy_array, 0.5, "x"),
    case("fuzzy_array-empty", VE, r"^x: expected a non-empty array", fuzzy_array, [], "x"),
    case("fuzzy_array-empty-row", VE, r"^x: expected a non-empty array", fuzzy_array, [[]], "x"),
    case("fuzzy_array-ragged", VE, r"^x: expected a rectangular array",
         fuzzy_array, [[0.1, 0.2], [0.3]], "x"),
    case("fuzzy_array-ragged-scalar-and-list", VE, r"^x: expected a rectangular array",
         fuzzy_array, [[0.1], 0.2], "x"),
    case("fuzzy_array-nan", VE, r"^x: expected a finite value in \[0, 1\], got nan at index \(1,\)",
         fuzzy_array, [0.1, NAN], "x"),
    case("fuzzy_array-inf", VE, r"^x: expected a finite value in \[0, 1\], got inf",
         fuzzy_array, [INF], "x"),
    case("fuzzy_array-minus-inf", VE, r"^x: expected a finite value in \[0, 1\], got -inf",
         fuzzy_array, [-INF], "x"),
    case("fuzzy_array-above-1", VE, r"^x: expected values in \[0, 1\], got 1.5 at index \(0, 1\)",
         fuzzy_array, [[0.1, 1.5]], "x"),
    case("fuzzy_array-below-0", VE, r"^x: expected values in \[0, 1\], got -0.1",
         fuzzy_array, [-0.1], "x"),
    case("fuzzy_array-int-2", VE, r"^x: expected values in \[0, 1\]", fuzzy_array, [2], "x"),
    case("fuzzy_array-fraction-above-1", VE, r"^x: expected values in \[0, 1\], got 3/2",
         fuzzy_array, [Fraction(3, 2)], "x"),
    case("fuzzy_array-rational-above-1", VE, r"^x: expected values in \[0, 1\], got 3/2",
         fuzzy_array, [sympy.Rational(3, 2)], "x"),
    case("fuzzy_array-exact-string", TE, r"^x: expected numbers", fuzzy_array, ["1"], "x",
         exact=True),
    case("fuzzy_array-exact-bool", TE, r"^x: expected numbers", fuzzy_array, [False], "x",
         exact=True),
    case("fuzzy_array-wrong-ndim", VE, r"^x: expected 2 dimensions, got shape \(1,\)",
         fuzzy_array, [0.1], "x", ndim=2),
    case("fuzzy_array-not-square", VE, r"^x: expected square", fuzzy_array, [[0.1, 0.2]], "x",
         square=True),
    case("fuzzy_array-exact-nan", VE, r"^x: expected a finite value", fuzzy_array, [NAN], "x",
         exact=True),
    case("fuzzy_array-exact-inf", VE, r"^x: expected a finite value", fuzzy_array, [INF], "x",
         exact=True),
    case("exact-string", TE, r"^state: expected numbers", exact, ["0.5"], "state"),
    case("exact-above-1", VE, r"^state: expected values in \[0, 1\]", exact, [0.5, 2], "state"),
    case("exact-nan", VE, r"^state: expected a finite value", exact, [NAN], "state"),
    case("fuzzy_array-square-1d", VE, r"^x: expected", fuzzy_array, [0.1, 0.2], "x",
         square=True),
    case("fuzzy_array-huge-int", VE, r"^x: expected", fuzzy_array, [10**400], "x"),
    case("fuzzy_array-nested-40-deep", VE, r"^x: expected", fuzzy_array, deep(40), "x"),

    # --- automaton.event_next_states / next_state -----------------------------------------
    case("event_next_states-state-None", TE, r"^state: expected an array of numbers",
         event_next_states, None, EV),
    case("event_next_states-state-string", TE, r"^state: expected an array of numbers",
         event_next_states, "0.4 0.7 0.2", EV),
    case("event_next_states-state-dict", TE, r"^state: expected an array of numbers",
         event_next_states, {"0": 0.4}, EV),
    case("event_next_states-state-bool", TE, r"^state: expected numbers, got bool",
         event_next_states, [0.4, True, 0.2], EV),
    case("event_next_states-state-empty", VE, r"^state: expected a non-empty array",
         event_next_states, [], EV),
    case("event_next_states-state-ragged", VE, r"^state: expected a rectangular array",
         event_next_states, [S0, [0.1, 0.2]], EV),
    case("event_next_states-state-nan", VE, r"^state: expected a finite value",
         event_next_states, [0.4, NAN, 0.2], EV),
    case("event_next_states-state-inf", VE, r"^state: expected a finite value",
         event_next_states, [0.4, INF, 0.2], EV),
    case("event_next_states-state-above-1", VE, r"^state: expected values in \[0, 1\]",
         event_next_states, [0.4, 1.5, 0.2], EV),
    case("event_next_states-state-too-short", VE, r"^state: expected 3 components",
         event_next_states, [0.4, 0.7], EV),
    case("event_next_states-events-one-matrix", VE, r"^events: expected at least 3 dimensions",
         event_next_states, S0, EV[0]),
    case("event_next_states-events-empty", VE, r"^events: expected at least 3 dimensions",
         event_next_states, S0, []),
    case("event_next_states-events-not-square", VE, r"^events: expected square",
         event_next_states, S0, [[[0.1, 0.2, 0.3]] * 2] * 3),
    case("event_next_states-events-ragged", VE, r"^events: expected a rectangular array",
         event_next_states, S0, EV_1),
    case("event_next_states-events-nan", VE, r"^events: expected a finite value",
         event_next_states, S0, [EV[0], [[0, NAN, 0]] * 3, EV[2]]),
    case("event_next_states-events-minus-inf", VE, r"^events: expected a finite value",
         event_next_states, S0, [EV[0], [[0, -INF, 0]] * 3, EV[2]]),
    case("event_next_states-events-string", TE, r"^events: expected", event_next_states, S0,
         "EV"),
    case("event_next_states-events-string-entry", TE, r"^events: expected numbers",
         event_next_states, S0, [EV[0], [["0", "0.3", "0"]] * 3, EV[2]]),
    case("event_next_states-degrees-too-few", VE, r"^degrees: expected one degree per event \(3\)",
         event_next_states, S0, EV, [0.8, 0.8]),
    case("event_next_states-degrees-scalar", VE, r"^degrees: expected at least 1 dimensions",
         event_next_states, S0, EV, 0.8),
    case("event_next_states-degrees-above-1", VE, r"^degrees: expected values in \[0, 1\]",
         event_next_states, S0, EV, [0.8, 0.8, 1.5]),
    case("event_next_states-degrees-nan", VE, r"^degrees: expected a finite value",
         event_next_states, S0, EV, [0.8, NAN, 0.8]),
    case("event_next_states-degrees-string", TE, r"^degrees: expected", event_next_states, S0,
         EV, "0.8"),
    case("event_next_states-batch-mismatch", VE, r"^(state|events): expected",
         event_next_states, [S0] * 2, [EV] * 3),
    case("next_state-events-None", TE, r"^events: expected an array of numbers",
         next_state, S0, None),
    case("next_state-state-minus-inf", VE, r"^state: expected a finite value",
         next_state, [-INF, 0.7, 0.2], EV),

    # --- automaton.observability ------------------------------------------------------------
    case("observability-event_states-1d", VE, r"^event_states: expected at least 2 dimensions",
         observability, S1, L),
    case("observability-event_states-nan", VE, r"^event_states: expected a finite value",
         observability, [ES[0], [NAN, 0, 0], ES[2]], L),
    case("observability-event_states-string", TE, r"^event_states: expected",
         observability, "ES", L),
    case("observability-L-wrong-size", VE, r"^L: expected an? 3×3 matrix, got shape \(2, 2\)",
         observability, ES, [[0, 1], [1, 0]]),
    case("observability-L-not-square", VE, r"^L: expected square",
         observability, ES, L[:2]),
    case("observability-L-1d", VE, r"^L: expected at least 2 dimensions",
         observability, ES, L[0]),
    case("observability-L-nan", VE, r"^L: expected a finite value",
         observability, ES, [[0, NAN, 0.85], L[1], L[2]]),
    case("observability-L-above-1", VE, r"^L: expected values in \[0, 1\]",
         observability, ES, [[0, 1.5, 0.85], L[1], L[2]]),
    case("observability-L-None", TE, r"^L: expected an array of numbers",
         observability, ES, None),
    case("observability-L-stack-mismatch", VE, r"^L: expected", observability, [ES] * 3, [L, L]),

    # --- automaton.controllability -----------------------------------------------------------
    case("controllability-state-nan", VE, r"^state: expected a finite value",
         controllability, [NAN, 0.7, 0.2], S1, W),
    case("controllability-next_state-above-1", VE, r"^next_state: expected values in \[0, 1\]",
         controllability, S0, [0.5, 1.5, 0.1], W),
    case("controllability-next_state-string", TE, r"^next_state: expected",
         controllability, S0, "S1", W),
    case("controllability-W-wrong-size", VE, r"^W: expected an? 3×3 matrix",
         controllability, S0, S1, [[0, 1], [1, 0]]),
    case("controllability-W-1d", VE, r"^W: expected at least 2 dimensions",
         controllability, S0, S1, W[0]),
    case("controllability-W-None", TE, r"^W: expected an array of numbers",
         controllability, S0, S1, None),
    case("controllability-W-minus-inf", VE, r"^W: expected a finite value",
         controllability, S0, S1, [[0, 0, -INF], W[1], W[2]]),
    case("controllability-next_state-too-short", VE, r"^next_state: expected",
         controllability, S0, [0.5, 0.1], W),
    case("controllability-batch-mismatch", VE, r"^(state|next_state): expected",
         controllability, [S0] * 2, [S1] * 3, W),

    # --- automaton.step ---------------------------------------------------------------------
    case("step-state-string", TE, r"^state: expected", step, "S0", EV, D, L=L, W=W),
    case("step-degrees-too-many", VE, r"^degrees: expected one degree per event",
         step, S0, EV, D + [0.8], L=L, W=W),
    case("step-L-wrong-size", VE, r"^L: expected an? 3×3 matrix", step, S0, EV, D, L=[[0]], W=W),
    case("step-L-string", TE, r"^L: expected an array of numbers", step, S0, EV, D, L="L", W=W),
    case("step-L-ragged", VE, r"^L: expected a rectangular array",
         step, S0, EV, D, L=[[0, 0.35], L[1], L[2]], W=W),
    case("step-W-nan", VE, r"^W: expected a finite value", step, S0, EV, D, L=L,
         W=[[NAN] * 3] * 3),
    case("step-W-wrong-size", VE, r"^W: expected an? 3×3 matrix", step, S0, EV, D, L=L,
         W=[[0] * 4] * 4),

    # --- automaton.FuzzyAutomaton(...) and .run -----------------------------------------------
    case("FuzzyAutomaton-events-None", TE, r"^events: expected an array of numbers",
         FuzzyAutomaton, None, S0),
    case("FuzzyAutomaton-events-ragged", VE, r"^events: expected a rectangular array",
         FuzzyAutomaton, EV_1, S0),
    case("FuzzyAutomaton-initial_state-too-long", VE, r"state: expected 3 components",
         FuzzyAutomaton, EV, S0 + [0.1]),
    case("FuzzyAutomaton-initial_state-nan", VE, r"state: expected a finite value",
         FuzzyAutomaton, EV, [0.4, 0.7, NAN]),
    case("FuzzyAutomaton-degrees-too-few", VE, r"^degrees: expected one degree per event",
         FuzzyAutomaton, EV, S0, [0.5]),
    case("FuzzyAutomaton-L-wrong-size", VE, r"^L: expected an? 3×3 matrix",
         FuzzyAutomaton, EV, S0, L=[[0]]),
    case("FuzzyAutomaton-L-stack", VE, r"^L: expected 2 dimensions",
         FuzzyAutomaton, EV, S0, L=[L]),
    case("FuzzyAutomaton-W-not-square", VE, r"^W: expected square",
         FuzzyAutomaton, EV, S0, W=W[:2]),
    case("FuzzyAutomaton-W-above-1", VE, r"^W: expected values in \[0, 1\]",
         FuzzyAutomaton, EV, S0, W=[[0, 0, 2], W[1], W[2]]),
    case("run-negative", VE, r"^n_steps: expected a whole number ≥ 0",
         FuzzyAutomaton(EV, S0).run, -1),
    case("run-float", TE, r"^n_steps: expected a whole number", FuzzyAutomaton(EV, S0).run, 1.5),
    case("run-string", TE, r"^n_steps: expected a whole number", FuzzyAutomaton(EV, S0).run, "3"),
    case("run-None", TE, r"^n_steps: expected a whole number", FuzzyAutomaton(EV, S0).run, None),
    case("run-bool", TE, r"^n_steps: expected a whole number", FuzzyAutomaton(EV, S0).run, True),
    case("run-state-too-short", VE, r"^state: expected 3 components",
         FuzzyAutomaton(EV, S0).run, 2, [0.1, 0.2]),
    case("run-state-nan", VE, r"^state: expected a finite value",
         FuzzyAutomaton(EV, S0).run, 2, [0.1, 0.2, NAN]),

    # --- structure.from_edges ----------------------------------------------------------------
    case("from_edges-n_states-0", VE, r"^n_states: expected a whole number ≥ 1", from_edges, 0, []),
    case("from_edges-n_states-string", TE, r"^n_states: expected a whole number",
         from_edges, "2", [(0, 1, 0)]),
    case("from_edges-n_states-float", TE, r"^n_states: expected a whole number",
         from_edges, 2.0, [(0, 1, 0)]),
    case("from_edges-n_states-bool", TE, r"^n_states: expected a whole number",
         from_edges, True, [(0, 0, 0)]),
    case("from_edges-n_states-None", TE, r"^n_states: expected a whole number",
         from_edges, None, [(0, 1, 0)]),
    case("from_edges-edge-too-short", TE, r"^edges\[0\]: expected \(from_state, to_state, event\)",
         from_edges, 2, [(0, 1)]),
    case("from_edges-edge-float", TE, r"^edges\[1\]: expected \(from_state, to_state, event\)",
         from_edges, 2, [(0, 1, 0), (0, 1.0, 0)]),
    case("from_edges-edge-string", TE, r"^edges\[0\]: expected", from_edges, 2, ["abc"]),
    case("from_edges-edge-dict", TE, r"^edges\[0\]: expected", from_edges, 2,
         [{"a": 0, "b": 1, "e": 0}]),
    case("from_edges-state-out-of-range", VE, r"^edges\[0\]: states must lie in 0…1",
         from_edges, 2, [(0, 2, 0)]),
    case("from_edges-state-negative", VE, r"^edges\[0\]: states must lie in 0…1",
         from_edges, 2, [(-1, 0, 0)]),
    case("from_edges-event-negative", VE, r"^edges\[0\]: .*events be ≥ 0",
         from_edges, 2, [(0, 0, -1)]),
    case("from_edges-n_events-too-few", VE, r"^n_events: expected at least 4",
         from_edges, 2, [(0, 0, 3)], n_events=2),
    case("from_edges-n_events-0", VE, r"^n_events: expected a whole number ≥ 1",
         from_edges, 2, [], n_events=0),
    case("from_edges-n_events-string", TE, r"^n_events: expected a whole number",
         from_edges, 2, [(0, 1, 0)], n_events="2"),
    case("from_edges-no-edges-no-events", VE, r"^n_events: expected at least 1", from_edges, 2, []),
    case("from_edges-edges-None", TE, r"^edges: expected", from_edges, 2, None),
    case("from_edges-edges-int", TE, r"^edges: expected", from_edges, 2, 5),
    case("from_edges-edge-int", TE, r"^edges\[0\]: expected", from_edges, 2, [5]),
    case("from_edges-edge-None", TE, r"^edges\[0\]: expected", from_edges, 2, [None]),
    case("from_edges-edge-bool", TE, r"^edges\[0\]: expected", from_edges, 2, [(0, True, 0)]),

    # --- structure.reach_structure -------------------------------------------------------------
    case("reach_structure-0", VE, r"^n_states: expected a whole number ≥ 1", reach_structure, 0),
    case("reach_structure-negative", VE, r"^n_states: expected a whole number", reach_structure,
         -1),
    case("reach_structure-float", TE, r"^n_states: expected a whole number", reach_structure, 2.5),
    case("reach_structure-string", TE, r"^n_states: expected a whole number", reach_structure,
         "3"),
    case("reach_structure-None", TE, r"^n_states: expected a whole number", reach_structure, None),
    case("reach_structure-bool", TE, r"^n_states: expected a whole number", reach_structure, True),
    case("reach_structure-down-negative", VE, r"^down: expected a whole number ≥ 0",
         reach_structure, 3, down=-1),
    case("reach_structure-up-string", TE, r"^up: expected a whole number ≥ 0",
         reach_structure, 3, up="1"),
    case("reach_structure-n_events-above-N", VE, r"^n_events: the reach rule has at most one",
         reach_structure, 3, n_events=4),
    case("reach_structure-n_events-0", VE, r"^n_events: expected a whole number ≥ 1",
         reach_structure, 3, n_events=0),

    # --- structure.from_patterns ---------------------------------------------------------------
    case("from_patterns-2d", VE, r"^p: expected 3 dimensions", from_patterns, [[1, 0], [0, 1]]),
    case("from_patterns-not-square", VE, r"^p: expected square", from_patterns,
         [[[1, 0, 0], [0, 1, 0]]]),
    case("from_patterns-nan", VE, r"^p: expected a finite value", from_patterns,
         [[[NAN, 0], [0, 1]]]),
    case("from_patterns-value-2", VE, r"^p: expected values in \[0, 1\]", from_patterns,
         [[[2, 0], [0, 1]]]),
    case("from_patterns-string", TE, r"^p: expected an array of numbers", from_patterns, "p"),
    case("from_patterns-None", TE, r"^p: expected an array of numbers", from_patterns, None),
    case("from_patterns-empty", VE, r"^p: expected 3 dimensions", from_patterns, []),
    case("from_patterns-ragged", VE, r"^p: expected a rectangular array", from_patterns,
         [[[1, 0], [1]]]),
    case("from_patterns-bool-array-2d", VE, r"^p: expected E×N×N patterns", from_patterns,
         np.ones((2, 2), bool)),
    case("from_patterns-bool-array-not-square", VE, r"^p: expected E×N×N patterns",
         from_patterns, np.ones((1, 2, 3), bool)),
    case("from_patterns-bool-array-no-events", VE, r"^p: expected", from_patterns,
         np.ones((0, 2, 2), bool)),
    case("from_patterns-bool-array-no-states", VE, r"^p: expected", from_patterns,
         np.ones((1, 0, 0), bool)),

    # --- structure.event_matrices -----------------------------------------------------------
    case("event_matrices-possibilities-too-few", VE,
         r"^possibilities: expected one per event \(3\)", event_matrices, G, [0.9, 0.3]),
    case("event_matrices-possibilities-nan", VE, r"^possibilities: expected a finite value",
         event_matrices, G, [0.9, NAN, 0.1]),
    case("event_matrices-possibilities-above-1", VE, r"^possibilities: expected values in \[0, 1\]",
         event_matrices, G, [0.9, 1.5, 0.1]),
    case("event_matrices-possibilities-string", TE, r"^possibilities: expected",
         event_matrices, G, "0.9"),
    case("event_matrices-possibilities-None", TE, r"^possibilities: expected",
         event_matrices, G, None),
    case("event_matrices-possibilities-scalar", VE, r"^possibilities: expected at least 1",
         event_matrices, G, 0.5),
    case("event_matrices-possibilities-empty", VE, r"^possibilities: expected a non-empty",
         event_matrices, G, []),
    case("event_matrices-structure-None", TE, r"^g: expected a structure", event_matrices, None,
         [0.9, 0.3, 0.1]),
    case("event_matrices-structure-string", TE, r"^g: expected a structure", event_matrices, "G",
         [0.9, 0.3, 0.1]),
    case("event_matrices-structure-DiGraph", TE, r"^g: expected a structure", event_matrices,
         nx.DiGraph(), [0.9]),
    case("event_matrices-patterns-2d-array", VE, r"^(g|p|patterns)\w*: expected", event_matrices,
         np.array([[1, 0], [0, 1]]), [0.9, 0.1]),
    case("event_matrices-patterns-nan-array", VE, r"^(g|p|patterns)\w*: expected", event_matrices,
         np.array([[[NAN, 0], [0, 1]]]), [0.9]),
    case("event_matrices-patterns-string-array", TE, r"^(g|p|patterns)\w*: expected",
         event_matrices, np.array([[["a"]]]), [0.9]),

    # --- structure.inconsistency_matrix ----------------------------------------------------------
    case("inconsistency_matrix-nan", VE, r"^overlaps: expected a finite value",
         inconsistency_matrix, [0.5, NAN]),
    case("inconsistency_matrix-above-1", VE, r"^overlaps: expected values in \[0, 1\]",
         inconsistency_matrix, [1.5]),
    case("inconsistency_matrix-2d", VE, r"^overlaps: expected 1 dimensions",
         inconsistency_matrix, [[0.5]]),
    case("inconsistency_matrix-scalar", VE, r"^overlaps: expected 1 dimensions",
         inconsistency_matrix, 0.5),
    case("inconsistency_matrix-string", TE, r"^overlaps: expected an array of numbers",
         inconsistency_matrix, "0.5"),
    case("inconsistency_matrix-None", TE, r"^overlaps: expected an array of numbers",
         inconsistency_matrix, None),
    case("inconsistency_matrix-dict", TE, r"^overlaps: expected an array of numbers",
         inconsistency_matrix, {"a": 0.5}),
    case("inconsistency_matrix-ragged", VE, r"^overlaps: expected", inconsistency_matrix,
         [[0.5], [0.5, 0.2]]),

    # --- structure.patterns ---------------------------------------------------------------------
    case("patterns-None", TE, r"^g: expected a structure", patterns, None),
    case("patterns-DiGraph", TE, r"^g: expected a structure", patterns, nx.DiGraph()),
    case("patterns-MultiDiGraph-without-n_events", TE, r"^g: expected a structure", patterns,
         nx.MultiDiGraph()),
    case("patterns-array", TE, r"^g: expected a structure", patterns, np.ones((1, 2, 2), bool)),
    case("patterns-event-out-of-range", VE, r"^g: ", patterns, graph(n_events=1, event=5)),
    case("patterns-string-nodes", VE, r"^g: ", patterns, graph(nodes=("a", "b"), event=0)),
    case("patterns-edge-without-event", VE, r"^g: ", patterns, graph()),
    case("patterns-n_events-string", VE, r"^g: ", patterns, graph(n_events="1", event=0)),
    # the whole message, where a part of it (a bound, a name, a type) is computed
    case("patterns-not-a-structure-says-how-to-make-one", TE,
         r"^g: expected a structure \(a MultiDiGraph from from_edges, reach_structure or "
         r"from_patterns\)$", patterns, nx.MultiDiGraph()),
    case("deactivating_events-graph-named-structure", TE, r"^structure: expected a structure",
         deactivating_events, nx.MultiDiGraph(), [[0.5, 0.5]]),
    case("patterns-node-beyond-N", VE, r"^g: expected the states 0…1 as nodes, got \[0, 2\]$",
         patterns, graph(nodes=(0, 2), event=0)),
    case("patterns-event-equal-to-E", VE,
         r"^g: expected an event in 0…1 on every edge, got event=2 on the edge 0 → 1$", patterns,
         graph(n_events=2, event=2)),
    case("from_edges-from-state-equal-to-N", VE, r"^edges\[0\]: states must lie in 0…1",
         from_edges, 2, [(2, 0, 0)]),
    case("from_edges-edges-int-names-its-type", TE, r"got int$", from_edges, 2, 5),
    case("from_edges-no-edges-says-got-0", VE, r"^n_events: expected at least 1, got 0$",
         from_edges, 2, []),
    case("reach_structure-0-with-n_events", VE, r"^n_states: expected a whole number ≥ 1",
         reach_structure, 0, n_events=1),
    case("event_matrices-counts-events-not-states", VE,
         r"^possibilities: expected one per event \(2\), got 3$", event_matrices,
         reach_structure(3, n_events=2), [0.9, 0.3, 0.1]),
    case("response_delays-fewer-events-than-states", VE,
         r"^g: expected one event per state \(E = N = 3\), got E = 2$", response_delays,
         reach_structure(3, n_events=2)),
    case("response_delays-unreachable", VE, r"^g: event 1 never leads from state 0 to 1$",
         response_delays, from_edges(2, [(0, 0, 1), (1, 0, 0)])),

    # --- membership.PiecewiseLinear / triangle / trapezoid / partition / crisp ------------------
    case("PiecewiseLinear-count-mismatch", VE, r"^xs, ys: expected the same number",
         PiecewiseLinear, (0, 1), (0,)),
    case("PiecewiseLinear-empty", VE, r"^xs, ys: expected the same number", PiecewiseLinear, (),
         ()),
    case("PiecewiseLinear-xs-nan", TE, r"^xs: expected finite numbers", PiecewiseLinear, (0, NAN),
         (0, 1)),
    case("PiecewiseLinear-xs-inf", TE, r"^xs: expected finite numbers", PiecewiseLinear, (0, INF),
         (0, 1)),
    case("PiecewiseLinear-xs-minus-inf", TE, r"^xs: expected finite numbers", PiecewiseLinear,
         (-INF, 0), (0, 1)),
    case("PiecewiseLinear-xs-string", TE, r"^xs: expected finite numbers", PiecewiseLinear,
         (0, "1"), (0, 1)),
    case("PiecewiseLinear-xs-None-entry", TE, r"^xs: expected finite numbers", PiecewiseLinear,
         (0, None), (0, 1)),
    case("PiecewiseLinear-xs-bool", TE, r"^xs: expected finite numbers", PiecewiseLinear,
         (0, True), (0, 1)),
    case("PiecewiseLinear-xs-nested", TE, r"^xs: expected finite numbers", PiecewiseLinear,
         ((0, 1), (1, 2)), (0, 1)),
    case("PiecewiseLinear-xs-sympy-oo", TE, r"^xs: expected finite numbers", PiecewiseLinear,
         (0, sympy.oo), (0, 1)),
    case("PiecewiseLinear-xs-decreasing", VE, r"^xs: expected .*increasing breakpoints",
         PiecewiseLinear, (1, 0), (0, 1)),
    case("PiecewiseLinear-ys-nan", TE, r"^ys: expected finite numbers", PiecewiseLinear, (0, 1),
         (0, NAN)),
    case("PiecewiseLinear-ys-bool", TE, r"^ys: expected finite numbers", PiecewiseLinear, (0, 1),
         (0, True)),
    case("PiecewiseLinear-ys-above-1", VE, r"^ys: expected values in \[0, 1\]", PiecewiseLinear,
         (0, 1), (0, 1.5)),
    case("PiecewiseLinear-ys-below-0", VE, r"^ys: expected values in \[0, 1\]", PiecewiseLinear,
         (0, 1), (0, -0.5)),
    case("PiecewiseLinear-xs-None", TE, r"^xs: expected", PiecewiseLinear, None, (0, 1)),
    case("PiecewiseLinear-xs-int", TE, r"^xs: expected", PiecewiseLinear, 3, (0, 1)),
    case("PiecewiseLinear-xs-dict", TE, r"^xs: expected", PiecewiseLinear, {0: 1, 1: 2}, (0, 1)),
    case("PiecewiseLinear-xs-complex-sympy", TE, r"^xs: expected", PiecewiseLinear,
         (0, sympy.I), (0, 1)),
    case("triangle-decreasing", VE, r"^xs: expected .*increasing breakpoints", triangle, 2, 1, 0),
    case("triangle-nan", TE, r"^xs: expected finite numbers", triangle, 0, NAN, 2),
    case("triangle-inf", TE, r"^xs: expected finite numbers", triangle, 0, 1, INF),
    case("triangle-string", TE, r"^xs: expected finite numbers", triangle, 0, "1", 2),
    case("triangle-None", TE, r"^xs: expected finite numbers", triangle, 0, None, 2),
    case("trapezoid-decreasing", VE, r"^xs: expected .*increasing breakpoints",
         trapezoid, 3, 2, 1, 0),
    case("trapezoid-string", TE, r"^(c|xs): expected", trapezoid, 0, 1, "2", 3),
    case("partition-n-1", VE, r"^n: expected a whole number ≥ 2", partition, 0, 1, 1),
    case("partition-n-float", TE, r"^n: expected a whole number", partition, 0, 1, 2.0),
    case("partition-n-string", TE, r"^n: expected a whole number", partition, 0, 1, "3"),
    case("partition-n-bool", TE, r"^n: expected a whole number", partition, 0, 1, True),
    case("partition-hi-below-lo", VE, r"^hi: expected hi > lo", partition, 1, 0, 3),
    case("partition-hi-equals-lo", VE, r"^hi: expected hi > lo", partition, 1, 1, 3),
    case("partition-hi-nan", VE, r"^hi: expected hi > lo", partition, 0, NAN, 3),
    case("partition-lo-nan", VE, r"^lo: expected", partition, NAN, 1, 3),
    case("partition-hi-inf", VE, r"^hi: expected", partition, 0, INF, 3),
    case("partition-lo-minus-inf", VE, r"^lo: expected", partition, -INF, 0, 3),
    case("partition-lo-string", TE, r"^lo: expected", partition, "0", 1, 3),
    case("partition-lo-None", TE, r"^lo: expected", partition, None, 1, 3),
    case("crisp-nan", VE, r"^possibilities: expected a finite value", crisp, [0.2, NAN]),
    case("crisp-above-1", VE, r"^possibilities: expected values in \[0, 1\]", crisp, [0.2, 1.5]),
    case("crisp-string", TE, r"^possibilities: expected an array of numbers", crisp, "0.2"),
    case("crisp-None", TE, r"^possibilities: expected an array of numbers", crisp, None),
    case("crisp-bool", TE, r"^possibilities: expected numbers, got bool", crisp, [True, False]),
    case("crisp-empty", VE, r"^possibilities: expected a non-empty array", crisp, []),
    case("crisp-scalar", VE, r"^possibilities: expected at least 1 dimensions", crisp, 0.5),
    case("crisp-ragged", VE, r"^possibilities: expected a rectangular", crisp, [[0.1], [0.2, 0.3]]),

    # --- a membership function called with bad readings -----------------------------------------
    case("reading-nan", VE, r"^z: expected finite readings", F, NAN),
    case("reading-inf", VE, r"^z: expected finite readings", F, INF),
    case("reading-minus-inf", VE, r"^z: expected finite readings", F, -INF),
    case("reading-numpy-nan", VE, r"^z: expected finite readings", F, np.float64("nan")),
    case("reading-list-with-nan", VE, r"^z: expected finite readings", F, [0.5, NAN]),
    case("reading-array-with-inf", VE, r"^z: expected finite readings", F, np.array([0.5, INF])),
    case("reading-list-with-None", TE, r"^z: expected a reading or an array of readings",
         F, [0.5, None]),
    case("reading-string", TE, r"^z: expected a reading or an array of readings", F, "0.5"),
    case("reading-None", TE, r"^z: expected a reading or an array of readings", F, None),
    case("reading-bool", TE, r"^z: expected a reading or an array of readings", F, True),
    case("reading-numpy-bool", TE, r"^z: expected a reading", F, np.bool_(True)),
    case("reading-dict", TE, r"^z: expected a reading or an array of readings", F, {}),
    case("reading-complex", TE, r"^z: expected a reading or an array of readings", F, 1j),
    case("reading-list-with-string", TE, r"^z: expected", F, [0.5, "a"]),
    case("reading-string-array", TE, r"^z: expected", F, np.array(["a"])),
    case("reading-ragged", VE, r"^z: expected", F, [[0.5], [0.5, 1.0]]),
    case("reading-list-of-bools", TE, r"^z: expected", F, [True, False]),
    case("reading-complex-array", TE, r"^z: expected", F, np.array([1j])),
    case("reading-sympy-nan", VE, r"^z: expected", F, sympy.nan),
    case("reading-sympy-oo", VE, r"^z: expected finite readings", F, sympy.oo),
    case("reading-sympy-symbol", TE, r"^z: expected", F, sympy.Symbol("z")),
    case("reading-sympy-imaginary", TE, r"^z: expected", F, sympy.I),
    case("reading-huge-int", VE, r"^z: expected", F, 10**400),
    case("memberships-no-functions", VE, r"^mfs: expected", memberships, [], 0.5),
    case("memberships-None", TE, r"^mfs: expected", memberships, None, 0.5),
    case("overlap-None", TE, r"^f: expected", overlap, None, F),
    case("inconsistency_from_memberships-None", TE, r"^mfs: expected",
         inconsistency_from_memberships, None),
    case("inconsistency_from_memberships-numbers", TE, r"^mfs: expected",
         inconsistency_from_memberships, [1, 2]),
    case("inconsistency_from_memberships-empty", VE, r"^mfs: expected",
         inconsistency_from_memberships, []),
    case("inconsistency_from_memberships-numbers-whole-message", TE,
         r"^mfs: expected PiecewiseLinear membership functions, got int 1 at index 0$",
         inconsistency_from_memberships, [1, 2]),
    case("overlap-g-not-a-function", TE,
         r"^g: expected a PiecewiseLinear membership function, got int$", overlap, F, 5),
    case("memberships-numbers-whole-message", TE,
         r"^mfs: expected callables mapping a reading to \[0, 1\], got int 1 at index 1$",
         memberships, [F, 1], 0.5),

    # --- behavior.SensorFDES -----------------------------------------------------------------
    case("SensorFDES-mfs-too-few", VE, r"^mfs: expected one membership function per event \(3\)",
         SensorFDES, G, MFS[:2], [0.1, 0.9, 0.1]),
    case("SensorFDES-mfs-not-callable", TE, r"^mfs: expected callables", SensorFDES, G,
         (1, 2, 3), [0.1, 0.9, 0.1]),
    case("SensorFDES-structure-None", TE, r"^structure: expected", SensorFDES, None, MFS,
         [0.1, 0.9, 0.1]),
    case("SensorFDES-structure-string", TE, r"^structure: expected", SensorFDES, "G", MFS,
         [0.1, 0.9, 0.1]),
    case("SensorFDES-structure-2d", VE, r"^structure: expected 3 dimensions", SensorFDES,
         [[1, 0], [0, 1]], MFS, [0.1, 0.9, 0.1]),
    case("SensorFDES-structure-bool-2d", VE, r"^structure: expected E×N×N", SensorFDES,
         np.ones((3, 3), bool), MFS, [0.1, 0.9, 0.1]),
    case("SensorFDES-structure-nan", VE, r"^structure: expected a finite value", SensorFDES,
         [[[NAN, 0, 0]] * 3] * 3, MFS, [0.1, 0.9, 0.1]),
    case("SensorFDES-initial_state-too-short", VE, r"^initial_state: expected 3 components",
         SensorFDES, G, MFS, [0.1, 0.9]),
    case("SensorFDES-initial_state-nan", VE, r"^initial_state: expected a finite value",
         SensorFDES, G, MFS, [0.1, 0.9, NAN]),
    case("SensorFDES-initial_state-above-1", VE, r"^initial_state: expected values in \[0, 1\]",
         SensorFDES, G, MFS, [0.1, 0.9, 1.5]),
    case("SensorFDES-initial_state-string", TE, r"^initial_state: expected", SensorFDES, G, MFS,
         "s0"),
    case("SensorFDES-initial_state-2d", VE, r"^initial_state: expected 1 dimensions",
         SensorFDES, G, MFS, [[0.1, 0.9, 0.1]]),
    case("SensorFDES-degrees-too-few", VE, r"^degrees: expected one per event \(3\)",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], degrees=[0.8]),
    case("SensorFDES-degrees-nan", VE, r"^degrees: expected a finite value",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], degrees=[0.8, 0.8, NAN]),
    case("SensorFDES-L-wrong-size", VE, r"^L: expected an? 3×3 matrix",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], L=[[0]]),
    case("SensorFDES-L-not-square", VE, r"^L: expected square",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], L=[[0, 0, 0]] * 2),
    case("SensorFDES-W-nan", VE, r"^W: expected a finite value",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], W=[[NAN] * 3] * 3),
    case("SensorFDES-mfs-None", TE, r"^mfs: expected", SensorFDES, G, None, [0.1, 0.9, 0.1]),
    case("SensorFDES-mfs-generator", TE, r"^mfs: expected", SensorFDES, G, (f for f in MFS),
         [0.1, 0.9, 0.1]),

    # --- behavior.Behavior -------------------------------------------------------------------
    case("Behavior-priority-string", TE, r"^priority: expected an integer", Behavior, "B", "1",
         (SENSOR,), G, [0.1, 0.9, 0.1]),
    case("Behavior-priority-float", TE, r"^priority: expected an integer", Behavior, "B", 1.0,
         (SENSOR,), G, [0.1, 0.9, 0.1]),
    case("Behavior-priority-bool", TE, r"^priority: expected an integer", Behavior, "B", True,
         (SENSOR,), G, [0.1, 0.9, 0.1]),
    case("Behavior-priority-None", TE, r"^priority: expected an integer", Behavior, "B", None,
         (SENSOR,), G, [0.1, 0.9, 0.1]),
    case("Behavior-no-sensors", VE, r"^sensors: expected one or more SensorFDES", Behavior, "B",
         1, (), G, [0.1, 0.9, 0.1]),
    case("Behavior-sensor-not-SensorFDES", TE, r"^sensors: expected one or more SensorFDES",
         Behavior, "B", 1, (1,), G, [0.1, 0.9, 0.1]),
    case("Behavior-sensor-states-mismatch", VE, r"^sensors\[1\]: expected 3 states like F_i",
         Behavior, "B", 1, (SENSOR, SENSOR2), G, [0.1, 0.9, 0.1]),
    case("Behavior-structure-E-not-N", VE, r"^structure: F_i has one event per state",
         Behavior, "B", 1, (SENSOR,), reach_structure(3, n_events=2), [0.1, 0.9, 0.1]),
    case("Behavior-structure-None", TE, r"^structure: expected", Behavior, "B", 1, (SENSOR,),
         None, [0.1, 0.9, 0.1]),
    case("Behavior-initial_state-too-short", VE, r"^initial_state: expected 3 components",
         Behavior, "B", 1, (SENSOR,), G, [0.1]),
    case("Behavior-initial_state-nan", VE, r"^initial_state: expected a finite value",
         Behavior, "B", 1, (SENSOR,), G, [0.1, NAN, 0.1]),
    case("Behavior-L-wrong-size", VE, r"^L: expected an? 3×3 matrix", Behavior, "B", 1,
         (SENSOR,), G, [0.1, 0.9, 0.1], L=[[0, 1], [1, 0]]),
    case("Behavior-W-above-1", VE, r"^W: expected values in \[0, 1\]", Behavior, "B", 1,
         (SENSOR,), G, [0.1, 0.9, 0.1], W=[[1.5] * 3] * 3),
    case("Behavior-sensors-None", TE, r"^sensors: expected", Behavior, "B", 1, None, G,
         [0.1, 0.9, 0.1]),
    case("Behavior-name-None", TE, r"^name: expected a string", Behavior, None, 1, (SENSOR,), G,
         [0.1, 0.9, 0.1]),

    # --- behavior.Modulator ------------------------------------------------------------------
    case("Modulator-no-behaviors", VE, r"^behaviors: expected one or more Behavior", Modulator,
         ()),
    case("Modulator-not-Behavior", TE, r"^behaviors: expected one or more Behavior", Modulator,
         (B1, 1)),
    case("Modulator-duplicate-priorities", VE, r"^behaviors: priorities must be distinct",
         Modulator, (B1, B1)),
    case("Modulator-states-mismatch", VE, r"^behaviors\[1\]: every F_i needs the same number",
         Modulator, (B1, B_N2)),
    case("Modulator-combine-unknown", VE, r"^combine: expected 'mean' or 'max'", Modulator,
         (B1, B2), combine="min"),
    case("Modulator-combine-None", VE, r"^combine: expected 'mean' or 'max'", Modulator,
         (B1, B2), combine=None),
    case("Modulator-delta-negative", VE, r"^delta: expected angles ≥ 0", Modulator, (B1, B2),
         delta=-1),
    case("Modulator-delta-nan", VE, r"^delta: expected angles ≥ 0", Modulator, (B1, B2),
         delta=NAN),
    case("Modulator-delta-inf", VE, r"^delta: expected angles ≥ 0", Modulator, (B1, B2),
         delta=INF),
    case("Modulator-delta-string", TE, r"^delta: expected angles ≥ 0", Modulator, (B1, B2),
         delta="5"),
    case("Modulator-delta-None", TE, r"^delta: expected angles ≥ 0", Modulator, (B1, B2),
         delta=None),
    case("Modulator-delta-bool", TE, r"^delta: expected angles ≥ 0", Modulator, (B1, B2),
         delta=True),
    case("Modulator-delta-vector", VE, r"^delta: expected a scalar or a 2×2 matrix", Modulator,
         (B1, B2), delta=[1, 2]),
    case("Modulator-delta-wrong-matrix", VE, r"^delta: expected a scalar or a 2×2 matrix",
         Modulator, (B1, B2), delta=[[1] * 3] * 3),
    case("Modulator-delta-ragged", VE, r"^delta: expected", Modulator, (B1, B2),
         delta=[[1, 2], [3]]),
    case("Modulator-behaviors-None", TE, r"^behaviors: expected", Modulator, None),
    case("Modulator-crisp-string", TE, r"^crisp: expected", Modulator, (B1, B2), crisp="no"),
    case("Modulator-cooperate-None", TE, r"^cooperate: expected", Modulator, (B1, B2),
         cooperate=None),
    case("Modulator-carry-unknown", VE, r"^carry: expected 'executed' or 'predicted', got 'kept'",
         Modulator, (B1, B2), carry="kept"),
    case("Modulator-carry-None", VE, r"^carry: expected 'executed' or 'predicted'", Modulator,
         (B1, B2), carry=None),
    case("Modulator-rescale-unknown", VE,
         r"^rescale: expected 'per_sensor', 'per_behavior' or 'none', got 'per_F_ij'",
         Modulator, (B1, B2), rescale="per_F_ij"),
    case("Modulator-rescale-bool", VE, r"^rescale: expected 'per_sensor'", Modulator, (B1, B2),
         rescale=True),
    case("Modulator-step1_ties-unknown", VE, r"^step1_ties: expected 'lower' or 'higher'",
         Modulator, (B1, B2), step1_ties="first"),
    case("Modulator-normalize-string", TE, r"^normalize: expected True or False", Modulator,
         (B1, B2), normalize="yes"),
    case("initial_state-None", TE, r"^modulator: expected a Modulator", initial_state, None),
    case("des-list", TE, r"^modulator: expected a Modulator", des, [B1, B2]),

    # --- behavior.decide ------------------------------------------------------------------------
    case("decide-readings-too-few", VE, r"^readings: expected one list per behaviour \(3\), got 2",
         decide, MOD, MS, Z[:2], ANG),
    case("decide-readings-inner-too-few", VE, r"^readings\[1\]: expected 2 readings for 'B2'",
         decide, MOD, MS, [Z[0], [0.2], Z[2]], ANG),
    case("decide-readings-inner-too-many", VE, r"^readings\[0\]: expected 2 readings for 'B1'",
         decide, MOD, MS, [[0.2, 0.9, 0.5], Z[1], Z[2]], ANG),
    case("decide-readings-inner-scalar", VE, r"^readings\[0\]: expected 2 readings",
         decide, MOD, MS, [0.2, Z[1], Z[2]], ANG),
    case("decide-readings-inner-None", VE, r"^readings\[2\]: expected 2 readings",
         decide, MOD, MS, [Z[0], Z[1], None], ANG),
    case("decide-readings-inner-2d", VE, r"^readings\[0\]: expected 2 readings",
         decide, MOD, MS, [[Z[0]], Z[1], Z[2]], ANG),
    case("decide-angles-too-few", VE, r"^angles: expected 3 finite angles in degrees",
         decide, MOD, MS, Z, ANG[:2]),
    case("decide-angles-nan", VE, r"^angles: expected 3 finite angles", decide, MOD, MS, Z,
         [0.0, NAN, 90.0]),
    case("decide-angles-inf", VE, r"^angles: expected 3 finite angles", decide, MOD, MS, Z,
         [0.0, 10.0, INF]),
    case("decide-angles-scalar", VE, r"^angles: expected 3 finite angles", decide, MOD, MS, Z,
         45.0),
    case("decide-angles-None", TE, r"^angles: expected 3 finite angles", decide, MOD, MS, Z, None),
    case("decide-readings-None", TE, r"^readings: expected", decide, MOD, MS, None, ANG),
    case("decide-readings-scalar", TE, r"^readings: expected", decide, MOD, MS, 0.5, ANG),
    case("decide-readings-ragged", VE, r"^readings\[0\]: expected", decide, MOD, MS,
         [[[0.2], 0.9], Z[1], Z[2]], ANG),
    case("decide-reading-nan", VE, r"^readings\[1\]\[0\]: expected", decide, MOD, MS,
         [Z[0], [NAN, 0.9], Z[2]], ANG),
    case("decide-reading-string", TE, r"^readings\[0\]\[1\]: expected", decide, MOD, MS,
         [[0.2, "0.9"], Z[1], Z[2]], ANG),
    case("decide-angles-numeric-strings", TE, r"^angles: expected", decide, MOD, MS, Z,
         ["0", "10", "90"]),
    case("decide-angles-strings", TE, r"^angles: expected", decide, MOD, MS, Z, ["a", "b", "c"]),
    case("decide-angles-bools", TE, r"^angles: expected", decide, MOD, MS, Z,
         [True, False, True]),
    case("decide-angles-ragged", VE, r"^angles: expected", decide, MOD, MS, Z, [[0], [10, 20], 90]),
    case("decide-angles-dict", TE, r"^angles: expected", decide, MOD, MS, Z, {}),
    case("decide-modulator-None", TE, r"^modulator: expected", decide, None, MS, Z, ANG),
    case("decide-state-None", TE, r"^state: expected", decide, MOD, None, Z, ANG),
    case("decide-state-of-another-modulator", VE, r"^state: expected", decide, MOD,
         initial_state(Modulator((B1, B2))), Z, ANG),
    case("decide-reading-None", TE, r"^readings\[2\]\[1\]: expected a finite reading", decide,
         MOD, MS, [Z[0], Z[1], [0.2, None]], ANG),
    case("decide-reading-inf", VE, r"^readings\[0\]\[0\]: expected a finite reading", decide,
         MOD, MS, [[INF, 0.9], Z[1], Z[2]], ANG),
    case("decide-form-unknown", VE, r"^form: expected 'auto' or 'reference', got 'packed'",
         decide, MOD, MS, Z, ANG, form="packed"),
    case("decide-state-above-1", VE, r"^state\.behaviors: expected values in \[0, 1\]", decide,
         MOD, ModulatorState(MS.sensors, MS.behaviors * 2), Z, ANG),
    case("decide-sensor-state-nan", VE, r"^state\.sensors\[1\]: expected a finite value",
         decide, MOD, ModulatorState((MS.sensors[0], MS.sensors[1] * NAN, MS.sensors[2]),
                                     MS.behaviors), Z, ANG),

    # --- behavior.arbitrate ----------------------------------------------------------------------
    case("arbitrate-predicted-nan", VE, r"^predicted: expected", arbitrate,
         [[NAN, 0.1, 0.1]] + PRED[1:], PRIO, ANG5, 5),
    case("arbitrate-predicted-above-1", VE, r"^predicted: expected", arbitrate,
         [[1.5, 0.1, 0.1]] + PRED[1:], PRIO, ANG5, 5),
    case("arbitrate-predicted-ragged", VE, r"^predicted: expected", arbitrate,
         [[0.1, 0.2], [0.3]], [1, 2], [25, 26], 5),
    case("arbitrate-predicted-string", TE, r"^predicted: expected", arbitrate, "PRED", PRIO, ANG5,
         5),
    case("arbitrate-predicted-empty", VE, r"^predicted: expected", arbitrate, [], [], [], 5),
    case("arbitrate-priorities-too-few", VE, r"^priorities: expected", arbitrate, PRED, [1, 2],
         ANG5, 5),
    case("arbitrate-priorities-duplicate", VE, r"^priorities: expected", arbitrate, PRED,
         [1, 1, 1], ANG5, 5),
    case("arbitrate-priorities-strings", TE, r"^priorities: expected", arbitrate, PRED,
         ["a", "b", "c"], ANG5, 5),
    case("arbitrate-priorities-None", TE, r"^priorities: expected", arbitrate, PRED, None, ANG5, 5),
    case("observability-L-a-vector", VE, r"^L: expected at least 2 dimensions, got shape \(1,\)$",
         observability, [[0.5, 0.5]], [0.5]),
    case("observability-batches-disagree", VE,
         r"^L: expected leading \(batch\) axes that broadcast with those of event_states, "
         r"got \(4,\) and \(2,\)$", observability, np.full((2, 3, 2), 0.5), np.zeros((4, 2, 2))),
    case("arbitrate-predicted-one-vector", VE,
         r"^predicted: expected 2 dimensions, got shape \(2,\)$", arbitrate, [0.5, 0.5], [1], [0]),
    case("arbitrate-priorities-whole-message", VE,
         r"^priorities: expected 3 distinct priorities, got \[1, 1, 2\]$", arbitrate, PRED,
         [1, 1, 2], ANG5, 5),
    case("weighted_action-beta-2d", VE, r"^beta: expected 1 dimensions, got shape \(1, 1\)$",
         weighted_action, [[0.5]], [1], [0]),
    case("weighted_action-beta-string", TE, r"^beta: expected an array of numbers, got str$",
         weighted_action, "x", [1], [0]),
    case("weighted_action-magnitudes-too-few", VE,
         r"^magnitudes: expected 2 numbers, one per β, got shape \(1,\)$", weighted_action,
         [0.5, 0.5], [1], [0, 0]),
    case("weighted_action-magnitudes-string", TE, r"^magnitudes: expected finite numbers",
         weighted_action, [0.5], ["a"], [0]),
    case("arbitrate-angles-too-few", VE, r"^angles: expected", arbitrate, PRED, PRIO, ANG5[:2], 5),
    case("arbitrate-angles-nan", VE, r"^angles: expected", arbitrate, PRED, PRIO,
         [25.0, 65.0, NAN], 5),
    case("arbitrate-angles-None", TE, r"^angles: expected", arbitrate, PRED, PRIO, None, 5),
    case("arbitrate-delta-negative", VE, r"^delta: expected", arbitrate, PRED, PRIO, ANG5, -5),
    case("arbitrate-delta-nan", VE, r"^delta: expected", arbitrate, PRED, PRIO, ANG5, NAN),
    case("arbitrate-delta-string", TE, r"^delta: expected", arbitrate, PRED, PRIO, ANG5, "5"),
    case("arbitrate-delta-vector", VE, r"^delta: expected", arbitrate, PRED, PRIO, ANG5, [1, 2]),
    case("arbitrate-delta-wrong-matrix", VE, r"^delta: expected", arbitrate, PRED, PRIO, ANG5,
         [[1, 2], [3, 4]]),
    case("arbitrate-cooperate-string", TE, r"^cooperate: expected True or False", arbitrate,
         PRED, PRIO, ANG5, 5, cooperate="yes"),
    case("arbitrate-step1_ties-unknown", VE, r"^step1_ties: expected 'lower' or 'higher'",
         arbitrate, PRED, PRIO, ANG5, 5, step1_ties="up"),
    case("deactivating_events-predicted-list-with-nan", VE, r"^predicted: expected a finite",
         deactivating_events, G, [0.1, NAN, 0.2]),
    case("deactivating_events-structure-None", TE, r"^structure: expected",
         deactivating_events, None, [0.1, 0.2, 0.2]),

    # --- model.model_from_dict ------------------------------------------------------------------
    case("model-list", TE, r"^model: expected a JSON object, got list", model_from_dict, [1]),
    case("model-None", TE, r"^model: expected a JSON object", model_from_dict, None),
    case("model-unknown-field", VE, r"^foo: unknown field", mfd(foo=1)),
    case("model-missing-state", VE, r"^state: missing required field",
         lambda: model_from_dict({"events": EV})),
    case("model-missing-events", VE, r"^events: missing required field",
         lambda: model_from_dict({"state": S0})),
    case("model-state-nan", VE, r"^state: expected a finite value", mfd(state=[0.4, NAN, 0.2])),
    case("model-state-minus-inf", VE, r"^state: expected a finite value",
         mfd(state=[0.4, -INF, 0.2])),
    case("model-state-above-1", VE, r"^state: expected values in \[0, 1\]",
         mfd(state=[0.4, 1.5, 0.2])),
    case("model-state-string", TE, r"^state: expected an array of numbers", mfd(state="S0")),
    case("model-state-string-entry", TE, r"^state: expected numbers", mfd(state=[0.4, "0.7", 0.2])),
    case("model-state-bool", TE, r"^state: expected numbers", mfd(state=[0.4, True, 0.2])),
    case("model-state-dict", TE, r"^state: expected an array of numbers", mfd(state={"a": 1})),
    case("model-state-2d", VE, r"^state: expected 1 dimensions", mfd(state=[S0])),
    case("model-state-empty", VE, r"^state: expected a non-empty array", mfd(state=[])),
    case("model-state-huge-int", VE, r"^state: expected values in \[0, 1\]",
         mfd(state=[0.4, 10**400, 0.2])),
    case("model-state-nested-40-deep", VE, r"^state: expected 1 dimensions",
         mfd(state=deep(40))),
    case("model-events-dict", VE, r"^events: expected a non-empty list", mfd(events={})),
    case("model-events-empty", VE, r"^events: expected a non-empty list", mfd(events=[])),
    case("model-events-string", VE, r"^events: expected a non-empty list", mfd(events="EV")),
    case("model-events[1]-ragged", VE, r"^events\[1\]: expected a rectangular array",
         mfd(events=EV_1)),
    case("model-events[1]-above-1", VE, r"^events\[1\]: expected values in \[0, 1\]",
         mfd(events=[EV[0], [[0, 1.5, 0]] * 3, EV[2]])),
    case("model-events[1]-nan", VE, r"^events\[1\]: expected a finite value",
         mfd(events=[EV[0], [[0, NAN, 0]] * 3, EV[2]])),
    case("model-events[1]-wrong-size", VE, r"^events\[1\]: expected a 3×3 matrix",
         mfd(events=[EV[0], [[0, 1], [1, 0]], EV[2]])),
    case("model-events[1]-3d", VE, r"^events\[1\]: expected 2 dimensions",
         mfd(events=[EV[0], [EV[1]], EV[2]])),
    case("model-events[0]-None", TE, r"^events\[0\]: expected an array of numbers",
         mfd(events=[None, EV[1], EV[2]])),
    case("model-degrees-too-few", VE, r"^observability_degrees: expected one degree per event",
         mfd(observability_degrees=[0.8, 0.8])),
    case("model-degrees-nan", VE, r"^observability_degrees: expected a finite value",
         mfd(observability_degrees=[0.8, 0.8, NAN])),
    case("model-degrees-scalar", VE, r"^observability_degrees: expected 1 dimensions",
         mfd(observability_degrees=0.8)),
    case("model-L-wrong-size", VE, r"^L: expected a 3×3 matrix", mfd(L=[[0, 1], [1, 0]])),
    case("model-L-1d", VE, r"^L: expected 2 dimensions", mfd(L=[0, 1, 0])),
    case("model-L-string", TE, r"^L: expected an array of numbers", mfd(L="L")),
    case("model-W-nan", VE, r"^W: expected a finite value", mfd(W=[[NAN] * 3] * 3)),
    case("model-W-dict", TE, r"^W: expected an array of numbers", mfd(W={})),
    case("model-exact-state-nan", VE, r"^state: expected a finite value",
         mfd(exact=True, state=[0.4, NAN, 0.2])),
    case("model-exact-events[2]-minus-inf", VE, r"^events\[2\]: expected a finite value",
         mfd(exact=True, events=[EV[0], EV[1], [[0, -INF, 0]] * 3])),
    case("model-exact-degrees-inf", VE, r"^observability_degrees: expected a finite value",
         mfd(exact=True, observability_degrees=[INF, 0.8, 0.8])),
    case("model-exact-W-above-1", VE, r"^W: expected values in \[0, 1\]",
         mfd(exact=True, W=[[0, 0, 2], W[1], W[2]])),

    # --- whole messages: every word of a message, the other argument's name included ------
    case("event_next_states-degrees-batch-mismatch", VE,
         r"^degrees: expected leading \(batch\) axes that broadcast with those of events, "
         r"got \(2,\) and \(3,\)$", event_next_states, S0, [EV] * 3, [D] * 2),
    case("event_next_states-state-batch-mismatch", VE,
         r"^state: expected leading \(batch\) axes that broadcast with those of events, "
         r"got \(2,\) and \(3,\)$", event_next_states, [S0] * 2, [EV] * 3),
    # degrees (2, 1, E) give the batch (2, 1), with which a state batch (3, 1) cannot broadcast
    case("event_next_states-state-against-degrees-batch", VE,
         r"^state: expected leading \(batch\) axes that broadcast with those of events, "
         r"got \(3, 1\) and \(2, 1\)$",
         event_next_states, np.full((3, 1, 3), 0.5), EV, np.full((2, 1, 3), 0.8)),
    case("observability-L-batch-mismatch", VE,
         r"^L: expected leading \(batch\) axes that broadcast with those of event_states, "
         r"got \(2,\) and \(3,\)$", observability, np.full((3, 3, 3), 0.5), np.zeros((2, 3, 3))),
    case("controllability-next_state-batch-mismatch", VE,
         r"^next_state: expected leading \(batch\) axes that broadcast with those of state, "
         r"got \(3,\) and \(2,\)$", controllability, [S0] * 2, [S0] * 3, W),
    case("controllability-W-batch-mismatch", VE,
         r"^W: expected leading \(batch\) axes that broadcast with those of state and "
         r"next_state, got \(3,\) and \(2,\)$", controllability, [S0] * 2, [S0] * 2, [W] * 3),
    case("controllability-W-2x3", VE, r"^W: expected square N×N matrices, got shape \(2, 3\)$",
         controllability, S0, S1, [[0, 0, 1], [0, 0, 0]]),
    case("FuzzyAutomaton-events-a-batch", VE,
         r"^events: expected 3 dimensions, got shape \(1, 3, 3, 3\)$", FuzzyAutomaton, [EV], S0),
    # two bad arguments: the first in the signature's order is named
    case("FuzzyAutomaton-events-not-square-and-initial_state-bad", VE,
         r"^events: expected square N×N matrices, got shape \(3, 3, 2\)$",
         FuzzyAutomaton, [[[0.1, 0.2]] * 3] * 3, [2.0, 0, 0]),
    case("FuzzyAutomaton-initial_state-a-batch", VE,
         r"^initial_state: expected 1 dimensions, got shape \(2, 3\)$", FuzzyAutomaton, EV,
         [S0] * 2),
    case("FuzzyAutomaton-initial_state-too-short-whole", VE,
         r"^initial_state: expected 3 components to match the 3×3 events, got 2$",
         FuzzyAutomaton, EV, S0[:2]),
    case("FuzzyAutomaton-degrees-a-batch", VE,
         r"^degrees: expected 1 dimensions, got shape \(2, 3\)$", FuzzyAutomaton, EV, S0, [D] * 2),
    case("FuzzyAutomaton-degrees-above-1", VE,
         r"^degrees: expected values in \[0, 1\], got 2.0 at index \(1,\)$",
         FuzzyAutomaton, EV, S0, [0.8, 2, 0.8]),
    case("PiecewiseLinear-xs-bool", TE, r"^xs: expected finite numbers, got True$",
         PiecewiseLinear, (True, 2.0), (0, 1)),
    case("PiecewiseLinear-xs-int-beyond-floats", TE,
         "^xs: expected finite numbers, got " + str(10**400) + "$",
         PiecewiseLinear, (0, 10**400), (0, 1)),
    case("PiecewiseLinear-ys-not-a-tuple", TE, r"^ys: expected a tuple of finite numbers, got int$",
         PiecewiseLinear, (0, 1), 5),
    case("PiecewiseLinear-xs-repeated", VE, r"^xs: expected increasing breakpoints, got \(0, 0\)$",
         PiecewiseLinear, (0, 0), (0, 1)),
    case("PiecewiseLinear-z-sympy-symbol", TE,
         r"^z: expected a reading or an array of readings, got Symbol x$",
         triangle(0, 1, 2), sympy.Symbol("x")),
    case("partition-hi-string", TE, r"^hi: expected a number, got str '1'$", partition, 0, "1", 3),
    case("partition-overlap-string", TE, r"^overlap: expected a number, got str 'x'$",
         partition, 0, 1, 3, overlap="x"),
    case("partition-overlap-nan", VE, r"^overlap: expected a number in \[0, 1\), got nan$",
         partition, 0, 1, 3, overlap=NAN),
    case("partition-overlap-1", VE, r"^overlap: expected a number in \[0, 1\), got 1$",
         partition, 0, 1, 3, overlap=1),
    case("arbitrate-priorities-nan", VE,
         r"^priorities: expected 3 distinct priorities, got nan at index \(2,\)$",
         arbitrate, PRED, [1, 2, NAN], ANG5, 5),
    case("deactivating_events-predicted-2d", VE,
         r"^predicted: expected 1 dimensions, got shape \(1, 3\)$",
         deactivating_events, G, [[0.1, 0.2, 0.3]]),
    case("decide-state-a-string", TE,
         r"^state: expected a ModulatorState \(from initial_state or the previous Decision\), "
         r"got str$", decide, MOD, "MS", Z, ANG),
    case("decide-state-sensors-not-a-sequence", VE,
         r"^state: expected the state of this modulator \(sensor states of shapes \[\(2, 3\), "
         r"\(2, 3\), \(2, 3\)\], behaviour states \(3, 3\)\), got None and \(3, 3\)$",
         decide, MOD, ModulatorState(5, MS.behaviors), Z, ANG),
    case("decide-state-behaviors-too-few", VE,
         r"^state: expected the state of this modulator \(sensor states of shapes \[\(2, 3\), "
         r"\(2, 3\), \(2, 3\)\], behaviour states \(3, 3\)\), got \[\(2, 3\), \(2, 3\), \(2, 3\)\] "
         r"and \(2, 3\)$", decide, MOD, ModulatorState(MS.sensors, MS.behaviors[:2]), Z, ANG),
    case("decide-readings-an-int", TE,
         r"^readings: expected one list per behaviour \(3\), got int$", decide, MOD, MS, 5, ANG),
    case("defuzzify-above-1", VE, r"^state: expected values in \[0, 1\], got 1.5 at index \(0,\)$",
         defuzzify, [1.5, 0, 0]),
    case("SensorFDES-L-a-stack", VE, r"^L: expected 2 dimensions, got shape \(1, 3, 3\)$",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], L=[[[0, 0.4, 0.8], [0.4, 0, 0.4], [0.8, 0.4, 0]]]),
    case("Behavior-structure-two-events-on-three-states", VE,
         r"^structure: F_i has one event per state \(E = N = 3\), got E = 2$",
         Behavior, "B", 1, (SENSOR,), from_edges(3, [(0, 0, 0), (1, 1, 1)]), [0.1, 0.9, 0.1]),
    case("SensorFDES-mfs-one-per-state-not-per-event", VE,
         r"^mfs: expected one membership function per event \(2\), got 3$",
         SensorFDES, from_edges(3, [(0, 0, 0), (1, 1, 1)]), MFS, [0.1, 0.9, 0.1]),
    case("SensorFDES-degrees-2d", VE, r"^degrees: expected 1 dimensions, got shape \(1, 3\)$",
         SensorFDES, G, MFS, [0.1, 0.9, 0.1], degrees=[[0.8] * 3]),
    case("decide-modulator-a-string", TE, r"^modulator: expected a Modulator, got str$",
         decide, "MOD", MS, Z, ANG),
    case("Modulator-delta-negative-after-zero-and-a-half", VE,
         r"^delta: expected angles ≥ 0 in degrees, got -5.0$",
         Modulator, MOD.behaviors, delta=[[0.0, 0.5, -5.0], [0.0] * 3, [0.0] * 3]),
    case("SensorFDES-degrees-one-per-state-not-per-event", VE,
         r"^degrees: expected one per event \(2\), got 3$",
         SensorFDES, from_edges(3, [(0, 0, 0), (1, 1, 1)]), (triangle(0, 0, 1), triangle(0, 1, 1)),
         [0.1, 0.9, 0.1], degrees=[0.8] * 3),
    case("decide-angles-an-array-of-four", VE,
         r"^angles: expected 3 finite angles in degrees, got shape \(4,\)$",
         decide, MOD, MS, Z, np.array([0.0, 10.0, 90.0, 5.0])),
    case("DecisionTree-empty", VE,
         r"^labels, children, done: expected the same number \(≥ 1\) of each, got 0, 0, 0$",
         DecisionTree, "t", (), (), ()),
]


@pytest.mark.filterwarnings("ignore::numpy.exceptions.ComplexWarning")  # reading-complex-array
@pytest.mark.parametrize("f, args, kwargs, exc, match", CASES)
def test_bad_input_gets_a_named_error(f, args, kwargs, exc, match):
    with pytest.raises(exc, match=match) as info:
        f(*args, **kwargs)
    assert isinstance(info.value, FDESError)
    assert "\n" not in str(info.value)


# --- edge cases get a defined answer ------------------------------------------------------------

def test_all_zero_state_steps_to_zero_observable_and_controllable():
    # §4.3.1 conventions (automaton module docstring): nothing is possible, so nothing is
    # inconsistent (O = 1) and no undesired transition can happen (C = 1).
    r = step([0, 0, 0], EV, D, L=L, W=W)
    assert r.next_state.tolist() == [0, 0, 0]
    assert r.event_next_states.tolist() == [[0, 0, 0]] * 3
    assert r.observability == 1
    assert r.controllability == 1


def test_all_zero_state_exact():
    r = step(fuzzy_array([0, 0, 0], "s", exact=True), EV, D, L=L, W=W)
    assert r.observability == 1 and r.controllability == 1
    assert all(v == 0 for v in r.next_state)


def test_all_zero_event_states_are_observable():
    assert observability(np.zeros((3, 3)), L) == 1
    assert observability(np.zeros((2, 3, 3)), L).tolist() == [1, 1]  # a batch


def test_zero_next_state_is_controllable():
    assert controllability(S0, [0, 0, 0], W) == 1
    assert controllability([0, 0, 0], S1, W) == 1


def test_zero_events_give_zero_next_state():
    assert next_state(S0, np.zeros((3, 3, 3))).tolist() == [0, 0, 0]


def test_one_state():
    # N = 1: the only transition is the self-loop; with d = 0.5 the unobservable closure I
    # dominates (max(0.5 · 0.8, 0.5 · 1) = 0.5). L = [[0]], W = [[0]]: O = C = 1.
    r = step([0.5], [[[0.8]]], [0.5], L=[[0]], W=[[0]])
    assert r.next_state.tolist() == pytest.approx([0.25])
    assert r.observability == 1 and r.controllability == 1
    assert step([0.5], [[[0.8]]], W=[[1]]).controllability == pytest.approx(0.8)  # 1 − 0.5·0.4
    assert patterns(reach_structure(1)).tolist() == [[[True]]]
    assert inconsistency_matrix([]).tolist() == [[0]]
    assert undesired_transitions(reach_structure(1)).tolist() == [[0]]
    assert float(defuzzify(np.array([0.3]))) == 1.0  # documented: N = 1 is full activity
    assert FuzzyAutomaton([[[0.5]]], [1.0]).run(2)[:, 0].tolist() == pytest.approx([1, 0.5, 0.25])


def test_one_event():
    # E = 1: the next state is the event's next state; Example 1's α¹ with d = 0.5 (eq. 4.8).
    r = step(S0, [EV[0]], [0.5], L=L, W=W)
    assert r.event_next_states.shape == (1, 3)
    assert r.next_state.tolist() == pytest.approx([0.315, 0.35, 0.1])
    assert r.next_state.tolist() == r.event_next_states[0].tolist()
    assert 0 <= r.observability <= 1 and 0 <= r.controllability <= 1
    assert patterns(from_edges(2, [(0, 1, 0)])).shape == (1, 2, 2)


def test_run_zero_steps_is_the_initial_state():
    assert FuzzyAutomaton(EV, S0).run(0).tolist() == [S0]


def test_crisp_all_zero_stays_zero():
    assert crisp([0, 0, 0]).tolist() == [0, 0, 0]


def test_readings_beyond_the_breakpoints_take_the_shoulders():
    assert F(-1e300) == 0 and F(1e300) == 0
    assert triangle(0, 0, 1)(-5) == 1


@pytest.mark.parametrize("f, args", [
    pytest.param(reach_structure, (np.int64(3),), id="reach_structure"),
    pytest.param(from_edges, (np.int64(2), [(np.int64(0), np.int64(1), np.int64(0))]),
                 id="from_edges"),
    pytest.param(FuzzyAutomaton(EV, S0).run, (np.int64(2),), id="run"),
    pytest.param(partition, (0, 1, np.int64(3)), id="partition"),
])
def test_numpy_integers_are_accepted_as_counts(f, args):
    f(*args)
