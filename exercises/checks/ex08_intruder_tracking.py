"""Checks for exercise 8: a new behaviour with fast activation (§5.9, Fig. 5.18)."""

import dataclasses

import numpy as np

from fdes_theory.behavior import Behavior, Modulator, decide, initial_state
from fdes_theory.classroom import expect, expect_equal, expect_instance
from fdes_theory.structure import from_patterns, reach_structure, response_delays

READINGS = [5000.0] * 6 + [300.0] * 6 + [5000.0] * 6


def _activity(b):
    mod = Modulator((b,))
    state, out = initial_state(mod), []
    for z in READINGS:
        d = decide(mod, state, [[z]], [0.0])
        state = d.state
        out.append(float(d.beta[0]))
    return np.array(out)


def _cycles(beta):
    hit = beta[6:] >= 0.75
    return int(np.argmax(hit)) + 1 if hit.any() else None


def checks(ns):
    wrong = expect_instance(ns, "intruder", Behavior, "a Behavior")
    if wrong:
        return [wrong]
    b = ns["intruder"]
    out = [expect("shape", b.n_states == 5 and len(b.sensors) == 1,
                  passed="5 states, one sensor FDES: correct.",
                  failed=f"expected 5 states and one sensor, got {b.n_states} states and "
                         f"{len(b.sensors)} sensors.")]
    if b.n_states != 5 or len(b.sensors) != 1:
        return out
    delays = response_delays(from_patterns(b.structure))
    out.append(expect("structure", delays == (1, 4),
                      passed="F_i activates in 1 cycle and deactivates in 4 (Fig. 5.18(b)).",
                      failed=f"F_i should activate in 1 cycle and deactivate in 4, yours takes "
                             f"{delays}.", hint="reach_structure(5, up=4)."))
    beta = _activity(b)
    out.append(expect("far", beta[5] <= 0.1,
                      passed=f"far intruder: β = {beta[5]:.3f} after 6 cycles (low): correct.",
                      failed=f"with the intruder far away β should fall to 0.1 or less within "
                             f"6 cycles; yours is {beta[5]:.3f}.",
                      hint="far (5000 mm) must make event 1 (lowest state) possible: reverse "
                           "the partition so that its first function is 'far'."))
    out.append(expect("close", beta[6] >= 0.75,
                      passed=f"close intruder: β = {beta[6]:.3f} on the first cycle: correct.",
                      failed=f"β should reach 0.75 on the first cycle with the intruder close; "
                             f"yours is {beta[6]:.3f} (then {np.round(beta[7:9], 3).tolist()}).",
                      hint="the sensor FDES needs the fast structure too."))
    out.append(expect("smooth", beta[12] >= 0.5,
                      passed=f"intruder gone: β = {beta[12]:.3f} one cycle later (smooth).",
                      failed=f"one cycle after the intruder leaves β should still be ≥ 0.5 "
                             f"(smooth deactivation); yours is {beta[12]:.3f}."))
    slow_g = reach_structure(5)
    slow = dataclasses.replace(
        b, structure=slow_g,
        sensors=tuple(dataclasses.replace(s, structure=slow_g) for s in b.sensors))
    out.append(expect_equal(ns, "cycles_fast", _cycles(beta),
                            hint="count from 1 = the first cycle with the intruder close."))
    out.append(expect_equal(ns, "cycles_slow", _cycles(_activity(slow)),
                            hint="replace the structure of both FDESs by reach_structure(5)."))
    return out
