"""ART2 (Carpenter & Grossberg 1987), the long-term memory of §7.3."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fdes_theory.art2 import ART2, ART2Params
from fdes_theory.errors import FDESError

# Table 7.1 (§7.4.1): red, green and golden apples and an orange.
TABLE_7_1 = np.array([
    [0.6583, 0.1394, 0.1335, 0.5361, 0.0761, 0.6307],
    [0.7419, 0.3517, 0.2101, 0.3238, 0.1174, 0.6806],
    [0.8107, 0.7, 0.1396, 0.0244, 0.0642, 0.629],
    [0.9102, 0.602, 0.0788, 0.0736, 0.1597, 0.7233],
])

vectors = st.lists(st.floats(0.05, 1.0), min_size=6, max_size=6).map(np.array)


def test_a_familiar_pattern_resonates_and_a_new_one_recruits_a_category():
    net = ART2(6)
    first = net.learn(TABLE_7_1[0])
    assert first.new and first.category == 0 and net.n_categories == 1
    again = net.present(TABLE_7_1[0] * (1 + 0.01 * np.array([1, -1, 1, -1, 1, -1])))
    assert again.category == 0 and again.match >= net.params.rho
    assert net.present(TABLE_7_1[2]).category is None
    second = net.learn(TABLE_7_1[2])
    assert second.new and second.category == 1 and net.n_categories == 2


def test_table_7_1_objects_and_the_default_vigilance():
    """At ρ = 0.995 (CH7) the golden apple and the orange share a category: their feature
    directions match to ‖r‖ ≈ 0.9975; at ρ = 0.999 all four objects are told apart."""
    net = ART2(6)
    assert [net.learn(z).category for z in TABLE_7_1] == [0, 1, 2, 2]
    strict = ART2(6, ART2Params(rho=0.999))
    assert [strict.learn(z).category for z in TABLE_7_1] == [0, 1, 2, 3]
    assert [strict.present(z).category for z in TABLE_7_1] == [0, 1, 2, 3]


def test_an_uncommitted_node_always_passes_the_vigilance_test():
    """With zero top-down weights p = u, so ‖r‖ = 1 (up to e): even at ρ = 1 − 1e-6."""
    net = ART2(3, ART2Params(rho=1 - 1e-6))
    assert net.learn([0.2, 0.3, 0.9]).new
    assert net.learn([0.9, 0.3, 0.2]).new
    assert net.n_categories == 2


@given(vectors, st.floats(0.1, 10.0))
def test_a_learned_pattern_resonates_at_any_scale(z, k):
    """F1 normalises its input (x = w/‖w‖): the category depends on direction only."""
    net = ART2(6)
    net.learn(z)
    assert net.present(z * k).category == 0


@given(vectors, vectors)
def test_present_does_not_learn(a, b):
    net = ART2(6)
    net.learn(a)
    before = net.top_down.copy(), net.bottom_up.copy()
    net.present(b)
    assert np.array_equal(net.top_down, before[0]) and np.array_equal(net.bottom_up, before[1])


@given(vectors)
def test_fast_learning_stores_u_over_one_minus_d(z):
    """After fast learning, both weight vectors equal u/(1 − d): norm 1/(1 − d) = 10 (and so
    after the first presentation under the mean rule, which stores the lone u/(1 − d))."""
    net = ART2(6, ART2Params(learning="fast"))
    net.learn(z)
    assert np.linalg.norm(net.top_down[0]) == pytest.approx(1 / (1 - net.params.d), rel=1e-6)
    assert np.array_equal(net.top_down, net.bottom_up)
    net = ART2(6, ART2Params(learning="mean"))
    net.learn(z)
    assert np.linalg.norm(net.top_down[0]) == pytest.approx(1 / (1 - net.params.d), rel=1e-6)
    assert np.array_equal(net.top_down, net.bottom_up)


def test_a_lower_vigilance_merges_what_a_higher_one_separates():
    loose = ART2(6, ART2Params(rho=0.9))
    strict = ART2(6, ART2Params(rho=0.999))
    for z in TABLE_7_1:
        loose.learn(z)
        strict.learn(z)
    assert loose.n_categories == 1 < strict.n_categories == 4


@pytest.mark.parametrize(("make", "match"), [
    (lambda: ART2Params(c=0.2, d=0.9), r"c, d: expected c·d/\(1 − d\) ≤ 1"),
    (lambda: ART2Params(d=1.0), r"d: expected a number in \(0, 1\)"),
    (lambda: ART2Params(rho=0.0), "rho: expected a vigilance"),
    (lambda: ART2(0), "n_inputs: expected a whole number ≥ 1"),
    (lambda: ART2(3).learn([1, 2]), "pattern: expected 3 numbers"),
    (lambda: ART2(2).present([1, -2]), "pattern: expected numbers ≥ 0"),
    (lambda: ART2(2).prototype(0), "category: expected one of"),
])
def test_bad_input_is_reported_by_name(make, match):
    with pytest.raises(FDESError, match=match):
        make()


@given(vectors)
def test_f1_settles_at_the_fixed_point_of_its_equations(z):
    """Without an F2 winner: u = v/‖v‖, v = f(x) + b f(q), x = w/‖w‖, w = I + a u, q = u/‖u‖
    (Carpenter & Grossberg 1987, the F1 equations at equilibrium)."""
    net = ART2(6)
    P = net.params
    u, p = net._f1(z, np.zeros(6))
    unit = lambda v: v / np.linalg.norm(v)  # noqa: E731
    f = lambda s: np.where(s >= P.theta, s, 0.0)  # noqa: E731
    x = unit(z + P.a * u)
    v = f(x) + P.b * f(unit(p))
    assert np.allclose(u, unit(v), atol=1e-6)
    assert np.array_equal(p, u)


def test_mean_learning_averages_the_presentations_fast_learning_follows_the_latest():
    """§7.3 learns an object for several cycles 'to increase robustness of the learned feature
    vector': under learning="mean" the prototype is the mean of the lone sights, so it lies
    between two noisy sights of one object. Under fast learning the chosen category's own
    feedback (d = 0.9) holds F1 near what it learned first, so a second sight hardly moves it."""
    a = np.array([0.8, 0.3, 0.05, 0.6, 0.1, 0.4])
    b = a + np.array([0.03, -0.02, 0.01, -0.03, 0.02, 0.0])
    lone = {}
    for z in (a, b):
        net = ART2(6, ART2Params(rho=0.99, learning="fast"))
        net.learn(z)
        lone[tuple(z)] = net.prototype(0)
    mean = ART2(6, ART2Params(rho=0.99, learning="mean"))
    fast = ART2(6, ART2Params(rho=0.99, learning="fast"))
    for net in (mean, fast):
        assert [net.learn(z).category for z in (a, b)] == [0, 0]
        assert net.presentations.tolist() == [2]
    mid = (lone[tuple(a)] + lone[tuple(b)]) / 2
    assert np.allclose(mean.prototype(0), mid / np.linalg.norm(mid), atol=1e-9)
    to_a, to_b = (np.linalg.norm(fast.prototype(0) - lone[tuple(z)]) for z in (a, b))
    assert to_a < 0.2 * to_b


def test_learning_rule_is_checked_by_name():
    with pytest.raises(FDESError, match="learning: expected one of 'fast', 'mean'"):
        ART2Params(learning="slow")
