"""Checks for exercise 6: a structure with a required activation delay (§5.9, Assumption 4)."""

import networkx as nx

from fdes_theory.classroom import expect, expect_equal, expect_instance
from fdes_theory.errors import FDESError
from fdes_theory.structure import patterns, response_delays, satisfies_assumption4


def checks(ns):
    wrong = expect_instance(ns, "g", nx.MultiDiGraph, "a structure (a networkx MultiDiGraph "
                            "from from_edges or reach_structure)")
    if wrong:
        return [wrong]
    g = ns["g"]
    try:
        shape = patterns(g).shape
        delays = response_delays(g)
    except FDESError as exc:
        return [expect("g", False, passed="", failed=f"your structure is not usable: {exc}")]
    out = [expect("size", shape[:2] == (5, 5), passed="5 states and 5 events: correct.",
                  failed=f"expected 5 events over 5 states, got {shape[0]} events over "
                         f"{shape[1]} states."),
           expect("activation", delays[0] == 2,
                  passed="activation (state 1 → 5 under event 5) takes 2 cycles: correct.",
                  failed=f"activation should take exactly 2 cycles, yours takes {delays[0]}.",
                  hint="from each state, event 5 may jump up two states at most."),
           expect("deactivation", delays[1] == 4,
                  passed="deactivation (state 5 → 1 under event 1) takes 4 cycles: correct.",
                  failed=f"deactivation should take exactly 4 cycles, yours takes "
                         f"{delays[1]}.", hint="going down, one state per cycle."),
           expect("assumption 4", satisfies_assumption4(g),
                  passed="Assumption 4 holds: repeating event e ends in state e.",
                  failed="Assumption 4 fails: some event, repeated, does not end in its own "
                         "state from every start.",
                  hint="every event e must have a path towards state e from every state, "
                       "and state e must stay in e under e.")]
    out.append(expect_equal(ns, "reachable_from_1", {m + 1 for n, m in g.edges() if n == 0},
                            hint="read the edges leaving state 1 (node 0), any event, "
                                 "numbered from 1."))
    return out
