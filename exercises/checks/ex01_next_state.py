"""Checks for exercise 1: one max-product transition (§4.3.1, eq. 4.2–4.5)."""

import numpy as np

from fdes_theory.automaton import event_next_states
from fdes_theory.classroom import expect_close, expect_equal
from fdes_theory.structure import event_matrices, reach_structure

STATE = np.array([0.2, 0.8, 0.5])
EVENTS = event_matrices(reach_structure(3), [0.6, 0.4, 0.9])


def checks(ns):
    per_event = event_next_states(STATE, EVENTS)
    nxt = per_event.max(axis=0)
    return [
        expect_close(ns, "alpha1", EVENTS[0], tol=1e-9,
                     hint="from state 1 and 2 event 1 leads to state 1; from state 3 it can "
                          "only move one step, to state 2 (Fig. 5.3)."),
        expect_close(ns, "event_states", per_event, tol=1e-6,
                     hint="component m of s∘α is max over n of s[n]·α[n, m] "
                          "(a product, then a maximum over the rows)."),
        expect_close(ns, "next_state", nxt, tol=1e-6,
                     hint="eq. 4.5 takes the element-wise maximum over the events."),
        expect_equal(ns, "most_active", int(np.argmax(nxt)) + 1,
                     hint="states are numbered 1, 2, 3 as in the thesis, not from 0."),
    ]
