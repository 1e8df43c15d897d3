"""Every worked example of Chapter 4 (Examples 1–8), against the thesis's equations.

Each test cites the example. Where the printed number follows from the
equations, it is asserted (exactly, as a Rational, when the thesis prints exact
decimals). Where it does not, the recomputed value is asserted and a second
assertion pins the disagreement, so the errata page cannot silently drift.
"""

import numpy as np
import pytest
import sympy
from sympy import Rational as R

from fdes_theory.algebra import max_product_form, unobservable
from fdes_theory.automaton import controllability, event_next_states, next_state, observability
from fdes_theory.behavior import (
    DecisionTree,
    arbitrate,
    combine_outputs,
    deactivating_events,
    defuzzify,
    weighted_action,
)
from fdes_theory.membership import overlap, partition
from fdes_theory.structure import (
    event_matrices,
    inconsistency_matrix,
    reach_structure,
    undesired_transitions,
)
from fdes_theory.textbook import EXAMPLE4, EXAMPLE5, EXAMPLE8, PRINTED, example1


def dec(x):
    """A printed decimal as an exact Rational (0.504 -> 63/125)."""
    return np.vectorize(lambda v: sympy.Rational(str(v)), otypes=[object])(np.asarray(x))


@pytest.fixture
def ex():
    return example1(exact=True)


# --- Example 1 (§4.3.1, Fig. 4.2): eq. 4.4 and 4.5 -------------------------------------------

def test_example1_events_follow_the_reach_structure(ex):
    # Example 1 prints α¹, α², α³; they are the Fig. 5.3 patterns times 0.9, 0.3, 0.1.
    assert (ex.events[0] == dec([[0.9, 0, 0], [0.9, 0, 0], [0, 0.9, 0]])).all()
    assert (ex.events[1] == dec([[0, 0.3, 0]] * 3)).all()
    assert (ex.events[2] == dec([[0, 0.1, 0], [0, 0, 0.1], [0, 0, 0.1]])).all()


def test_example1_next_states_exact(ex):
    # Example 1: ṡ¹ = [0.63 0.18 0], ṡ² = [0 0.21 0], ṡ³ = [0 0.04 0.07], ṡ = [0.63 0.21 0.07].
    assert (event_next_states(ex.state, ex.events) == dec(PRINTED["ex1.event_next_states"])).all()
    assert (next_state(ex.state, ex.events) == dec(PRINTED["ex1.next_state"])).all()


# --- Example 2 (§4.3.1): eq. 4.6–4.9 --------------------------------------------------------

def test_example2_unobservable_forms_exact(ex):
    # Example 2 prints ά¹, ά², ά³ (the text labels the second one ά² twice; it means ά³).
    assert (unobservable(ex.events) == dec(PRINTED["ex2.unobservable"])).all()


def test_example2_observable_step_event1_and_3_match(ex):
    # Example 2: ṡ¹ = [0.504 0.144 0.04] and ṡ³ = [0.08 0.14 0.056] with d_e = 0.8.
    per = event_next_states(ex.state, ex.events, ex.degrees)
    assert (per[0] == dec([0.504, 0.144, 0.04])).all()
    assert (per[2] == dec([0.08, 0.14, 0.056])).all()


def test_example2_event2_third_component_is_misprinted(ex):
    # Example 2 prints ṡ² = [0.08 0.168 0.12]. By eq. 4.8 the third component is
    # max_n s_n·(d·α² ∪ d^c·ά²)[n, 3] = 0.2 · max(0.8·0, 0.2·1) = 0.04: only state 3
    # reaches state 3, through the identity part of ά², weighted by d^c = 0.2.
    per = event_next_states(ex.state, ex.events, ex.degrees)
    assert (per[1] == [R(2, 25), R(21, 125), R(1, 25)]).all()  # [0.08, 0.168, 0.04]
    assert per[1][2] != dec(0.12)
    # So the overall next state is [0.504 0.168 0.056], not the printed [0.504 0.168 0.12].
    s = next_state(ex.state, ex.events, ex.degrees)
    assert (s == dec([0.504, 0.168, 0.056])).all()
    assert (s != dec(PRINTED["ex2.next_state"])).any()


def test_example2_observability_from_the_printed_next_states(ex):
    # Example 2: O = 1 − (0.0254016 + 0.00816 + 0.00392)/(0.254 + 0.0282 + 0.0196) = 0.8758.
    # Eq. 4.9 applied to the *printed* ṡᵉ reproduces every printed term...
    printed = dec(PRINTED["ex2.event_next_states"])
    num = [max_product_form(s, ex.L, s) for s in printed]
    den = [max_product_form(s, np.full((3, 3), 1, dtype=object), s) for s in printed]
    assert num == list(dec(PRINTED["ex2.observability_numerator_terms"]))
    assert [float(d) for d in den] == pytest.approx(
        PRINTED["ex2.observability_denominator_terms"], abs=5e-5)  # printed rounded to 3–4 places
    assert float(observability(printed, ex.L)) == pytest.approx(PRINTED["ex2.observability"],
                                                                abs=5e-5)


def test_example2_observability_recomputed(ex):
    # ...but with ṡ² recomputed (third component 0.04), eq. 4.9 gives O = 244/275 = 0.8873.
    per = event_next_states(ex.state, ex.events, ex.degrees)
    O = observability(per, ex.L)
    assert O == R(244, 275)
    assert float(O) == pytest.approx(0.887273, abs=1e-6)
    assert abs(float(O) - PRINTED["ex2.observability"]) > 0.01


# --- Example 3 (§4.3.1): eq. 4.10 ------------------------------------------------------------

def test_example3_controllability_exact(ex):
    # Example 3: C = 1 − s∘W∘ṡᵀ = 0.8992 with the printed ṡ = [0.504 0.168 0.12].
    assert controllability(ex.state, dec(PRINTED["ex2.next_state"]), ex.W) == dec(0.8992)
    # With the recomputed ṡ = [0.504 0.168 0.056] the value is unchanged: the maximum
    # term is s₃·w₃₁·ṡ₁ = 0.2 · 0.504 in both cases.
    s = next_state(ex.state, ex.events, ex.degrees)
    assert controllability(ex.state, s, ex.W) == dec(0.8992)


# --- Example 4 (§4.3.3, Fig. 4.3): eq. 4.11–4.13 ---------------------------------------------

def test_example4_sensor_outputs_from_chosen_initial_states():
    # Example 4: ṡ_i1 = [0.09 0.3 0.42], ṡ_i2 = [0.08 0.72 0.1]. Fig. 4.3 is lost; with the
    # reach structure and the initial states of EXAMPLE4 (chosen for this) they are exact.
    g = reach_structure(3)
    for j in range(2):
        ev = event_matrices(g, dec(EXAMPLE4["possibilities"][j]))
        out = next_state(dec(EXAMPLE4["sensor_states"][j]), ev)
        assert (out == dec(PRINTED["ex4.sensor_outputs"][j])).all()


def test_example4_gamma_is_the_elementwise_mean():
    # Example 4: γ¹ = mean{0.09, 0.08} = 0.085, γ² = 0.51, γ³ = 0.26 (the text of eq. 4.13
    # writes max; the example and §4.3.3's sentence use the mean, our default).
    gamma = combine_outputs(dec(PRINTED["ex4.sensor_outputs"]))
    assert (gamma == dec(PRINTED["ex4.gamma"])).all()
    assert (combine_outputs(dec(PRINTED["ex4.sensor_outputs"]), "max")
            == dec([0.09, 0.72, 0.42])).all()


def test_example4_behaviour_state_cannot_be_reproduced_with_the_reach_structure():
    # Example 4 prints ṡ_i = [0.0255 0.1960 0.0780]. With the reach structure, components 1
    # and 3 are 0.085·max(s₁, s₂) and 0.26·max(s₂, s₃): they force max(s) = 0.3, and then
    # component 2 = max(0.085·s₃, 0.51·max(s), 0.26·s₁) = 0.153 for every such s.
    ev = event_matrices(reach_structure(3), dec(PRINTED["ex4.gamma"]))
    out = next_state(dec(EXAMPLE4["behavior_state"]), ev)
    assert (out == dec([0.0255, 0.153, 0.078])).all()
    # Exhaustively on a grid of current states: whenever components 1 and 3 match, 2 is 0.153.
    grid = [R(k, 20) for k in range(21)]
    for s in ([a, b, c] for a in grid for b in grid for c in grid):
        o = next_state(np.array(s, dtype=object), ev)
        if o[0] == dec(0.0255) and o[2] == dec(0.078):
            assert o[1] == dec(0.153)


# --- Example 5 (§4.4): the Arbiter, eq. 4.14–4.16 and 4.1 ------------------------------------

def test_example5_arbiter_steps_1_to_4():
    # Example 5: [state_2] = {B3}, [state_3] = {B1, B2}; B̂ = B2; [B̂] = {B2, B3}.
    p = EXAMPLE5["predicted"]
    assert (np.argmax(p, axis=1) + 1).tolist() == [3, 3, 2]
    win, coop = arbitrate(p, EXAMPLE5["priorities"], EXAMPLE5["angles"], EXAMPLE5["delta"])
    assert win + 1 == PRINTED["ex5.winner"]
    assert (np.flatnonzero(coop) + 1).tolist() == PRINTED["ex5.cooperative"]


def test_example5_step5_deactivating_events():
    # Example 5, Step 5: for B1 ∉ [B̂], α̃¹ uses max{0.12, 0.35, 0.42} = 0.42 and the other
    # events min{…} = 0.12 (eq. 4.14, 4.15), on the transitions of the structure.
    ev = deactivating_events(reach_structure(3), dec(EXAMPLE5["predicted"][0]))
    assert (ev == event_matrices(reach_structure(3), dec([0.42, 0.12, 0.12]))).all()


def test_example5_printed_executed_state_of_b1_is_impossible():
    # Example 5 prints ṡ̃₁ = [0.44 0.35 0.12], but every entry of α̃₁ is ≤ 0.42 and every
    # state component ≤ 1, so no component of s∘α̃ can exceed 0.42 (for any current state;
    # also with eq. 4.8, whose entries are ≤ max(0.8·0.42, 0.2)).
    ev = deactivating_events(reach_structure(3), EXAMPLE5["predicted"][0])
    bound = next_state(np.ones(3), ev).max()
    assert bound == pytest.approx(0.42)
    assert PRINTED["ex5.executed"][0][0] > bound


def test_example5_printed_executed_states_contradict_theorem1():
    # Example 5, Steps 4–5: the Arbiter puts B2, B3 in [B̂], so Σ̃_i = Σ_i for them and
    # Theorem 1 executes their predictions, ṡ̃_i = ṡ_i; eq. 4.16 then gives β₂ = 7/9 and
    # β₃ = 46/107. The example prints β₂ = 0.746 and β₃ = 0.588 instead: eq. 4.16 of the
    # printed ṡ̃₂, ṡ̃₃, which the example introduces with "let" and which differ from ṡ₂, ṡ₃.
    p = dec(EXAMPLE5["predicted"])
    _, coop = arbitrate(p, EXAMPLE5["priorities"], EXAMPLE5["angles"], EXAMPLE5["delta"])
    assert (np.flatnonzero(coop) + 1).tolist() == [2, 3]
    by_theorem1 = defuzzify(p[coop])
    assert by_theorem1.tolist() == [R(7, 9), R(46, 107)]
    printed = defuzzify(dec(PRINTED["ex5.executed"])[coop])
    assert [float(b) for b in printed] == pytest.approx(PRINTED["ex5.beta"][1:], abs=5e-4)
    assert all(abs(a - b) > 0.03 for a, b in zip(by_theorem1, printed))


def test_example5_beta_and_action():
    # Example 5: β₁ = 0.324, β₂ = 0.746, β₃ = 0.588 from the printed ṡ̃ (eq. 4.16) ...
    beta = defuzzify(dec(PRINTED["ex5.executed"]))
    assert beta.tolist() == [R(59, 182), R(53, 71), R(57, 97)]
    assert [float(b) for b in beta] == pytest.approx(PRINTED["ex5.beta"], abs=5e-4)
    # ... and A = 1.6∠55.665° (eq. 4.1). Recomputed: 1.6014∠55.671° from these β; the
    # printed angle is 0.006° off even with the rounded β (1.6011∠55.672°).
    mag, ang = weighted_action(beta, EXAMPLE5["magnitudes"], EXAMPLE5["angles"])
    assert mag == pytest.approx(1.601385, abs=1e-6)
    assert ang == pytest.approx(55.670942, abs=1e-6)
    assert round(mag, 1) == PRINTED["ex5.action"][0]
    assert abs(ang - PRINTED["ex5.action"][1]) == pytest.approx(0.006, abs=5e-4)


# --- Examples 6 and 7 (§4.4.1–4.4.2, Fig. 4.5, 4.6) ------------------------------------------

def test_example6_decision_tree_runs_anchoring_then_navigation():
    # Example 6: the navigation-and-pulling task runs anchoring (B4–B6), then navigate-to-goal
    # (B1–B3), each with its own modulator.
    tree = DecisionTree("navigation-and-pulling", ("anchoring", "navigate-to-goal"),
                        ("B4-B6", "B1-B3"), ("object-anchored", "at-goal"))
    assert tree.active(set())[1] == "B4-B6"
    assert tree.active({"object-anchored"})[1] == "B1-B3"


def test_a_decision_tree_descends_into_its_subtrees():
    # §4.4.2's multilevel decomposition, two levels deep: the first unfinished child runs; a
    # subtree runs its own first unfinished child, and once all of its children are done
    # (whether or not its own event has occurred) the parent moves on to its next child.
    sub = DecisionTree("anchoring", ("approach", "grip"), ("B4", "B5"), ("near", "gripped"))
    tree = DecisionTree("pulling", ("anchoring", "navigate"), (sub, "B1-B3"),
                        ("object-anchored", "at-goal"))
    assert tree.active(set()) == (("pulling", "anchoring", "approach"), "B4")
    assert tree.active({"near"}) == (("pulling", "anchoring", "grip"), "B5")
    assert tree.active({"near", "gripped"}) == (("pulling", "navigate"), "B1-B3")
    assert tree.active({"object-anchored"}) == (("pulling", "navigate"), "B1-B3")
    assert tree.active({"near", "gripped", "at-goal"}) is None


def test_example7_operation_counts():
    # Example 7: single level (M = 6, J = 18, N = 3): 810; two levels (M = 3, J = 9): 405.
    from fdes_theory.behavior import operation_count
    from fdes_theory.textbook import example_modulator

    single, per_level = example_modulator(3, 6), example_modulator(3, 3)
    assert (operation_count(single), operation_count(per_level)) == PRINTED["ex7.operations"]
    assert operation_count(single, formula=True) == 810


# --- Example 8 (§4.5.3–4.5.4, Fig. 4.7): eq. 4.18, 4.19, W ------------------------------------

def test_example8_L_from_overlaps_exact():
    # Example 8: λ₃₂ = λ₂₁ = 0.5, λ₃₁ = 0.25, L = [[0 .25 .75] [.25 0 .25] [.75 .25 0]].
    L = inconsistency_matrix(dec(EXAMPLE8["overlaps"]))
    assert (L == dec(PRINTED["ex8.L"])).all()


def test_example8_L_from_membership_functions():
    # Fig. 4.7(b) is lost; three equally spaced triangles cross at 0.5, as λ = 0.5 requires.
    f = partition(R(0), R(1), 3)
    lam = [overlap(f[0], f[1]), overlap(f[1], f[2])]
    assert lam == [R(1, 2), R(1, 2)]
    assert (inconsistency_matrix(np.array(lam, dtype=object)) == dec(PRINTED["ex8.L"])).all()


def test_example8_W_from_the_structure():
    # Example 8: direct transitions between states 1 and 3 are inhibited.
    assert (undesired_transitions(reach_structure(3)) == PRINTED["ex8.W"]).all()
