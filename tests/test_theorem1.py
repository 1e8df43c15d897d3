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
from hypothesis import given, settings
from hypothesis import strategies as st

from fdes_theory import strategies as fst
from fdes_theory.behavior import arbitration, decide, des, initial_state
from fdes_theory.structure import patterns


def by_hand(structure, state, possibilities):
    """ṡ[m] = max over the transitions k → m of event e of s[k]·γ^e (eq. 4.4, 4.5, 4.12)."""
    p = patterns(structure) if isinstance(structure, nx.Graph) else np.asarray(structure)
    out = [0.0] * len(state)
    for e, k, m in zip(*np.nonzero(p)):
        out[m] = max(out[m], float(state[k]) * float(possibilities[e]))
    return np.array(out)


def one_hot(gamma):
    """Eq. 4.17: only the most possible event (the lowest of equals) fires, with 1."""
    out = np.zeros(len(gamma))
    if max(gamma) > 0:
        out[int(np.argmax(gamma))] = 1.0
    return out


@settings(max_examples=40)
@given(fst.modulators(), st.data(), st.sampled_from(["fdes", "des", "arbitration"]))
def test_executed_states_follow_the_action_execution_step(mod, data, kind):
    mod = {"fdes": mod, "des": des(mod), "arbitration": arbitration(mod)}[kind]
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod))
        d = decide(mod, state, z, angles)
        assert d.cooperative[d.winner]
        for i, b in enumerate(mod.behaviors):
            s = state.behaviors[i]
            gamma = one_hot(d.gamma[i]) if mod.crisp else d.gamma[i]
            predicted = by_hand(b.structure, s, gamma)               # Prediction, Σ_i
            assert np.allclose(d.predicted[i], predicted, rtol=0, atol=1e-12)
            if d.cooperative[i]:
                own = gamma                                          # Σ̃_i = Σ_i
            else:                                                    # eq. 4.14, 4.15
                p = d.predicted[i]
                own = [p.max()] + [p.min()] * (len(gamma) - 1)
            executed = by_hand(b.structure, s, own)
            assert np.allclose(d.executed[i], executed, rtol=0, atol=1e-12)
            if d.cooperative[i]:                                     # Theorem 1
                assert np.allclose(d.executed[i], predicted, rtol=0, atol=1e-12)
        state = d.state
