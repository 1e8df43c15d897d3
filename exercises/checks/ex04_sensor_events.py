"""Checks for exercise 4: F_ij events from readings, γ_i, F_i's prediction (§4.3.2–4.3.3)."""

import numpy as np

from fdes_theory.automaton import next_state
from fdes_theory.behavior import combine_outputs
from fdes_theory.classroom import expect_close
from fdes_theory.membership import memberships, partition
from fdes_theory.structure import event_matrices, reach_structure

G = reach_structure(3)
SENSOR_STATES = np.array([[0.3, 0.6, 0.4], [0.5, 0.5, 0.2]])


def checks(ns):
    poss = np.array([memberships(partition(0.0, 2000.0, 3)[::-1], 600.0),
                     memberships(partition(0.0, 700.0, 3), 500.0)])
    outs = np.array([next_state(s, event_matrices(G, p)) for s, p in zip(SENSOR_STATES, poss)])
    gamma = combine_outputs(outs, "mean")
    pred = next_state(np.array([0.2, 0.4, 0.9]), event_matrices(G, gamma))
    return [
        expect_close(ns, "possibilities", poss, tol=1e-6,
                     hint="distance_mfs is reversed: its first function is 'far'; "
                          "evaluate each function at the reading, f(z1)."),
        expect_close(ns, "sensor_outputs", outs, tol=1e-6,
                     hint="each F_ij steps from its own current state with its own events."),
        expect_close(ns, "gamma", gamma, tol=1e-6,
                     hint="eq. 4.13 as Example 4 computes it: the mean over the two sensors."),
        expect_close(ns, "predicted", pred, tol=1e-6,
                     hint="F_i has the structure of Fig. 5.3 and event possibilities γ_i."),
    ]
