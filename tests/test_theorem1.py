"""Theorem 1 and the Action-execution step (§4.4), against a computation by hand.

The executed state of every behaviour is recomputed here from the definitions,
independently of the library's matrices: from the transitions F_i's structure
allows (its boolean patterns), its current state, and one possibility per event, as
eq. 4.4–4.5 with the event matrices of eq. 4.12 (a transition of event e has the
possibility of e). The possibilities are γ_i (eq. 4.13; crisp under the DES
coordinator, eq. 4.17) for a cooperative behaviour, Σ̃_i = Σ_i (Theorem 1),
and those of eq. 4.14–4.15 for the others. Theorem 1 itself is then a
consequence that the test checks, not the expression it computes.
"""

import networkx as nx
import numpy as np
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from fdes_theory import strategies as fst
from fdes_theory.behavior import (
    Behavior,
    Modulator,
    SensorFDES,
    arbitration,
    decide,
    des,
    initial_state,
)
from fdes_theory.membership import partition
from fdes_theory.structure import patterns, reach_structure, undesired_transitions


def by_hand(structure, state, possibilities):
    """ṡ[m] = max over the transitions k → m of event e of s[k]·γ^e (eq. 4.4, 4.5, 4.12)."""
    p = patterns(structure) if isinstance(structure, nx.Graph) else np.asarray(structure)
    out = [0 * state[0]] * len(state)
    for e, k, m in zip(*np.nonzero(p)):
        out[m] = max(out[m], state[k] * possibilities[e])
    return np.array(out, dtype=object if isinstance(out[0], sympy.Basic) else float)


def one_hot(gamma):
    """Eq. 4.17: only the most possible event (the lowest of equals) fires, with 1."""
    out = np.array([0 * g for g in gamma])
    if max(gamma) > 0:
        out[int(np.argmax(gamma))] = 1 + 0 * gamma[0]
    return out


def check_cycles(mod, inputs):
    """Decide on each (readings, angles) in turn and check every behaviour's states."""
    state = initial_state(mod)
    for z, angles in inputs:
        d = decide(mod, state, z, angles)
        assert d.cooperative[d.winner]
        for i, b in enumerate(mod.behaviors):
            s = state.behaviors[i]
            gamma = one_hot(d.gamma[i]) if mod.crisp else d.gamma[i]
            predicted = by_hand(b.structure, s, gamma)               # Prediction, Σ_i
            assert close(d.predicted[i], predicted)
            if d.cooperative[i]:
                own = gamma                                          # Σ̃_i = Σ_i
            else:                                                    # eq. 4.14, 4.15
                p = d.predicted[i]
                own = [p.max()] + [p.min()] * (len(gamma) - 1)
            executed = by_hand(b.structure, s, own)
            assert close(d.executed[i], executed)
            if d.cooperative[i]:                                     # Theorem 1
                assert close(d.executed[i], predicted)
        state = d.state


def close(x, y):
    if x.dtype == object:  # exact: equal
        return (x == y).all()
    return np.allclose(x, y, rtol=0, atol=1e-12)


KINDS = {"fdes": lambda m: m, "des": des, "arbitration": arbitration}


@settings(max_examples=40)
@given(fst.modulators(), st.data(), st.sampled_from(sorted(KINDS)))
def test_executed_states_follow_the_action_execution_step(mod, data, kind):
    mod = KINDS[kind](mod)
    check_cycles(mod, [data.draw(fst.readings(mod)) for _ in range(3)])


def exact_modulator(lam):
    R = sympy.Rational
    g, up = reach_structure(3), reach_structure(3, up=2)
    mfs = partition(R(0), R(1), 3, overlap=lam)
    s0 = [R(1, 10), R(9, 10), R(1, 10)]
    sensors = (SensorFDES(g, mfs, s0, degrees=[R(4, 5)] * 3),
               SensorFDES(up, mfs[::-1], [R(1, 2), R(1, 4), R(1)], degrees=[R(1, 2)] * 3))
    W = undesired_transitions(g).astype(int).astype(object)
    bs = [Behavior(f"B{i}", i, sensors, (g, up, g)[i - 1], s0, W=W) for i in (1, 2, 3)]
    return Modulator(tuple(bs), delta=15)


READING = st.integers(0, 20).map(lambda k: sympy.Rational(k, 20))


@settings(max_examples=15)
@given(fst.overlaps(exact=True), st.sampled_from(sorted(KINDS)),
       st.lists(st.tuples(st.lists(st.tuples(READING, READING), min_size=3, max_size=3),
                          st.lists(st.sampled_from([0, 10, 30, 90]), min_size=3, max_size=3)),
                min_size=1, max_size=3))
def test_exact_executed_states_follow_the_action_execution_step(lam, kind, inputs):
    # The same, in exact arithmetic (the behaviour-by-behaviour form of decide): equality.
    check_cycles(KINDS[kind](exact_modulator(lam)), inputs)
