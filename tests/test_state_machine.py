"""The vectorised automaton, stepped as a batch, against the loop-by-loop model.

A hypothesis state machine keeps K automata of N states side by side: the fast
code steps them as one (K, N) array against (K, E, N, N) events, the model
steps each with plain Python loops (eq. 4.4–4.10, tests/reference.py).
"""

import numpy as np
import reference as ref
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, precondition, rule

from fdes_theory import strategies as fst
from fdes_theory.automaton import controllability, event_next_states, observability

K, E = 3, 2


class BatchAgainstLoops(RuleBasedStateMachine):
    @initialize(n=st.integers(1, 4), data=st.data())
    def setup(self, n, data):
        self.n = n
        self.states = data.draw(fst.fuzzy_arrays((K, n)))
        self.model = [list(map(float, s)) for s in self.states]
        self.events = data.draw(fst.event_matrices(n, E).map(lambda a: np.stack([a] * K)))
        self.degrees = None
        self.L = data.draw(fst.inconsistency_matrices(n))
        self.W = data.draw(fst.fuzzy_arrays((n, n)))
        self.last = None

    @rule(data=st.data())
    def new_events(self, data):
        self.events = data.draw(fst.fuzzy_arrays((K, E, self.n, self.n)))

    @rule(data=st.data(), observable=st.booleans())
    def new_degrees(self, data, observable):
        self.degrees = data.draw(fst.fuzzy_arrays((K, E))) if observable else None

    @rule(k=st.integers(0, K - 1), data=st.data())
    def reset_one(self, k, data):
        s = data.draw(fst.fuzzy_arrays((self.n,)))
        self.states = self.states.copy()  # the last step's arrays stay as they were
        self.states[k] = s
        self.model[k] = list(map(float, s))

    @rule()
    def step(self):
        per = event_next_states(self.states, self.events, self.degrees)
        new = per.max(axis=-2)
        self.last = (self.states, per, new)
        results = []
        for k in range(K):
            d = None if self.degrees is None else self.degrees[k].tolist()
            nxt, per_k = ref.step(self.model[k], self.events[k].tolist(), d)
            results.append((self.model[k], per_k, nxt))
            self.model[k] = nxt
        self.last_model = results
        self.states = new

    @invariant()
    def same_states(self):
        if hasattr(self, "model"):
            assert np.allclose(self.states, self.model, atol=1e-12, rtol=0)
            assert ((0 <= self.states) & (self.states <= 1)).all()

    @precondition(lambda self: getattr(self, "last", None) is not None)
    @invariant()
    def same_measures(self):
        prev, per, new = self.last
        O = observability(per, self.L)
        C = controllability(prev, new, self.W)
        for k, (s, per_k, nxt) in enumerate(self.last_model):
            assert abs(O[k] - ref.observability(per_k, self.L.tolist())) < 1e-9
            assert abs(C[k] - ref.controllability(s, nxt, self.W.tolist())) < 1e-12


BatchAgainstLoops.TestCase.settings = settings(max_examples=40, stateful_step_count=12,
                                               deadline=None)
TestBatchAgainstLoops = BatchAgainstLoops.TestCase
