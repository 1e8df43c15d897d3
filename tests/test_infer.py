"""Inferring structures and states from printed numbers (fdes_theory.infer)."""

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from fdes_theory import strategies as fst
from fdes_theory.algebra import max_product
from fdes_theory.automaton import next_state
from fdes_theory.errors import FDESError
from fdes_theory.infer import (
    any_structure,
    count_structures,
    greatest_state,
    reach_family,
    search,
    search_patterns,
    textbook_verdicts,
)
from fdes_theory.structure import event_matrices, patterns, reach_structure
from fdes_theory.textbook import EXAMPLE1, EXAMPLE4, PRINTED, example1

R = sympy.Rational


@given(st.integers(1, 4).flatmap(lambda n: st.tuples(
    fst.fuzzy_arrays((n,), exact=True), fst.fuzzy_arrays((n, 2 * n), exact=True),
    fst.fuzzy_arrays((2 * n,), exact=True))))
@settings(max_examples=40)
def test_greatest_state_is_the_greatest_solution(args):
    # The greatest-solution law of max-product relational equations, in exact arithmetic:
    # t = s ∘ A always has a solution, the returned one reproduces t exactly and lies above
    # every solution (above s in particular); a None answer means no state solves it.
    s, a, t_other = args
    t = max_product(s, a)
    g = greatest_state(a, t)
    assert g is not None
    assert list(max_product(g, a)) == list(t)
    assert all(x >= y for x, y in zip(g, s, strict=True))
    h = greatest_state(a, t_other)
    if h is None:
        assert list(max_product(s, a)) != list(t_other)
    else:
        assert list(max_product(h, a)) == list(t_other)


@given(st.integers(1, 3).flatmap(lambda n: st.tuples(
    fst.fuzzy_arrays((n,), exact=True), fst.fuzzy_arrays((n, n), exact=True),
    st.sampled_from([R(1, 100), R(1, 20)]))))
@settings(max_examples=30)
def test_tolerance_accepts_what_lies_within_it(args):
    s, a, tol = args
    t = max_product(s, a)
    shifted = np.array([min(max(v + tol * (-1) ** k, 0 * v), 0 * v + 1)
                        for k, v in enumerate(t)], dtype=object)
    g = greatest_state(a, shifted, tol=tol)
    assert g is not None
    assert all(abs(x - y) <= tol for x, y in zip(max_product(g, a), shifted, strict=True))


def test_example1_pins_the_structure_of_fig_4_2():
    # §4.3.1, Example 1: the printed ṡ¹, ṡ², ṡ³ from s = [0.4, 0.7, 0.2] admit only the
    # reach structure with down = up = 1 (Fig. 5.3) among the reach family.
    ex = example1(exact=True)
    ms = search(ex.possibilities, sympy_printed("ex1.event_next_states"), reach_family(3),
                state=ex.state, per_event=True)
    assert [m.label for m in ms if m.consistent] == ["reach(down=1, up=1)"]
    # and with the state unknown the greatest state behind them is at least the printed one
    m = search(ex.possibilities, sympy_printed("ex1.event_next_states"), reach_family(3),
               per_event=True)[0]
    assert m.consistent and all(x >= y for x, y in zip(m.state, ex.state, strict=True))


def sympy_printed(key):
    return np.array([[sympy.nsimplify(v) for v in row] for row in PRINTED[key]], dtype=object)


def test_example4_sensor_outputs_come_from_the_reach_structure():
    # §4.3.3, Example 4: the printed ṡ_i1, ṡ_i2 (two decimals) are reproduced by the reach
    # structure of Fig. 5.3 from some state; textbook.EXAMPLE4's chosen states are such states.
    tol = 0.005
    for j in range(2):
        ms = search(EXAMPLE4["possibilities"][j], PRINTED["ex4.sensor_outputs"][j],
                    reach_family(3), tol=tol)
        fig = [m for m in ms if m.label == "reach(down=1, up=1)"][0]
        assert fig.consistent
        assert all(x >= y - 1e-12 for x, y in zip(fig.state, EXAMPLE4["sensor_states"][j],
                                                  strict=True))


@given(st.integers(0, 511), fst.fuzzy_arrays((3,)), fst.fuzzy_values(), fst.fuzzy_values())
@settings(max_examples=30)
def test_search_patterns_finds_the_pattern_that_made_the_numbers(code, s, c, d):
    bits = np.array([(code >> k) & 1 for k in range(9)], dtype=bool).reshape(1, 3, 3)
    from fdes_theory.automaton import event_next_states

    t = event_next_states(s, event_matrices(bits, [c]), [d])[0]
    assert code in search_patterns(c, t, s, degree=d, tol=1e-12)


@given(st.integers(1, 3).flatmap(lambda n: st.tuples(
    st.just(n), fst.fuzzy_arrays((n,), exact=True), fst.fuzzy_arrays((n,), exact=True),
    st.lists(st.booleans(), min_size=n ** 3, max_size=n ** 3))))
@settings(max_examples=40)
def test_any_structure_finds_a_structure_whenever_one_exists(args):
    # Soundness and completeness: numbers made by some structure are explained, and the
    # returned state, with a structure built from it, reproduces them exactly.
    n, s, c, bits = args
    p = np.array(bits, dtype=bool).reshape(n, n, n)
    t = next_state(s, event_matrices(p, c))
    found = any_structure(c, t, n)
    assert found is not None
    # build the witness structure: each positive component from one (event, state) pair
    q = np.zeros((n, n, n), dtype=bool)
    for m in range(n):
        if t[m] == 0:
            continue
        e, k = next((e, k) for e in range(n) for k in range(n) if found[k] * c[e] == t[m])
        q[e, k, m] = True
    assert list(next_state(found, event_matrices(q, c))) == list(t)


def test_any_structure_rejects_memberships_above_one():
    assert any_structure([0.5], [0.6], 1) is None
    assert any_structure([0.5, 0.5], [0.3, 0.2, 0.1], 2) is None   # three values, two states
    assert any_structure([0.5, 0.5], [0.3, 0.2, 0.1], 3) is not None


@pytest.mark.parametrize("call, pattern", [
    (lambda: greatest_state([[0.5]], [0.1, 0.2]), r"target: expected 1 components"),
    (lambda: greatest_state([[0.5]], [0.1], tol=-1), r"tol: expected a tolerance ≥ 0"),
    (lambda: search_patterns(0.5, [0] * 4, [0] * 4), r"N ≤ 3"),
    (lambda: search([0.5, 0.5], [0.1, 0.1, 0.1], reach_family(2)), r"target: expected 2"),
])
def test_bad_input(call, pattern):
    with pytest.raises(FDESError, match=pattern):
        call()


def test_reach_family_contains_fig_5_3():
    fam = dict(reach_family(3))
    assert (patterns(fam["reach(down=1, up=1)"]) == patterns(reach_structure(3))).all()
    assert len(fam) == 4


def test_errata_verdicts():
    # The verdicts of the errata page (book/errata.md), each a computed search.
    v = {x["key"]: x for x in textbook_verdicts()}
    # Example 2 (§4.3.1): no pattern of α² yields the printed ṡ² = [0.08, 0.168, 0.12]
    # under eq. 4.8 from s = [0.4, 0.7, 0.2]; Fig. 4.2's patterns do yield ṡ¹ and ṡ³.
    assert v["ex2.event_next_states"]["explained"] is False
    assert "0, " in v["ex2.event_next_states"]["verdict"]
    assert v["ex2.next_state"]["explained"] is False
    # The denominator terms of O and the angle of A are rounding.
    assert v["ex2.observability_denominator_terms"]["rounding"] is True
    assert v["ex5.action"]["rounding"] is True
    # Example 4: no reach structure gives the printed ṡ_i; an arbitrary one can.
    assert v["ex4.next_state"]["explained"] is True
    assert "Reach structures that fit: none" in v["ex4.next_state"]["verdict"]
    # Example 5: 0.44 > max(ṡ₁) = 0.42 cannot come from any structure; Theorem 1 rules out
    # executed states of cooperative behaviours that differ from their predictions.
    assert v["ex5.executed[0]"]["explained"] is False
    assert v["ex5.executed[1:]"]["explained"] is False


def test_example1_float_events_match():
    # The float data of Example 1 gives the same verdict as the exact data.
    ms = search(EXAMPLE1.possibilities, PRINTED["ex1.event_next_states"], reach_family(3),
                state=EXAMPLE1.state, per_event=True, tol=1e-12)
    assert [m.label for m in ms if m.consistent] == ["reach(down=1, up=1)"]


@given(st.integers(1, 2).flatmap(lambda n: st.tuples(
    st.just(n), st.integers(1, 2), fst.fuzzy_arrays((n,), exact=True),
    fst.fuzzy_arrays((2,), exact=True), fst.fuzzy_arrays((2,), exact=True),
    st.integers(0, 2 ** (2 * n * n) - 1), st.booleans())))
@settings(max_examples=25)
def test_count_structures_agrees_with_brute_force(args):
    # The pruned count equals the plain enumeration of every structure (N, E ≤ 2, exact),
    # with and without eq. 4.8; the target is made by one structure, so the count is ≥ 1.
    from fdes_theory.automaton import next_state as ns

    n, e, s, c, d, code, weighted = args
    c, d = c[:e], (d[:e] if weighted else None)
    k = e * n * n

    def structure(code):
        return np.array([(code >> b) & 1 for b in range(k)], dtype=bool).reshape(e, n, n)

    t = ns(s, event_matrices(structure(code % 2 ** k), c), d)
    brute = sum(list(ns(s, event_matrices(structure(x), c), d)) == list(t)
                for x in range(2 ** k))
    assert brute >= 1
    assert count_structures(c, t, s, degrees=d) == brute


def test_count_structures_example1_and_2():
    # §4.3.1: from s = [0.4, 0.7, 0.2], ṡ = [0.63, 0.21, 0.07] (Example 1) has exactly the
    # structures whose edges into each state keep its printed term the largest:
    # 2^8 · 2^6 · 2^3 of them. Example 2's printed ṡ = [0.504, 0.168, 0.12] has none (eq. 4.8).
    assert count_structures(EXAMPLE1.possibilities, PRINTED["ex1.next_state"], EXAMPLE1.state,
                            tol=1e-9) == 2 ** 17
    assert count_structures(EXAMPLE1.possibilities, PRINTED["ex2.next_state"], EXAMPLE1.state,
                            degrees=EXAMPLE1.degrees, tol=5e-4) == 0


@given(fst.reach_structures(max_states=4), st.data())
@settings(max_examples=30)
def test_search_finds_the_reach_structure_that_made_the_numbers(g, data):
    # Completeness over the reach family: numbers made by a reach structure from some state
    # are explained by that structure (its label is among the consistent ones), exactly.
    n = g.number_of_nodes()
    s = data.draw(fst.fuzzy_arrays((n,), exact=True))
    c = data.draw(fst.fuzzy_arrays((n,), exact=True))
    t = next_state(s, event_matrices(g, c))
    fam = reach_family(n)
    same = [label for label, h in fam if (patterns(h) == patterns(g)).all()]
    ok = {m.label for m in search(c, t, fam) if m.consistent}
    assert set(same) <= ok
    assert same  # reach_structures() draws members of the family
