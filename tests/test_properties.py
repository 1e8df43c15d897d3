"""Laws of the FDES algebra (Chapter 4), checked by hypothesis on generated models.

Each test states a law — a bound, a monotonicity, an algebraic identity, a
theorem or assumption of the thesis — not the implementation in other words.
"""

import numpy as np
import pytest
import reference as ref
import sympy
from hypothesis import assume, example, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from fdes_theory import strategies as fst
from fdes_theory.algebra import compose, fuzzy_or, max_min, max_product, unobservable
from fdes_theory.automaton import (
    controllability,
    event_next_states,
    next_state,
    normalize,
    observability,
    step,
)
from fdes_theory.behavior import deactivating_events, defuzzify
from fdes_theory.errors import exact as as_exact
from fdes_theory.membership import (
    PiecewiseLinear,
    crisp,
    inconsistency_from_memberships,
    overlap,
    partition,
)
from fdes_theory.structure import (
    event_matrices,
    from_patterns,
    inconsistency_matrix,
    patterns,
    reach_structure,
    satisfies_assumption4,
    undesired_transitions,
)

N = st.integers(1, 5)
R = sympy.Rational


def square(n, exact=False):
    return fst.fuzzy_arrays((n, n), exact=exact)


def in_unit(x):
    x = np.asarray(x, dtype=float)
    return bool(((0 <= x) & (x <= 1)).all())


# --- compositions ----------------------------------------------------------------------------

@given(N.flatmap(lambda n: st.tuples(fst.fuzzy_vectors(n), square(n), square(n))))
def test_compositions_stay_in_the_unit_interval(sab):
    s, a, b = sab
    assert in_unit(max_product(s, a)) and in_unit(max_min(a, b)) and in_unit(compose(a, b))


@given(N.flatmap(lambda n: st.tuples(fst.fuzzy_vectors(n), fst.fuzzy_vectors(n), square(n),
                                     square(n))))
def test_compositions_are_monotone_in_both_arguments(x):
    s, t, a, b = x
    lo_s, hi_s = np.minimum(s, t), np.maximum(s, t)
    lo_a, hi_a = np.minimum(a, b), np.maximum(a, b)
    assert (max_product(lo_s, a) <= max_product(hi_s, a)).all()
    assert (max_product(s, lo_a) <= max_product(s, hi_a)).all()
    assert (max_min(lo_a, a) <= max_min(hi_a, a)).all()
    assert (max_min(a, lo_a) <= max_min(a, hi_a)).all()


@given(N.flatmap(lambda n: st.tuples(fst.fuzzy_vectors(n, exact=True), square(n, True),
                                     square(n, True), square(n, True))))
def test_max_product_is_associative_exactly(x):
    s, a, b, c = x
    assert (compose(compose(a, b), c) == compose(a, compose(b, c))).all()
    assert (max_product(max_product(s, a), b) == max_product(s, compose(a, b))).all()


@given(N.flatmap(lambda n: st.tuples(square(n), square(n), square(n))))
def test_max_min_is_associative(x):
    a, b, c = x  # min and max round nothing, so floats are exact here
    assert (max_min(max_min(a, b), c) == max_min(a, max_min(b, c))).all()


@given(N.flatmap(lambda n: st.tuples(fst.fuzzy_vectors(n), square(n))))
def test_identity_is_neutral(x):
    s, a = x
    eye = np.eye(len(s))
    assert (max_product(s, eye) == s).all()
    assert (max_min(eye, a) == a).all() and (max_min(a, eye) == a).all()
    assert (compose(eye, a) == a).all()


@given(st.integers(1, 4).flatmap(lambda n: st.tuples(
    fst.fuzzy_arrays((3, n), exact=False), fst.fuzzy_arrays((3, 2, n, n)))))
def test_batches_broadcast_like_separate_calls(x):
    states, mats = x  # 3 states against 3×2 matrices: broadcast to (3, 2, n)
    out = max_product(states[:, None, :], mats)
    for i in range(3):
        for k in range(2):
            assert (out[i, k] == max_product(states[i], mats[i, k])).all()


# --- unobservable form, eq. 4.6 --------------------------------------------------------------

@given(N.flatmap(lambda n: square(n)))
def test_unobservable_form_equals_eq_4_6(a):
    assert (unobservable(a) == np.array(ref.unobservable(a.tolist()))).all()


def union_of_powers(a):
    """Eq. 4.6 as printed, ``I ∪ a ∪ a⊗a ∪ … ∪ aᴺ``, power by power, over any leading axes."""
    n = a.shape[-1]
    eye = np.eye(n, dtype=bool)
    out = np.where(eye, a * 0 + 1, a)            # I ∪ a (a ≤ 1), in a's own number type
    power = a
    for _ in range(n - 1):
        power = np.minimum(power[..., :, :, None], a[..., None, :, :]).max(axis=-2)
        out = np.maximum(out, power)
    return out


def chain(n, *, exact=False, backwards=False, perm=None):
    """A relation whose only strong path from one end to the other takes all N − 1 steps.

    ``a[k, k+1] = w_k`` with distinct w_k in (0, 1), and a weak shortcut from the first
    state straight to the last (possibility 1/20, below every w_k). The widest path from
    end to end is the chain, of width min w_k, and it has N − 1 transitions; every shorter
    path is the shortcut. A closure that stops at (I ∪ a)^k for any k < N − 1, however it
    squares, gives 1/20 there instead of min w_k: for every N ≥ 3 one power fewer is caught.
    """
    R = sympy.Rational
    w = [R(19 - k, 20) for k in range(n - 1)]                      # 19/20, 18/20, …
    a = np.full((n, n), R(0), dtype=object)
    for k in range(n - 1):
        a[k, k + 1] = w[k]
    if n > 2:
        a[0, n - 1] = R(1, 20)
    if backwards:
        a = a.T.copy()
    if perm is not None:
        a = a[np.ix_(perm, perm)]
    return a if exact else a.astype(float)


CHAINS = [(n, exact, backwards, perm) for n in range(1, 8) for exact in (False, True)
          for backwards in (False, True) for perm in (None, "reversed", "shuffled")]


@pytest.mark.parametrize("n, exact, backwards, perm", CHAINS)
def test_unobservable_form_reaches_along_the_longest_chain(n, exact, backwards, perm):
    # Eq. 4.6 for N = 1…7 on the relations that need every power: the closure equals the
    # explicit union of the max-min powers, and its end-to-end entry is the chain's width.
    order = {None: None, "reversed": list(range(n))[::-1],
             "shuffled": list(np.random.default_rng(n).permutation(n))}[perm]
    a = chain(n, exact=exact, backwards=backwards, perm=order)
    u = unobservable(a)
    assert (u == union_of_powers(a)).all()
    assert (u == np.array(ref.unobservable(a.tolist()), dtype=u.dtype)).all()
    if n > 1:
        pos = list(range(n)) if order is None else [order.index(k) for k in range(n)]
        first, last = (pos[-1], pos[0]) if backwards else (pos[0], pos[-1])
        assert u[first, last] == (sympy.Rational(19 - (n - 2), 20) if exact
                                  else float(sympy.Rational(19 - (n - 2), 20)))


@pytest.mark.parametrize("n", [1, 2, 3])
def test_unobservable_form_on_every_small_relation(n):
    # Exhaustive for N ≤ 3: every relation with entries in {0, 1/2, 1} (3^(N²) of them, in
    # one batch), against the explicit union of eq. 4.6.
    grid = np.array(np.meshgrid(*[[0.0, 0.5, 1.0]] * (n * n), indexing="ij"))
    a = grid.reshape(n * n, -1).T.reshape(-1, n, n)
    assert (unobservable(a) == union_of_powers(a)).all()


@pytest.mark.parametrize("lead", [(2, 1), (1, 2), (3,), (2, 2, 1)])
@pytest.mark.parametrize("n", [3, 4, 5, 6, 7])
def test_unobservable_form_broadcasts_like_separate_calls(lead, n):
    # Leading (batch) axes of any length: each matrix closed as if alone, chains included.
    rng = np.random.default_rng(n)
    mats = [chain(n, backwards=bool(k % 2)) if k % 3 else rng.random((n, n)) * (rng.random(
        (n, n)) < 0.4) for k in range(int(np.prod(lead)))]
    a = np.array(mats).reshape(*lead, n, n)
    u = unobservable(a)
    assert u.shape == a.shape
    for idx in np.ndindex(*lead):
        assert (u[idx] == unobservable(a[idx])).all()
        assert (u[idx] == union_of_powers(a[idx])).all()


@pytest.mark.parametrize("dtype", [np.float64, np.float32, np.int64, bool, object])
def test_unobservable_form_keeps_the_number_type(dtype):
    # Exact stays exact, float32 stays float32, a crisp (boolean) relation stays crisp.
    a = (chain(5, exact=True) != 0) if dtype in (bool, np.int64) else chain(5, exact=True)
    a = a.astype(dtype)
    u = unobservable(a)
    assert u.dtype == a.dtype
    if dtype is object:
        assert all(isinstance(v, sympy.Rational) for v in u.flat)


@given(st.integers(1, 6).flatmap(lambda n: hnp.arrays(bool, (n, n))))
def test_the_closure_of_a_crisp_relation_is_its_reflexive_transitive_closure(a):
    # d_e = 0 on a crisp relation (Remark 1): n → m exactly when some chain of the event's
    # transitions leads there, or n = m (networkx's closure as the oracle).
    import networkx as nx

    n = a.shape[0]
    g = nx.DiGraph(list(zip(*np.nonzero(a))))
    g.add_nodes_from(range(n))
    closed = nx.to_numpy_array(nx.transitive_closure(g, reflexive=True), nodelist=range(n))
    assert (unobservable(a) == closed.astype(bool)).all()


@given(N.flatmap(lambda n: square(n)))
def test_unobservable_form_is_a_reflexive_transitive_closure(a):
    u = unobservable(a)
    assert (np.diag(u) == 1).all()                     # reflexive
    assert (max_min(u, u) <= u).all()                  # transitive
    assert (max_min(u, u) == u).all()                  # idempotent
    assert (unobservable(u) == u).all()                # closing twice changes nothing
    assert (u >= a).all()                              # it contains the event


@given(N.flatmap(lambda n: st.tuples(square(n), square(n))))
def test_unobservable_form_is_monotone(x):
    a, b = x
    assert (unobservable(np.minimum(a, b)) <= unobservable(np.maximum(a, b))).all()


# --- automaton steps, eq. 4.4–4.8 ------------------------------------------------------------

@given(fst.automata())
def test_next_state_is_the_max_over_events_and_matches_the_reference(g):
    r = g.step()
    assert in_unit(r.next_state)
    assert (r.next_state == r.event_next_states.max(axis=0)).all()
    s_ref, per_ref = ref.step(g.initial_state.tolist(), g.events.tolist(), g.degrees.tolist())
    assert np.allclose(r.event_next_states, per_ref, atol=1e-12)


@given(fst.automata())
def test_full_observability_reduces_eq_4_8_to_eq_4_4(g):
    ones = np.ones(g.n_events)
    assert (event_next_states(g.initial_state, g.events, ones)
            == event_next_states(g.initial_state, g.events)).all()


@given(fst.automata())
def test_a_fully_unobservable_event_never_loses_possibility(g):
    # d_e = 0: the step is s ∘ ά, and ά contains the identity, so ṡ ≥ s.
    s = next_state(g.initial_state, g.events, np.zeros(g.n_events))
    assert (s >= g.initial_state).all()


@given(fst.automata(exact=True, max_states=3, max_events=2))
def test_exact_and_float_arithmetic_agree(g):
    r = g.step()
    f = [np.array(v, dtype=float) for v in (g.initial_state, g.events, g.degrees, g.L, g.W)]
    es = event_next_states(f[0], f[1], f[2])
    assert np.allclose(r.event_next_states.astype(float), es, atol=1e-12)
    assert float(r.observability) == pytest.approx(float(observability(es, f[3])), abs=1e-12)


# --- observability and controllability, eq. 4.9, 4.10 ----------------------------------------

@given(fst.automata())
def test_observability_and_controllability_lie_in_the_unit_interval(g):
    r = g.step()
    assert 0 <= r.observability <= 1 and 0 <= r.controllability <= 1


@given(fst.automata())
def test_no_inconsistency_means_full_observability(g):
    es = g.step().event_next_states
    assert observability(es, np.zeros_like(g.L)) == 1


@given(fst.automata())
def test_no_undesired_transition_means_full_controllability(g):
    r = g.step()
    assert controllability(g.initial_state, r.next_state, np.zeros_like(g.W)) == 1


@given(fst.automata(), st.data())
def test_more_inconsistency_or_risk_never_raises_o_or_c(g, data):
    r = g.step()
    n = g.n_states
    L2 = np.maximum(g.L, data.draw(fst.inconsistency_matrices(n)))
    W2 = np.maximum(g.W, data.draw(fst.fuzzy_arrays((n, n))))
    assert observability(r.event_next_states, L2) <= observability(r.event_next_states, g.L)
    assert (controllability(g.initial_state, r.next_state, W2)
            <= controllability(g.initial_state, r.next_state, g.W))


# --- structures ------------------------------------------------------------------------------

@given(fst.structures())
def test_patterns_and_graphs_convert_both_ways(g):
    p = patterns(g)
    assert (patterns(from_patterns(p)) == p).all()
    assert sorted(from_patterns(p).edges(data="event")) == sorted(g.edges(data="event"))


@given(fst.reach_structures())
def test_assumption4_holds_for_every_reach_structure(g):
    # Assumption 4 (§4.4): N occurrences of event e end in state e.
    assert satisfies_assumption4(g)


@given(fst.reach_structures(), st.data())
def test_assumption4_on_fuzzy_states(g, data):
    # The fuzzy reading: for any non-zero state and any possibility, N steps of event e
    # put the highest possibility on state e, and nowhere else.
    n = g.number_of_nodes()
    s = data.draw(fst.fuzzy_vectors(n))
    assume(s.max() > 1e-3)  # away from float underflow after N products
    e = data.draw(st.integers(0, n - 1))
    poss = np.zeros(n)
    poss[e] = data.draw(st.floats(0.01, 1))
    ev = event_matrices(g, poss)
    for _ in range(n):
        s = next_state(s, ev)
    assert s[e] > 0 and np.flatnonzero(s).tolist() == [e]


@given(fst.reach_structures())
def test_reach_structures_are_deterministic_and_complete(g):
    p = patterns(g)
    assert (p.sum(axis=-1) == 1).all()  # every event has exactly one successor of each state


@given(fst.structures(), st.data())
def test_crisp_moves_along_the_structure_are_fully_controllable(g, data):
    # W of §4.5.4: a one-hot move along an edge of the structure is a desired transition.
    assume(g.number_of_edges() > 0)
    a, b, _ = data.draw(st.sampled_from(sorted(g.edges(data="event"))))
    n = g.number_of_nodes()
    s, t = np.eye(n)[a], np.eye(n)[b]
    assert controllability(s, t, undesired_transitions(g)) == 1


@given(st.integers(2, 6).flatmap(lambda n: st.tuples(fst.fuzzy_arrays((n - 1,)),
                                                     fst.fuzzy_arrays((n - 1,)))))
def test_inconsistency_matrix_laws(x):
    lam, other = x
    L = inconsistency_matrix(lam)
    n = len(lam) + 1
    assert (L == L.T).all() and (np.diag(L) == 0).all() and in_unit(L)
    # more overlap, less inconsistency (eq. 4.18)
    assert (inconsistency_matrix(np.maximum(lam, other)) <= L + 1e-15).all()
    # no overlap: the plain difference of the modulating factors, |n − m| / (N − 1)
    k = np.arange(n)
    assert np.allclose(inconsistency_matrix(np.zeros(n - 1)), abs(k[:, None] - k) / (n - 1))


@given(st.integers(2, 7).flatmap(lambda n: st.lists(fst.overlaps(exact=True), min_size=n - 1,
                                                     max_size=n - 1)))
@example([R(1, 3), R(3, 4), R(2, 5)])   # every run, whatever the seed: min ≠ product here
def test_overlaps_of_states_further_apart_multiply(lam):
    # Eq. 4.19: λ[n, m] of states further apart is the product of the adjacent overlaps
    # between them, so λ[n, n+2] = λ[n, n+1]·λ[n+1, n+2]. Eq. 4.18 gives λ back from L:
    # λ[n, m] = 1 − L[n, m]·(N − 1)/|n − m|. Exact, with every λ inside (0, 1), where a
    # product and a minimum (or any other t-norm) differ.
    lam = np.array(lam, dtype=object)
    L = inconsistency_matrix(lam)
    n = len(lam) + 1
    back = {(a, b): 1 - L[a, b] * (n - 1) / (b - a) for a in range(n) for b in range(a + 1, n)}
    for a in range(n - 1):
        assert back[a, a + 1] == lam[a]
    for a in range(n - 2):
        assert back[a, a + 2] == lam[a] * lam[a + 1]
    for (a, c), v in back.items():
        for b in range(a + 1, c):
            assert v == back[a, b] * back[b, c]


# --- membership functions --------------------------------------------------------------------

@given(st.integers(2, 7), fst.overlaps(exact=True),
       st.tuples(st.integers(-5, 5), st.integers(1, 10)))
@example(3, R(1, 5), (0, 1)).via("every run: λ away from 1/2")
@example(4, R(4, 5), (-2, 8)).via("every run: λ away from 1/2")
def test_neighbouring_partition_sets_cross_at_height_lambda(n, lam, lo_width):
    # §4.5.3, §4.5.5: N triangles with equally spaced peaks (value 1), shoulders at both
    # ends, and neighbours that cross half-way between their peaks at height λ, for every
    # λ in (0, 1): their overlap (the height of the intersection) is λ. Exact.
    R = sympy.Rational
    lo, hi = R(lo_width[0]), R(lo_width[0] + lo_width[1])
    f = partition(lo, hi, n, overlap=lam)
    step = (hi - lo) / (n - 1)
    peaks = [lo + k * step for k in range(n)]
    for k, p in enumerate(peaks):
        assert f[k](p) == 1
    assert f[0](lo - 1) == 1 and f[-1](hi + 1) == 1                 # shoulders
    for k in range(n - 1):
        mid = (peaks[k] + peaks[k + 1]) / 2
        assert f[k](mid) == f[k + 1](mid) == lam
        assert overlap(f[k], f[k + 1]) == lam


@given(st.integers(2, 7), fst.overlaps(), st.floats(-100, 100), st.floats(0.5, 100))
@example(5, 0.2, 0.0, 10.0).via("every run: navigation's λ = 0.2")
def test_float_partitions_cross_at_lambda_too(n, lam, lo, width):
    f = partition(lo, lo + width, n, overlap=lam)
    peaks = np.linspace(lo, lo + width, n)
    for k in range(n - 1):
        mid = (peaks[k] + peaks[k + 1]) / 2
        assert f[k](mid) == pytest.approx(lam, abs=1e-9)
        assert f[k + 1](mid) == pytest.approx(lam, abs=1e-9)
        assert overlap(f[k], f[k + 1]) == pytest.approx(lam, abs=1e-9)


@given(st.integers(2, 6), fst.overlaps(exact=True))
@example(4, R(1, 5)).via("every run: λ away from 1/2, states three apart")
def test_inconsistency_of_a_partition_is_eq_4_18_of_its_lambda(n, lam):
    # §4.5.3–4.5.5: L of N partition sets crossing at λ is eq. 4.18–4.19 with every adjacent
    # overlap λ, L[n, m] = |n − m|/(N − 1)·(1 − λ^|n − m|).
    L = inconsistency_from_memberships(partition(sympy.Integer(0), sympy.Integer(1), n,
                                                 overlap=lam))
    for a in range(n):
        for b in range(n):
            d = abs(a - b)
            assert L[a, b] == sympy.Rational(d, n - 1) * (1 - lam ** d)



@given(fst.membership_functions(), fst.membership_functions())
def test_overlap_is_the_height_of_the_intersection(f, g):
    lam = overlap(f, g)
    assert lam == pytest.approx(overlap(g, f), abs=1e-12) and 0 <= lam <= 1
    z = np.linspace(-1, 11, 2001)
    assert lam >= np.minimum(f(z), g(z)).max() - 1e-12


@pytest.mark.parametrize("shape", [(1,), (3,), (2, 4)])
def test_crisp_of_no_possibility_is_no_event(shape):
    # Remark 1, eq. 4.17: with every possibility 0 no event is the most possible one, so the
    # DES form fires none (not the first): zero stays zero, row by row, exact or float.
    assert (crisp(np.zeros(shape)) == 0).all()
    assert (crisp(np.full(shape, sympy.Integer(0), dtype=object)) == 0).all()
    mixed = np.zeros((2, 3))
    mixed[1, 2] = 0.5
    assert crisp(mixed).tolist() == [[0, 0, 0], [0, 0, 1]]


@given(fst.fuzzy_vectors())
def test_crisp_keeps_only_the_strongest_event(p):
    c = crisp(p)
    if p.max() == 0:
        assert (c == 0).all()
    else:
        assert c.sum() == 1 and p[np.argmax(c)] == p.max()


# --- defuzzification, eq. 4.16 ---------------------------------------------------------------

@given(st.integers(2, 7).flatmap(lambda n: st.tuples(st.just(n), st.integers(0, n - 1))))
def test_a_crisp_state_defuzzifies_to_its_level(nk):
    n, k = nk
    assert defuzzify(np.eye(n, dtype=object)[k] * sympy.Integer(1)) == sympy.Rational(k, n - 1)


@given(fst.fuzzy_vectors(), st.floats(0.01, 1))
def test_beta_is_bounded_and_scale_free(s, c):
    b = defuzzify(s)
    assert 0 <= b <= 1
    assume(((c * s > 0) == (s > 0)).all())  # scaling must not underflow to zero
    assert defuzzify(c * s) == pytest.approx(b, abs=1e-9)
    assert b == pytest.approx(ref.defuzzify(s.tolist()), abs=1e-12)


# --- Theorem 2 and the deactivating events, eq. 4.14–4.15 ------------------------------------

@given(st.integers(2, 3).flatmap(lambda n: st.tuples(
    fst.reach_structures(max_states=3).filter(lambda g: g.number_of_nodes() == n),
    fst.fuzzy_vectors(n, exact=True), fst.fuzzy_vectors(n, exact=True))))
def test_deactivation_never_raises_activity_for_up_to_three_states(x):
    # Theorem 2 (§4.4): a non-cooperative behaviour is driven to an undesired (lower) state.
    # With N ≤ 3 reach structures, the events of eq. 4.14–4.15 never raise β.
    g, s, gamma = x
    predicted = next_state(s, event_matrices(g, gamma))
    assume(predicted.max() > 0)
    executed = next_state(s, deactivating_events(g, predicted))
    assert defuzzify(executed) <= defuzzify(predicted)


def test_deactivation_can_raise_activity_with_four_states():
    # ... but not for N ≥ 4: here β rises from 9/19 to 1/2 (recorded on the errata page).
    from fdes_theory.structure import reach_structure

    R = sympy.Rational
    g = reach_structure(4)
    s = np.array([R(1, 4), 0, 0, R(3, 4)], dtype=object)
    predicted = next_state(s, event_matrices(g, np.array([R(2, 5), R(3, 10), R(1, 10), 0],
                                                         dtype=object)))
    executed = next_state(s, deactivating_events(g, predicted))
    assert (defuzzify(predicted), defuzzify(executed)) == (R(9, 19), R(1, 2))


@given(fst.reach_structures(), st.data())
def test_repeated_deactivation_reaches_the_lowest_state(g, data):
    # Step 5's purpose: repeated, the deactivating events leave state 1 the most possible.
    n = g.number_of_nodes()
    s = data.draw(fst.fuzzy_vectors(n))
    assume(s.max() > 0.05)
    for _ in range(n):
        s = next_state(s, deactivating_events(g, s))
    assert s[0] == s.max() > 0


def test_fuzzy_or_is_elementwise_max():
    assert (fuzzy_or(np.array([0.1, 0.5]), np.array([0.3, 0.2])) == [0.3, 0.5]).all()


REACH_RULES = [(n, down, up) for n in range(1, 7) for down in range(n + 1) for up in range(n + 1)]


@pytest.mark.parametrize("n, down, up", REACH_RULES)
def test_a_reach_structure_moves_at_most_up_levels_up_and_down_levels_down(n, down, up):
    # The reach rule (Fig. 5.3, 5.18, 7.5): from state k, event e pulls the activity towards
    # its own level e, by at most `up` levels up and `down` levels down per step, and as far
    # as that allows. Every N ≤ 6 and every up, down in 0…N: a rule with up and down swapped,
    # or off by one, breaks it for some (n, down, up).
    p = patterns(reach_structure(n, down=down, up=up))
    for e in range(n):
        for k in range(n):
            (m,) = np.flatnonzero(p[e, k])       # one successor: the rule is deterministic
            assert min(k, e) <= m <= max(k, e)   # towards e, never past it
            assert m - k <= up and k - m <= down
            assert m == e or m - k == up or k - m == down   # as far as allowed


@pytest.mark.parametrize("n, down, up", [r for r in REACH_RULES if r[1] and r[2]] + [
    (7, 1, 3), (7, 3, 1), (7, 2, 5), (7, 6, 1)])
def test_response_delays_of_reach_structures(n, down, up):
    # §5.9: with steps of at most `up` levels up and `down` levels down, activating takes
    # ⌈(N − 1)/up⌉ cycles and deactivating ⌈(N − 1)/down⌉ (Fig. 5.18: (4, 4) and (1, 4)).
    from math import ceil

    from fdes_theory.structure import response_delays

    assert response_delays(reach_structure(n, down=down, up=up)) == (
        ceil((n - 1) / up), ceil((n - 1) / down))


# --- laws that the mutation run showed missing (make mutants) --------------------------------

@given(fst.automata(max_states=4), st.data())
def test_a_run_is_repeated_steps_of_eq_4_8(g, data):
    # FuzzyAutomaton.run and run(): s₀, then ṡ of eq. 4.5 (eq. 4.8 with the degrees d_e),
    # step after step, from the initial state or from any given one.
    from fdes_theory.automaton import run

    s = data.draw(fst.fuzzy_vectors(g.n_states))
    for start in (None, s):
        x = g.initial_state if start is None else s
        traj = g.run(3, start)
        assert traj.shape == (4, g.n_states) and (traj[0] == x).all()
        for k in range(3):
            x = next_state(x, g.events, g.degrees)
            assert (traj[k + 1] == x).all()
    assert (run(s, g.events, 2, g.degrees) == g.run(2, s)).all()


@pytest.mark.parametrize("a, b, c, d", [(0, 1, 2, 4), (0, 0, 2, 3), (-1, 1, 2, 2), (2, 3, 5, 5)])
def test_a_trapezoid_is_zero_outside_one_on_its_top_and_linear_between(a, b, c, d):
    from fdes_theory.membership import trapezoid

    a, b, c, d = (R(v) for v in (a, b, c, d))
    f = trapezoid(a, b, c, d)
    for z in (b, c, (b + c) / 2):
        assert f(z) == 1
    for z in (a - 1, d + 1):
        assert f(z) == (1 if (z < b and a == b) or (z > c and c == d) else 0)
    if a < b:
        assert f(a) == 0 and f((a + b) / 2) == R(1, 2)
    if c < d:
        assert f(d) == 0 and f((c + d) / 2) == R(1, 2)


def test_memberships_are_the_functions_at_the_reading():
    from fdes_theory.membership import memberships

    mfs = partition(0.0, 1.0, 3, overlap=0.3)
    z = np.array([0.0, 0.2, 0.5, 0.9])
    assert (memberships(mfs, z) == np.stack([f(z) for f in mfs], axis=-1)).all()
    assert memberships(mfs, 0.25).tolist() == [f(0.25) for f in mfs]
    exact = partition(R(0), R(1), 3)
    assert memberships(exact, R(1, 4)).tolist() == [R(1, 2), R(1, 2), 0]


@given(st.lists(st.tuples(st.floats(0, 1), st.floats(0.1, 5), st.floats(-180, 180)),
                min_size=1, max_size=5))
def test_the_weighted_action_is_the_vector_sum_of_eq_4_1(parts):
    # A = Σ β_i |A_i| ∠θ_i, summed as plane vectors, for any magnitudes (not only 1).
    import math

    from fdes_theory.behavior import weighted_action

    beta, mag, ang = (list(v) for v in zip(*parts))
    x = sum(b * m * math.cos(math.radians(t)) for b, m, t in parts)
    y = sum(b * m * math.sin(math.radians(t)) for b, m, t in parts)
    r, theta = weighted_action(beta, mag, ang)
    assert r == pytest.approx(math.hypot(x, y), abs=1e-9)
    if r > 1e-6:
        assert theta == pytest.approx(math.degrees(math.atan2(y, x)), abs=1e-6)


def test_assumption4_fails_where_an_event_does_not_end_in_its_state():
    from fdes_theory.structure import from_edges

    # Event 0 keeps state 1 where it is (it never reaches state 0): Assumption 4 fails.
    assert not satisfies_assumption4(from_edges(2, [(0, 0, 0), (1, 1, 0), (0, 1, 1), (1, 1, 1)]))
    # Fewer events than states: every event still ends in its own state.
    assert satisfies_assumption4(reach_structure(4, n_events=2))
    assert not satisfies_assumption4(from_edges(3, [(k, 0, 0) for k in range(3)]
                                                + [(k, 1, 1) for k in range(2)], n_events=2))


# --- structure.py: laws the mutation run of structure.py showed missing ---------------------

@given(fst.structures(), st.data())
def test_patterns_as_booleans_or_as_0_1_numbers_are_one_structure(g, data):
    # Every argument that takes patterns takes a boolean array or an array of 0/1 numbers,
    # and both mean the same structure: non-zero is a transition, zero is none.
    p = patterns(g)
    for numbers in (p.astype(float), p.astype(int)):
        assert (patterns(from_patterns(numbers)) == p).all()
        poss = data.draw(fst.fuzzy_vectors(p.shape[0]))
        assert (event_matrices(numbers, poss) == event_matrices(g, poss)).all()


@given(st.integers(1, 4).flatmap(lambda n: st.tuples(st.just(n), st.lists(
    st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), st.integers(0, 3)), max_size=8))))
def test_a_structure_has_one_edge_per_distinct_triple_keyed_by_its_event(x):
    # from_edges: one edge n → m per event that allows it, whatever the repetitions in the
    # input; the edge's key is its event (so g.has_edge(n, m, key=e) asks whether e allows it).
    from fdes_theory.structure import from_edges

    n, triples = x
    g = from_edges(n, triples + triples[::-1], n_events=4)
    assert g.number_of_edges() == len(set(triples))
    assert sorted((a, b, k) for a, b, k in g.edges(keys=True)) == sorted(set(triples))
    assert all(k == e for _, _, k, e in g.edges(keys=True, data="event"))


@given(fst.structures(max_states=4, max_events=3).flatmap(lambda g: st.tuples(
    st.just(g), fst.fuzzy_vectors(g.graph["n_events"], exact=True))))
def test_exact_possibilities_give_exact_event_matrices(x):
    # eq. 4.11/4.12 in rational arithmetic: every entry, the zeros too, is a sympy number,
    # for any number of events E (E = 1 included).
    g, poss = x
    m = event_matrices(g, poss)
    assert m.dtype == object and all(isinstance(v, sympy.Rational) for v in m.flat)
    assert (m.astype(float) == event_matrices(g, poss.astype(float))).all()


@pytest.mark.parametrize("edges", [[], [(0, 0, 0)]])
def test_a_one_state_structure_takes_no_cycles_either_way(edges):
    # §5.9: with one state the behaviour is always at it, whatever the edges say.
    from fdes_theory.structure import from_edges, response_delays

    assert response_delays(from_edges(1, edges, n_events=1)) == (0, 0)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_assumption4_for_an_event_beyond_the_states(n):
    # Assumption 4 with E > N: there is no state e for an event e ≥ N to end in, so such an
    # event satisfies it only by allowing no transition at all.
    from fdes_theory.structure import from_edges

    rule = [(a, b, e) for e, row in enumerate(patterns(reach_structure(n)))
            for a, b in zip(*np.nonzero(row))]
    assert satisfies_assumption4(from_edges(n, rule, n_events=n + 1))
    assert not satisfies_assumption4(from_edges(n, rule + [(0, 0, n)], n_events=n + 1))


def test_overlaps_and_l_are_exact_for_exact_functions_and_floats_for_floats():
    # The number type follows the membership functions: Rationals in, Rationals out (eq.
    # 4.18-4.19 exactly); floats in, floats out.
    exact = partition(sympy.Integer(0), sympy.Integer(1), 3, overlap=R(1, 3))
    lam = overlap(exact[0], exact[1])
    assert lam == R(1, 3) and isinstance(lam, sympy.Rational)
    assert inconsistency_from_memberships(exact).dtype == object
    floats = partition(0.0, 1.0, 3, overlap=0.3)
    assert type(overlap(floats[0], floats[1])) is float
    assert inconsistency_from_memberships(floats).dtype == np.float64


@given(fst.fuzzy_arrays((3, 3)), st.floats(0, 90))
def test_a_delta_matrix_of_one_angle_is_that_scalar_delta_and_the_default_is_0(p, d):
    # Step 4's δ: a scalar, or an M×M matrix δ[winner, i]; a matrix holding one angle is that
    # angle. The default δ = 0: only a behaviour pointing exactly the winner's way cooperates.
    from fdes_theory.behavior import arbitrate

    prios, angles = [1, 2, 3], [25.0, 25.5, 60.0]
    win, coop = arbitrate(p, prios, angles, d)
    win_m, coop_m = arbitrate(p, prios, angles, np.full((3, 3), d))
    assert win == win_m and (coop == coop_m).all()
    win0, coop0 = arbitrate(p, prios, angles)
    assert win0 == win and coop0.tolist() == [k == win for k in range(3)]


@given(fst.automata(max_states=4), st.data())
def test_an_automaton_steps_from_the_state_it_is_given(g, data):
    # FuzzyAutomaton.step(s) is eq. 4.8 from s, and from the initial state when none is given.
    s = data.draw(fst.fuzzy_vectors(g.n_states))
    assert (g.step(s).next_state == next_state(s, g.events, g.degrees)).all()
    assert (g.step().next_state == next_state(g.initial_state, g.events, g.degrees)).all()


def test_an_automaton_keeps_its_arguments_as_checked_arrays():
    # FuzzyAutomaton reads nested lists (or Fractions) once, into the arrays every method uses.
    from fractions import Fraction

    from fdes_theory.automaton import FuzzyAutomaton

    g = FuzzyAutomaton(events=[[[1, 0], [0, 1]]], initial_state=[1, 0.5], degrees=[0.5])
    for v in (g.events, g.initial_state, g.degrees):
        assert isinstance(v, np.ndarray) and v.dtype == np.float64
    exact = FuzzyAutomaton(events=[[[1, 0], [0, 1]]], initial_state=[1, Fraction(1, 2)])
    assert exact.initial_state.dtype == object and exact.initial_state[1] == R(1, 2)


# --- batches and number types (laws the mutation run found unstated) -------------------------

@given(st.integers(1, 3).flatmap(lambda n: st.integers(1, 3).flatmap(lambda e: st.tuples(
    fst.fuzzy_arrays((2, 1, n)), fst.fuzzy_arrays((3, e, n, n)), fst.fuzzy_arrays((3, e)),
    fst.fuzzy_arrays((1, 3, n, n)), fst.fuzzy_arrays((3, n, n))))))
def test_a_batch_of_models_steps_like_separate_models(x):
    # Leading (batch) axes broadcast as numpy's do: 2 states (batch (2, 1)) against 3 models
    # (events, degrees, L, W of batch (3,), L with a leading axis of 1) give 2×3 steps, each
    # the step of one state in one model; one L for all the events of its model.
    s, ev, d, L, W = x
    r = step(s, ev, d, L=L, W=W)
    assert r.next_state.shape == (2, 3, s.shape[-1]) and r.observability.shape == (2, 3)
    assert r.observability.dtype == r.controllability.dtype == np.float64
    for i in range(2):
        for j in range(3):
            one = step(s[i, 0], ev[j], d[j], L=L[0, j], W=W[j])
            assert (r.next_state[i, j] == one.next_state).all()
            assert (r.event_next_states[i, j] == one.event_next_states).all()
            assert r.observability[i, j] == pytest.approx(float(one.observability), abs=1e-12)
            assert r.controllability[i, j] == one.controllability


def _normalized(row):
    top = max(row)
    return [v / top if top != 0 else v for v in row]


@given(st.integers(1, 4).flatmap(lambda n: st.tuples(
    fst.fuzzy_arrays((n,)), fst.fuzzy_arrays((2, 3, n)), fst.fuzzy_arrays((n,), exact=True),
    fst.fuzzy_arrays((2, 3, n), exact=True))))
@example((np.zeros(2), np.zeros((2, 3, 2)), np.full(2, R(0)), np.full((2, 3, 2), R(0))))
def test_normalize_rescales_each_state_vector_to_a_peak_of_one(x):
    # Row by row over any leading axes: s / max(s), and an all-zero vector stays zero; the
    # shape and the number type (float64, or exact) are kept.
    for s in x:
        out = normalize(s)
        assert out.shape == s.shape and out.dtype == s.dtype
        for idx in np.ndindex(s.shape[:-1]):
            assert out[idx].tolist() == _normalized(s[idx].tolist())
        if s.dtype == object:
            assert all(isinstance(v, sympy.Rational) for v in out.flat)


def test_crisp_keeps_the_number_type():
    # Remark 1's DES form of float possibilities is 0.0/1.0 floats; of exact ones, sympy 0/1.
    out = crisp([0.2, 0.7, 0.1])
    assert out.dtype == np.float64 and out.tolist() == [0.0, 1.0, 0.0]
    ex = crisp(np.array([R(1, 5), R(7, 10), R(0)], dtype=object))
    assert ex.dtype == object and ex.tolist() == [0, 1, 0]
    assert all(isinstance(v, sympy.Integer) for v in ex)


def test_observability_keeps_the_number_type():
    es = np.array([[0.5, 0.25], [0.0, 1.0]])
    L = np.array([[0.0, 0.5], [0.5, 0.0]])
    assert observability(es[None], L).dtype == np.float64                 # a batch of one
    # eq. 4.9 by hand: the numerators are max(½·½·¼, ¼·½·½) = 1/16 and 0, the denominators
    # max(½·½, ¼·¼, ½·¼) = ¼ and 1: O = 1 − (1/16) / (5/4) = 19/20, exactly.
    exact_o = observability(as_exact(es), as_exact(L))
    assert exact_o == R(19, 20) and isinstance(exact_o, sympy.Rational)


def test_a_partition_with_overlap_zero_has_neighbours_that_only_touch():
    # λ = 0 is allowed (0 ≤ λ < 1): each triangle reaches 0 where its neighbour starts.
    f = partition(0, 2, 3, overlap=0)
    assert f[0].xs == (0.0, 0.5) and f[1].xs == (0.5, 1.0, 1.5) and f[2].xs == (1.5, 2.0)
    assert overlap(f[0], f[1]) == 0 and overlap(f[1], f[2]) == 0


def test_one_exact_argument_makes_a_partition_exact():
    # Any sympy argument (here only λ) gives exact breakpoints: the step (hi − lo)/(n − 1) is
    # taken exactly, not in floats.
    f = partition(0, 1, 3, overlap=R(1, 4))
    assert f[1].xs == (R(1, 6), R(1, 2), R(5, 6))
    assert all(isinstance(v, sympy.Rational) for g in f for v in g.xs)


def test_a_sympy_overlap_is_used_as_given():
    # Only a Python float λ is read as the decimal it prints as (as errors.exact reads
    # floats); a sympy number, a sympy Float included, is used as it is.
    lam = sympy.Float(0.3)
    f = partition(0, 1, 3, overlap=lam)
    assert f[1].xs[0] == R(1, 2) - R(1, 2) / (2 * (1 - lam))
    assert f[1].xs[0] != R(1, 7)     # what λ = 3/10 would give


def test_an_exact_membership_function_reads_float_readings_as_floats():
    # Sympy breakpoints (and values) evaluate a float reading in floats: the float of the
    # exact value at the same reading.
    f = PiecewiseLinear((R(0), R(1)), (R(1, 3), R(2, 3)))
    assert f(0.5) == float(f(R(1, 2))) == 0.5
    assert f(np.array([0.0, 0.25])).tolist() == pytest.approx([1 / 3, 5 / 12], abs=1e-15)


@given(fst.structures(max_states=4, max_events=5), st.data())
def test_deactivating_events_give_event_1_the_largest_possibility_and_the_rest_the_least(g, data):
    # eq. 4.14–4.15 for any structure, E ≠ N included: α¹ carries max ṡ_i on its pattern,
    # every other event min ṡ_i on its own.
    p = patterns(g)
    predicted = data.draw(fst.fuzzy_vectors(p.shape[-1]))
    ev = deactivating_events(g, predicted)
    assert ev.shape == p.shape
    assert (ev[0] == np.where(p[0], predicted.max(), 0)).all()
    assert (ev[1:] == np.where(p[1:], predicted.min(), 0)).all()


@pytest.mark.parametrize("state, beta", [([R(1, 2)], 1), ([R(0)], 0), ([R(1, 3), R(0)], 0),
                                         ([R(0), R(2, 7)], 1)])
def test_exact_defuzzification_of_one_and_two_states(state, beta):
    # eq. 4.16 exactly; N = 1 counts as full activity (β = 1 for a non-zero state, as for
    # floats), and an all-zero state has none.
    b = defuzzify(np.array(state, dtype=object))
    assert b == beta and isinstance(b, sympy.Integer)


def test_defuzzification_adds_in_the_order_of_the_states_beyond_seven():
    # eq. 4.16's sums are taken in the order of n (defuzzify's docstring), also for N ≥ 8,
    # where numpy's own sum would add pairwise: here the two orders differ in the last bits.
    from functools import reduce

    s = np.array([1.0] + [3 * 2.0**-53] * 7)
    levels = np.arange(8) / 7
    total = reduce(lambda a, b: a + b, s.tolist())
    weighted = reduce(lambda a, b: a + b, (s * levels).tolist())
    assert float(defuzzify(s)) == weighted / total
    assert (s * levels).sum() / s.sum() != weighted / total      # numpy's pairwise order
