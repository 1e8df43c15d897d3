"""Checks for exercise 3: O and C of one transition (§4.3.1, eq. 4.9, 4.10; §4.5.4)."""

import numpy as np

from fdes_theory.automaton import step
from fdes_theory.classroom import expect_close
from fdes_theory.structure import event_matrices, reach_structure, undesired_transitions

STATE = np.array([0.2, 0.8, 0.5])
G = reach_structure(3)
EVENTS = event_matrices(G, [0.6, 0.4, 0.9])
L = np.array([[0, 0.4, 0.8], [0.4, 0, 0.4], [0.8, 0.4, 0]])


def checks(ns):
    W = undesired_transitions(G)
    r = step(STATE, EVENTS, [0.8] * 3, L=L, W=W)
    return [
        expect_close(ns, "W", W, hint="in Fig. 5.3 a state moves at most one step: "
                                      "only 1 → 3 and 3 → 1 are missing."),
        expect_close(ns, "O", r.observability, tol=1e-6,
                     hint="numerator and denominator are sums over the three events of "
                          "max over n, m of s[n]·M[n, m]·s[m], with M = L and M = all ones."),
        expect_close(ns, "C", r.controllability, tol=1e-6,
                     hint="use the current state on the left and the overall next state "
                          "on the right: max over n, m of s[n]·W[n, m]·ṡ[m]."),
    ]
