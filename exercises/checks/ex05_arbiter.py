"""Checks for exercise 5: the Arbiter's Steps 1–5 (§4.4, eq. 4.1, 4.14–4.16)."""

import numpy as np

from fdes_theory.behavior import arbitrate, defuzzify, weighted_action
from fdes_theory.classroom import expect_close, expect_equal

PREDICTED = np.array([[0.3, 0.5, 0.2], [0.1, 0.3, 0.6], [0.2, 0.2, 0.7]])
ANGLES = [30.0, 80.0, 70.0]
EXECUTED = np.array([[0.45, 0.2, 0.05], PREDICTED[1], PREDICTED[2]])


def checks(ns):
    win, coop = arbitrate(PREDICTED, [1, 2, 3], ANGLES, 15.0)
    outside = [i for i in range(3) if not coop[i]]
    beta = defuzzify(EXECUTED)
    mag, ang = weighted_action(beta, np.ones(3), ANGLES)
    deact = (PREDICTED[outside[0]].max(), PREDICTED[outside[0]].min())
    return [
        expect_equal(ns, "winner", int(win) + 1,
                     hint="Step 1 looks at where each vector peaks; only then does "
                          "priority decide among the behaviours in the highest state."),
        expect_equal(ns, "cooperative", {i + 1 for i in range(3) if coop[i]},
                     hint="compare each action angle with the winner's: within δ = 15° "
                          "cooperates; include the winner itself."),
        expect_close(ns, "deactivating", deact, tol=1e-9,
                     hint="eq. 4.14–4.15: event 1 gets the largest component of the "
                          "non-cooperative behaviour's predicted state, the others the smallest."),
        expect_close(ns, "beta", beta, tol=1e-6,
                     hint="the levels of three states are 0, 0.5 and 1; divide by the sum "
                          "of the components."),
        expect_close(ns, "magnitude", mag, tol=1e-4,
                     hint="add the vectors β_i·(cos θ_i, sin θ_i)."),
        expect_close(ns, "direction", ang, tol=1e-3, hint="in degrees, from atan2."),
    ]
