"""Checks for exercise 13: activation and deactivation times of Fig. 7.5's FDESs (§7.4.2)."""

import numpy as np

from fdes_theory.automaton import next_state
from fdes_theory.classroom import expect_equal
from fdes_theory.structure import event_matrices, reach_structure, response_delays

UPS = {"F_i1": 4, "F_i3": 3, "F_i4": 2, "F_i5": 1}


def _cycles(g, poss, target, s):
    ev = event_matrices(g, poss)
    for k in range(1, 21):
        s = next_state(s, ev)
        if int(np.argmax(s)) == target:
            return k
    return None


def checks(ns):
    s0, top = np.array([0.9, 0.1, 0.1, 0.1, 0.1]), np.array([0, 0, 0, 0, 1.0])
    up = {n: _cycles(reach_structure(5, up=u), [0, 0, 0, 0, 1], 4, s0) for n, u in UPS.items()}
    down = {n: _cycles(reach_structure(5, up=u), [1, 0, 0, 0, 0], 0, top) for n, u in UPS.items()}
    # the fuzzy counts agree with the crisp structure's delays here
    assert all((up[n], down[n]) == response_delays(reach_structure(5, up=u))
               for n, u in UPS.items())
    return [
        expect_equal(ns, "cycles_up", up,
                     hint="F_i1 reaches state 5 from state 1 in one jump; F_i5 climbs one "
                          "state per cycle."),
        expect_equal(ns, "cycles_down", down,
                     hint="every structure of Fig. 7.5 steps down one state at a time."),
        expect_equal(ns, "fastest", min(up, key=up.get)),
    ]
