"""Checks for exercise 2: unobservable events (§4.3.1, eq. 4.6–4.8)."""

import numpy as np

from fdes_theory.algebra import unobservable
from fdes_theory.automaton import event_next_states
from fdes_theory.classroom import expect_close, expect_equal
from fdes_theory.structure import event_matrices, reach_structure

STATE = np.array([0.2, 0.8, 0.5])
EVENTS = event_matrices(reach_structure(3), [0.6, 0.4, 0.9])


def checks(ns):
    per_event = event_next_states(STATE, EVENTS, [0.7] * 3)
    nxt = per_event.max(axis=0)
    full = event_next_states(STATE, EVENTS).max(axis=0).max()
    larger = "d=0.7" if nxt.max() > full else ("d=1" if nxt.max() < full else "equal")
    return [
        expect_close(ns, "alpha1_unobs", unobservable(EVENTS[0]), tol=1e-9,
                     hint="the identity is part of the union (the event may not have "
                          "occurred), and powers use max-min, not max-product."),
        expect_close(ns, "event_states", per_event, tol=1e-6,
                     hint="weight the event by d = 0.7 and its unobservable form by "
                          "1 - d = 0.3, take the element-wise maximum, then compose."),
        expect_close(ns, "next_state", nxt, tol=1e-6, hint="eq. 4.5: maximum over events."),
        expect_equal(ns, "larger", larger,
                     hint="compare next_state.max() with the largest component of "
                          "Exercise 1's next state."),
    ]
