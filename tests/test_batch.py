"""The batched engine (fdes_theory.batch) against the general formulas of §4.3.1.

Each exact shortcut of the engine is a law checked on random structures: the
results must be the same numbers as the general path (eq. 4.4–4.8 with
event_matrices of eq. 4.11–4.12), not merely close.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from fdes_theory import strategies as fst
from fdes_theory.algebra import fuzzy_or, identity_like, unobservable
from fdes_theory.automaton import event_next_states, next_state, normalize
from fdes_theory.batch import BatchFDES
from fdes_theory.errors import FDESValueError
from fdes_theory.structure import event_matrices, patterns, reach_structure
from fdes_theory.textbook import EXAMPLE1


@st.composite
def batches(draw, *, degrees=True, max_batch=6):
    """(structure, states (B, N), possibilities (B, E), degrees (B, E) or (E,) or None)."""
    g = draw(fst.structures(max_states=5, max_events=4))
    p = patterns(g)
    e, n = p.shape[0], p.shape[-1]
    b = draw(st.integers(1, max_batch))
    s = draw(fst.fuzzy_arrays((b, n)))
    c = draw(fst.fuzzy_arrays((b, e)))
    d = None
    if degrees:
        d = draw(st.one_of(fst.fuzzy_arrays((b, e)), fst.fuzzy_arrays((e,)),
                           st.none()))
    return g, s, c, d


def general(g, s, c, d, *, per_event=False):
    """eq. 4.8 (or 4.4 when d is None) by the general path, batch by broadcasting."""
    events = event_matrices(g, c)                          # (B, E, N, N), eq. 4.11–4.12
    if d is not None:
        d = np.broadcast_to(d, c.shape)
    return (event_next_states if per_event else next_state)(s, events, d)


@given(fst.structures(max_states=5, max_events=4), fst.fuzzy_values())
def test_unobservable_form_of_a_patterned_event_is_identity_or_c_on_the_paths(g, c):
    # Shortcut 1, eq. 4.6: unobservable(c·P) = I ∪ c·R, R where P's paths lead.
    p = patterns(g).astype(float)
    r = (unobservable(p) > 0).astype(float)
    alpha = event_matrices(g, np.full(p.shape[0], c))
    assert np.array_equal(unobservable(alpha), fuzzy_or(identity_like(p), c * r))


@given(batches())
def test_next_state_is_the_general_formula_exactly(data):
    # eq. 4.5 over eq. 4.8: the shortcuts reorder float operations only where exact.
    g, s, c, d = data
    assert np.array_equal(BatchFDES(g).next_state(s, c, d), general(g, s, c, d))


@given(batches())
def test_event_next_states_are_the_general_formula_exactly(data):
    # eq. 4.4 / 4.8 event by event.
    g, s, c, d = data
    assert np.array_equal(BatchFDES(g).event_next_states(s, c, d),
                          general(g, s, c, d, per_event=True))


@given(fst.reach_structures(max_states=5), st.data())
def test_run_is_repeated_steps(g, data):
    n = patterns(g).shape[0]
    b, t = data.draw(st.integers(1, 4)), data.draw(st.integers(1, 4))
    s = data.draw(fst.fuzzy_arrays((b, n)))
    c = data.draw(fst.fuzzy_arrays((t, b, n)))
    d = data.draw(fst.fuzzy_arrays((n,)))
    norm = data.draw(st.booleans())
    out = BatchFDES(g).run(s, c, d, normalize=norm)
    x = s
    for k in range(t):
        x = general(g, x, c[k], d)
        if norm:
            x = normalize(x)
        assert np.array_equal(out[k], x)


@given(batches())
def test_next_state_is_fuzzy_and_no_larger_than_the_state_allows(data):
    # Every entry of a weighted event is ≤ 1, so ṡ_m ≤ max_n s_n (max-product, eq. 4.4).
    g, s, c, d = data
    out = BatchFDES(g).next_state(s, c, d)
    assert ((0 <= out) & (out <= s.max(axis=1, keepdims=True))).all()


def test_example1_and_example2_in_one_batch():
    # Examples 1 and 2 (§4.3.1): ṡ = [0.63, 0.21, 0.07]; with d_e = 0.8, [0.504, 0.168, 0.056].
    g = BatchFDES(reach_structure(3))
    s = np.array([EXAMPLE1.state, EXAMPLE1.state], dtype=float)
    c = np.array([[0.9, 0.3, 0.1]] * 2)
    d = np.array([[1.0] * 3, [0.8] * 3])
    assert np.allclose(g.next_state(s, c, d), [[0.63, 0.21, 0.07], [0.504, 0.168, 0.056]],
                       atol=1e-12)


@pytest.mark.parametrize("args, message", [
    (([[0.1, 0.2]], [[0.1, 0.2, 0.3]]), r"states: expected shape \(B, 3\)"),
    (([[0.1, 0.2, 0.3]], [[0.1, 0.2]]), r"possibilities: expected shape \(1, 3\)"),
    (([[0.1, 0.2, 1.3]], [[0.1, 0.2, 0.3]]), r"states: .*\[0, 1\]"),
    (([[0.1, 0.2, 0.3]], [[0.1, 0.2, 0.3]], [0.5, 0.5]), r"degrees: expected a scalar"),
    (([0.1, 0.2, 0.3], [[0.1, 0.2, 0.3]]), r"states: expected 2 dimensions"),
])
def test_bad_input_is_named(args, message):
    with pytest.raises(FDESValueError, match=message):
        BatchFDES(reach_structure(3)).next_state(*args)


def test_run_needs_a_cycle():
    with pytest.raises(FDESValueError, match=r"possibilities: expected a non-empty array"):
        BatchFDES(reach_structure(3)).run([[0.1, 0.2, 0.3]], np.zeros((0, 1, 3)))


@given(hnp.arrays(bool, (3, 3, 3)))
def test_structures_given_as_patterns_or_graphs_agree(p):
    from fdes_theory.structure import from_patterns

    s, c = np.array([[0.3, 0.6, 0.9]]), np.array([[0.2, 0.7, 1.0]])
    assert np.array_equal(BatchFDES(p).next_state(s, c, 0.6),
                          BatchFDES(from_patterns(p)).next_state(s, c, 0.6))
