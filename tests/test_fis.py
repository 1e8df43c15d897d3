"""Chapter 3: the Mamdani inference of eq. 3.6, the rule tables of eq. 3.7–3.10
(against Tables 3.1–3.2 as printed), the motor schemas of eq. 3.1–3.5 and the
three coordination methods of §3.4.2.

The inference is checked against scikit-fuzzy's Mamdani ``ControlSystem``
(min-AND, min implication, max aggregation, centroid). Monotonicity laws follow
the heuristics of §3.3.1; where max-min-centroid inference breaks one (it
does, by ~1e-4, for three of the four FISs) the counterexample is pinned and
the law is tested at rule-firing level instead.
"""

import itertools
import re
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import trapezoid

from fdes_theory.apps import fuzzy_schemas as fz
from fdes_theory.apps.fuzzy_schemas import (
    CH3_PARAMS,
    METHODS,
    Ch3Params,
    angle_difference,
    avoid_obstacle,
    conventional_weights,
    coordinate,
    fis_inputs,
    fuzzy_weights,
    go_to_target,
    motor_schemas,
    obstacle_force,
    route_follow,
    unmodulated_weights,
    wall_follow,
)
from fdes_theory.errors import FDESTypeError, FDESValueError
from fdes_theory.fis import (
    FIS,
    firing_strengths,
    infer,
    output_levels,
    output_membership,
    rules_fs_o,
    rules_fs_r,
    rules_fs_t,
    rules_fs_w,
)
from fdes_theory.membership import PiecewiseLinear, partition, triangle

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import skfuzzy.control as ctrl

TE, VE = FDESTypeError, FDESValueError
P = CH3_PARAMS
pytestmark = pytest.mark.filterwarnings(  # scikit-fuzzy 0.5 calls np.maximum(a, b, out)
    "ignore:Passing more than 2 positional arguments:DeprecationWarning")

# --- Tables 3.1 and 3.2 as printed (§3.4.1), q of Y_q, 1-based ------------------------------
# Table 3.1(a), FS_O, "Rules generated with (3.7)": rows X_11..X_13 (z1^O), columns X_21..X_23.
TABLE_3_1A = [[3, 4, 5],
              [2, 3, 4],
              [1, 2, 3]]
# Table 3.1(b), FS_W, "Rules generated with (3.8)": same layout.
TABLE_3_1B = [[3, 5, 3],
              [2, 4, 2],
              [1, 3, 1]]
# Table 3.2(a), FS_R, "Rules generated with (3.9)": rows (X_2m, X_3l) in the order
# (1,1), (1,2), (1,3), (2,1), …, (3,3); columns X_11..X_13 (z1^R).
TABLE_3_2A = [[3, 4, 5], [2, 3, 4], [1, 2, 3],
              [4, 5, 6], [3, 4, 5], [2, 3, 4],
              [5, 6, 7], [4, 5, 6], [3, 4, 5]]
# Table 3.2(b), FS_T, "Rules generated with (3.10)": same layout.
TABLE_3_2B = [[5, 4, 3], [4, 3, 2], [3, 2, 1],
              [6, 5, 4], [5, 4, 3], [4, 3, 2],
              [7, 6, 5], [6, 5, 4], [5, 4, 3]]


def as_printed(table):
    """A 0-based (N1, N2[, N3]) table in the layout of Tables 3.1–3.2, 1-based."""
    t = np.asarray(table) + 1
    return t if t.ndim == 2 else t.transpose(1, 2, 0).reshape(-1, t.shape[0])


def disagreements(generated, printed):
    g, p = as_printed(generated), np.asarray(printed)
    return [(r, c, int(p[r, c]), int(g[r, c])) for r, c in zip(*np.nonzero(g != p))]


PRINTED = [
    pytest.param(rules_fs_o, TABLE_3_1A, id="Table3.1a-FS_O-eq3.7"),
    pytest.param(rules_fs_w, TABLE_3_1B, id="Table3.1b-FS_W-eq3.8"),
    pytest.param(rules_fs_r, TABLE_3_2A, id="Table3.2a-FS_R-eq3.9"),
    pytest.param(rules_fs_t, TABLE_3_2B, id="Table3.2b-FS_T-eq3.10"),
]


# --- rule tables: formulas, printed tables, laws ---------------------------------------------

def test_formulas_by_hand_for_the_thesis_sizes():
    # §3.4.1: N = 3 for every input. Eq. 3.7: q = (4 − n) + (m − 1) = 3 − n + m; eq. 3.8 with
    # N2/2 = 1.5: m = 1 → 4 − n, m = 2 → (4 − n) + 2(3 − 2), m = 3 → 4 − n; eq. 3.9:
    # q = n + m − l + 2; eq. 3.10: q = 6 − n + m − l.
    n, m, l = np.indices((3, 3, 3)) + 1
    assert (rules_fs_o() + 1 == (3 - n + m)[:, :, 0]).all()
    assert (rules_fs_w() + 1 == np.where(m == 2, 6 - n, 4 - n)[:, :, 0]).all()
    assert (rules_fs_r() + 1 == n + m - l + 2).all()
    assert (rules_fs_t() + 1 == 6 - n + m - l).all()


@pytest.mark.parametrize("rules, printed", PRINTED)
def test_generated_table_equals_the_printed_one(rules, printed):
    # §3.4.1, Tables 3.1–3.2 (transcribed above from the OCR text, cell by cell).
    assert as_printed(rules()).tolist() == printed


@pytest.mark.parametrize("rules, printed", PRINTED)
def test_printed_tables_have_no_disagreement_to_pin(rules, printed):
    # Errata pin: every cell of Tables 3.1–3.2 follows eq. 3.7–3.10. If a re-transcription
    # finds one that does not, it belongs in its own test and on the errata page.
    assert disagreements(rules(), printed) == []


def test_number_of_output_sets_matches_section_3_4_1():
    # §3.4.1: "the number of MFs for β_O and β_W is 5 whereas it is 7 for β_R and β_T".
    assert [int(t.max()) + 1 for t in (rules_fs_o(), rules_fs_w(), rules_fs_r(), rules_fs_t())] \
        == [5, 5, 7, 7]
    assert [len(f.outputs) for f in (P.fs_o, P.fs_w, P.fs_r, P.fs_t)] == [5, 5, 7, 7]


SIZES = st.integers(1, 5)


@given(SIZES, SIZES, SIZES)
def test_output_set_counts_and_coverage_for_any_sizes(n1, n2, n3):
    # max q of eq. 3.7–3.10; every set from Y_1 up is used (FS_W: when N1 ≥ 2, since its
    # z2 term only adds even numbers).
    cases = [(rules_fs_o(n1, n2), n1 + n2 - 1, True),
             (rules_fs_w(n1, n2), n1 + 2 * (-(-n2 // 2) - 1), n1 >= 2 or n2 == 1),
             (rules_fs_r(n1, n2, n3), n1 + n2 + n3 - 2, True),
             (rules_fs_t(n1, n2, n3), n1 + n2 + n3 - 2, True)]
    for table, k, covers in cases:
        assert table.min() == 0 and table.max() + 1 == k
        if covers:
            assert set(np.unique(table)) == set(range(k))


def steps(table, axis):
    return np.diff(table, axis=axis)


@given(SIZES, SIZES, SIZES)
def test_tables_are_monotone_the_way_the_heuristics_say(n1, n2, n3):
    # §3.3.2: FS_O: q falls with n (z1 distance), rises with m (z2 angle); FS_W: falls with n,
    # rises with m up to the 90° set, then falls; FS_R: rises with n, m, falls with l;
    # FS_T: falls with n, rises with m, falls with l. Every step is exactly ±1 (O, R, T).
    o, r, t = rules_fs_o(n1, n2), rules_fs_r(n1, n2, n3), rules_fs_t(n1, n2, n3)
    assert (steps(o, 0) == -1).all() and (steps(o, 1) == 1).all()
    assert (steps(r, 0) == 1).all() and (steps(r, 1) == 1).all() and (steps(r, 2) == -1).all()
    assert (steps(t, 0) == -1).all() and (steps(t, 1) == 1).all() and (steps(t, 2) == -1).all()
    w = rules_fs_w(n1, n2)
    assert (steps(w, 0) == -1).all()
    peak = -(-n2 // 2)  # ⌈N2/2⌉, 1-based
    assert (steps(w[:, :peak], 1) >= 0).all() and (steps(w[:, peak - 1:], 1) <= 0).all()
    if n2 % 2:
        assert (w[:, ::-1] == w).all()  # symmetric about the 90° set


def test_fs_w_peak_is_the_middle_set_not_m_equal_n2_over_2():
    # §3.3.2 after eq. 3.8: "f_2m^W is centered on 90° for m = N2/2". With N2 = 3 (§3.4.1)
    # N2/2 = 1.5 is no index; the table peaks at m = 2 = ⌈N2/2⌉, reached through the second
    # branch (m > N2/2) of eq. 3.8. Errata: read ⌈N2/2⌉.
    w = rules_fs_w(3, 3) + 1
    assert (w.argmax(axis=1) + 1 == 2).all()
    assert 3 / 2 not in (1, 2, 3)


def test_rule_order_is_the_thesis_i():
    # §3.3.2, eq. 3.9: i = N2 N3 (n − 1) + N3 (m − 1) + l. At the sets' peaks exactly one rule
    # fires, and it is rule i (1-based) of the flat table.
    peaks = [[f.xs[int(np.argmax(f.ys))] for f in mfs] for mfs in P.fs_r.inputs]
    for n, m, l in itertools.product(range(1, 4), repeat=3):
        w = firing_strengths(P.fs_r, [peaks[0][n - 1], peaks[1][m - 1], peaks[2][l - 1]])
        i = 9 * (n - 1) + 3 * (m - 1) + l
        assert np.flatnonzero(w).tolist() == [i - 1] and w[i - 1] == 1
        assert P.fs_r.rules[i - 1] + 1 == (n - 1) + (m - 1) + (3 - (l - 1))


# --- eq. 3.6 against scikit-fuzzy ------------------------------------------------------------

def skfuzzy_system(fis, universes, out_universe):
    """The same FIS as a scikit-fuzzy Mamdani system (min-AND, max aggregation, centroid)."""
    ants = []
    for j, (mfs, u) in enumerate(zip(fis.inputs, universes)):
        a = ctrl.Antecedent(u, f"z{j}")
        for n, f in enumerate(mfs):
            a[str(n)] = f(u)
        ants.append(a)
    out = ctrl.Consequent(out_universe, "beta", defuzzify_method="centroid")
    for k, f in enumerate(fis.outputs):
        out[str(k)] = f(out_universe)
    rules = []
    for idx, q in zip(itertools.product(*(range(len(m)) for m in fis.inputs)), fis.rules):
        cond = ants[0][str(idx[0])]
        for a, n in zip(ants[1:], idx[1:]):
            cond = cond & a[str(n)]
        rules.append(ctrl.Rule(cond, out[str(q)]))
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)


def skfuzzy_infer(sim, z):
    sim.inputs({f"z{j}": float(v) for j, v in enumerate(z)})
    sim.compute()
    return sim.output["beta"]


# scikit-fuzzy samples f(β) at M points and integrates the interpolant exactly, so it misses
# only the kinks that fall between samples: an O(h²) error, h = 1/(M − 1). Every breakpoint of
# every set lies on its universe, so nothing else differs. Measured ≤ 3 h² on 1200 random
# inputs; we allow 20 h².
OUT = np.linspace(0, 1, 1201)  # holds k/4 and k/6: every breakpoint of Y^O and Y^R
TOL = 20 * (OUT[1] - OUT[0]) ** 2
U = {"dist": np.linspace(0, 2500, 2501), "angle": np.linspace(0, 180, 1801),
     "sub": np.linspace(0, 3500, 3501), "target": np.linspace(0, 4500, 4501)}
CH3_UNIVERSES = {"fs_o": ("dist", "angle"), "fs_w": ("dist", "angle"),
                 "fs_r": ("sub", "dist", "angle"), "fs_t": ("target", "dist", "angle")}


@pytest.fixture(scope="module")
def sk_ch3():
    return {name: skfuzzy_system(getattr(P, name), [U[u] for u in us], OUT)
            for name, us in CH3_UNIVERSES.items()}


@pytest.mark.parametrize("name", list(CH3_UNIVERSES))
@settings(max_examples=25)
@given(data=st.data())
def test_chapter3_fis_matches_skfuzzy(sk_ch3, name, data):
    z = [data.draw(st.floats(U[u][0], U[u][-1]), label=u) for u in CH3_UNIVERSES[name]]
    assert infer(getattr(P, name), z) == pytest.approx(skfuzzy_infer(sk_ch3[name], z), abs=TOL)


@st.composite
def random_fis(draw):
    """A small FIS with arbitrary triangles (breakpoints on a grid) and an arbitrary table."""
    def tri(scale):
        a, b, c = sorted(draw(st.lists(st.integers(0, 100), min_size=3, max_size=3,
                                       unique=True)))
        kind = draw(st.sampled_from(["full", "left", "right"]))
        a, b, c = (a, a, c) if kind == "left" else (a, c, c) if kind == "right" else (a, b, c)
        return triangle(a * scale, b * scale, c * scale)

    shape = draw(st.lists(st.integers(1, 3), min_size=1, max_size=2))
    inputs = tuple(tuple(tri(1) for _ in range(n)) for n in shape)
    k = draw(st.integers(1, 4))
    outputs = tuple(tri(0.01) for _ in range(k))
    rules = draw(st.lists(st.integers(0, k - 1), min_size=int(np.prod(shape)),
                          max_size=int(np.prod(shape))))
    return FIS(inputs, outputs, rules, (0, 1))


def grid_tolerance(fis, grid, area):
    """Centroid error bound of a sampled f(β) whose breakpoints lie on the grid.

    Sampling cuts each of the ≤ 2K² kinks of f(β), losing ≤ jump·h²/8 of area there (jump ≤
    twice the steepest slope of an output set); divided by the area, that bounds the centroid.
    """
    slope = max(np.abs(np.diff(g.ys) / np.diff(g.xs)).max() for g in fis.outputs)
    return 2 * len(fis.outputs) ** 2 * 2 * slope * (grid[1] - grid[0]) ** 2 / 8 / area


@settings(max_examples=30)
@given(fis=random_fis(), data=st.data())
def test_any_fis_matches_skfuzzy(fis, data):
    z = [data.draw(st.floats(0, 100)) for _ in fis.inputs]
    beta = infer(fis, z)
    if output_levels(fis, z).max() == 0:  # nothing fires: no centroid (skfuzzy raises)
        assert np.isnan(beta)
        return
    out = np.linspace(0, 1, 1001)
    sim = skfuzzy_system(fis, [np.linspace(0, 100, 101)] * len(fis.inputs), out)
    area = trapezoid(output_membership(fis, z, out), out)
    assert beta == pytest.approx(skfuzzy_infer(sim, z), abs=grid_tolerance(fis, out, area))


@settings(max_examples=20)
@given(fis=random_fis(), data=st.data())
def test_exact_centroid_equals_a_very_fine_grid(fis, data):
    # eq. 3.6 by brute force: trapezoid rule on 200 001 points of f(β).
    z = np.array([data.draw(st.floats(0, 100)) for _ in fis.inputs])
    assume(output_levels(fis, z).max() > 0)
    y = np.linspace(0, 1, 200_001)
    f = output_membership(fis, z, y)
    area = trapezoid(f, y)
    assert infer(fis, z) == pytest.approx(trapezoid(y * f, y) / area,
                                          abs=grid_tolerance(fis, y, area))


def test_tiny_firing_level_keeps_its_centroid():
    # Found by hypothesis: a level of 4e-271 puts the falling kink of the clipped triangle
    # within rounding of its end; f(β) is then a flat-topped sliver whose centroid is the
    # triangle's middle, 0.01 (a first version returned 0.00778).
    fis = FIS(((triangle(0, 1, 2),),), (triangle(0, 0.01, 0.02),), [0], (0, 1))
    for z in (4.214894022941272e-271, 1e-17, 0.5):
        assert infer(fis, [z]) == pytest.approx(0.01, abs=1e-15)


def test_batch_equals_one_by_one():
    rng = np.random.default_rng(0)
    z = rng.uniform([0, 0, 0], [3500, 2500, 180], size=(4, 5, 3))
    batch = infer(P.fs_r, z)
    assert batch.shape == (4, 5)
    assert np.allclose(batch, [[infer(P.fs_r, v) for v in row] for row in z], atol=1e-14)


def test_one_set_at_full_strength_gives_its_centroid():
    # eq. 3.6 with one rule firing at 1: the centroid of Y_q itself. For partition(0, 1, 5):
    # Y_1 is the right triangle on [0, 1/4] (centroid 1/12), Y_3 the triangle at 1/2.
    assert infer(P.fs_o, [2000, 0]) == pytest.approx(1 / 12, abs=1e-15)   # far, behind: Y_1
    assert infer(P.fs_o, [1000, 90]) == pytest.approx(0.5, abs=1e-15)     # Y_3
    assert infer(P.fs_o, [0, 180]) == pytest.approx(11 / 12, abs=1e-15)   # near, in front: Y_5


def test_no_rule_fires_gives_nan():
    fis = FIS((((triangle(0, 1, 2)),),), (triangle(0, 0.5, 1),), [0], (0, 1))
    assert np.isnan(infer(fis, [5.0]))
    assert np.isnan(infer(fis, [[5.0], [1.0]])[0]) and infer(fis, [[5.0], [1.0]])[1] == 0.5


# --- monotonicity (§3.3.1 heuristics) --------------------------------------------------------

def mean_q(fis, z):
    """The firing-weighted mean output index Σ q_i P_i(Z) / Σ P_i(Z) (rule-firing level)."""
    w = firing_strengths(fis, z)
    return (w * np.array(fis.rules)).sum(-1) / w.sum(-1)


RANGES = {"fs_o": [(-100, 2200), (0, 180)], "fs_w": [(-100, 2200), (0, 180)],
          "fs_r": [(-100, 3200), (-100, 2200), (0, 180)],
          "fs_t": [(-100, 4200), (-100, 2200), (0, 180)]}
# (FIS, input, +1 if β should rise with the input, −1 if fall): §3.3.2's text per FIS.
LAWS = [("fs_o", 0, -1), ("fs_o", 1, +1), ("fs_w", 0, -1),
        ("fs_r", 0, +1), ("fs_r", 1, +1), ("fs_r", 2, -1),
        ("fs_t", 0, -1), ("fs_t", 1, +1), ("fs_t", 2, -1)]


def pair(data, name, j):
    z = np.array([data.draw(st.floats(*r)) for r in RANGES[name]])
    z2 = z.copy()
    z2[j] = data.draw(st.floats(*RANGES[name][j]))
    return (z, z2) if z[j] <= z2[j] else (z2, z)


@pytest.mark.parametrize("name, j, sign", LAWS, ids=[f"{n}-z{j + 1}" for n, j, _ in LAWS])
@settings(max_examples=40)
@given(data=st.data())
def test_rule_firing_moves_the_heuristics_way(name, j, sign, data):
    # With the others fixed, raising one input moves firing from each rule to its neighbour
    # in that input, whose q is lower (or higher) by the table's monotonicity: the firing-
    # weighted mean q moves the heuristic's way. This is the law the rule tables guarantee.
    lo, hi = pair(data, name, j)
    fis = getattr(P, name)
    assert sign * (mean_q(fis, hi) - mean_q(fis, lo)) >= -1e-12


@pytest.mark.parametrize("j, sign", [(0, -1), (1, +1)], ids=["distance", "angle"])
@settings(max_examples=60)
@given(data=st.data())
def test_beta_o_centroid_is_monotone(j, sign, data):
    # §3.3.2, FS_O: "lower values of z1^O should produce higher values of β_O", "higher values
    # of z2^O infer higher values of β_O". For FS_O it holds for the crisp β itself.
    lo, hi = pair(data, "fs_o", j)
    assert sign * (infer(P.fs_o, hi) - infer(P.fs_o, lo)) >= -1e-12


@pytest.mark.parametrize("name, lo, hi, law, change", [
    # FS_W: the obstacle 10 mm farther, β_W *rises* by 8.7e-5 (eq. 3.8: it should fall).
    ("fs_w", [390, 55], [400, 55], -1, 8.7e-5),
    # FS_R: the nearest subgoal 10 mm farther, β_R *falls* by 2.9e-5 (eq. 3.9: rise).
    ("fs_r", [670, 400, 140], [680, 400, 140], +1, -2.9e-5),
    # FS_T: V̂_T 1° less cooperative with V̂_O, β_T *rises* by 6.6e-5 (eq. 3.10: fall).
    ("fs_t", [800, 1600, 36], [800, 1600, 37], -1, 6.6e-5),
])
def test_centroid_breaks_monotonicity_slightly(name, lo, hi, law, change):
    # Pinned counterexamples: max aggregation lets a middle set's level (the max of two rules)
    # dip and recover, so the crisp β is not monotone although every rule is; it misses by
    # < 1e-4. The rule-firing law above still holds at the same two points.
    fis = getattr(P, name)
    d = infer(fis, hi) - infer(fis, lo)
    assert np.sign(d) == -law and d == pytest.approx(change, rel=0.05)
    assert law * (mean_q(fis, hi) - mean_q(fis, lo)) >= 0


@settings(max_examples=40)
@given(st.floats(-100, 2200), st.floats(0, 180))
def test_beta_w_is_symmetric_about_90_degrees(z1, z2):
    # eq. 3.8 with the z2 sets symmetric about 90° (Fig. 3.8b: left or right alike).
    assert infer(P.fs_w, [z1, z2]) == pytest.approx(infer(P.fs_w, [z1, 180 - z2]), abs=1e-12)


@settings(max_examples=40)
@given(st.floats(-100, 2200), st.floats(0, 90), st.floats(0, 90))
def test_beta_w_rule_firing_peaks_at_90_degrees(z1, a, b):
    a, b = sorted((a, b))
    assert mean_q(P.fs_w, [z1, b]) >= mean_q(P.fs_w, [z1, a]) - 1e-12


# --- §3.3.1: the heuristics in the situations of Cases I–IV ----------------------------------

def weights(**kw):
    s = dict(position=[0, 0], heading=90, subgoal1=[0, 1500], subgoal2=[0, 3000], obstacles=[])
    s.update(kw)
    return dict(zip("RTOW", fuzzy_weights(**s)))


def test_obstacle_close_in_front_favours_avoid_obstacle():
    # Heuristic 1 (Case III, p2): obstacles close in front → increase β_O.
    b = weights(obstacles=[[0, 400]])
    assert b["O"] > b["W"] and b["O"] > 0.75


def test_obstacles_close_on_the_side_favour_wall_follow():
    # Heuristic 2 (Case II p2, Case IV p1): obstacles on the left/right → β_W above β_O.
    b = weights(obstacles=[[-400, 0], [-400, 200], [-400, -200]])
    assert b["W"] > b["O"] and b["W"] > 0.75


def test_safe_and_away_from_the_path_favours_route_follow():
    # Heuristic 4 (Case II p1, Case III p1): safe distance and far from the nearest subgoal.
    far = weights(subgoal1=[0, 3000], subgoal2=[0, 4000], obstacles=[[0, -2500]])
    near_obstacle = weights(subgoal1=[0, 3000], subgoal2=[0, 4000], obstacles=[[0, 300]])
    assert far["R"] > 0.75 and far["R"] > near_obstacle["R"]


def test_safe_and_target_near_favours_go_to_target():
    # Heuristic 5 and 3 (Case I p2): safe, second subgoal near, go-to-target cooperative
    # with avoid-obstacle (both point away from the obstacle behind).
    near = weights(subgoal1=[0, 300], subgoal2=[0, 600], obstacles=[[0, -2500]])
    far = weights(subgoal1=[0, 300], subgoal2=[0, 4000], obstacles=[[0, -2500]])
    against = weights(subgoal1=[0, 300], subgoal2=[0, 600], obstacles=[[0, 2500]])
    assert near["T"] > far["T"] and near["T"] > against["T"] and near["T"] > 0.75


# --- motor schemas: geometry (eq. 3.1–3.4, wall-follow) --------------------------------------

COORD = st.floats(-5000, 5000, allow_nan=False)
POINT = st.tuples(COORD, COORD).map(np.array)
OBSTACLES = st.lists(POINT, min_size=1, max_size=6).map(np.array)


def norm(v):
    return float(np.hypot(*v))


@given(POINT, POINT)
def test_route_follow_and_go_to_target_are_unit_vectors_to_the_subgoal(p, g):
    assume(norm(g - p) > 1)
    for f in (route_follow, go_to_target):
        v = f(p, g)
        assert norm(v) == pytest.approx(1) and v @ (g - p) == pytest.approx(norm(g - p))


@given(POINT, OBSTACLES)
def test_avoid_obstacle_descends_the_inverse_distance_potential(p, obs):
    # eq. 3.3 is −∇ Σ 1/D: a small step along V̂_O lowers Σ 1/D (it moves away on balance).
    d = np.hypot(*(obs - p).T)
    assume(d.min() > 10 and norm(obstacle_force(p, obs)) > 1e-3 * (1 / d**2).sum())
    v = avoid_obstacle(p, obs)
    u = lambda q: (1 / np.hypot(*(obs - q).T)).sum()  # noqa: E731
    assert norm(v) == pytest.approx(1) and u(p + 1e-5 * d.min() * v) < u(p)


@given(POINT, st.floats(0, 360),
       st.lists(st.tuples(st.floats(1, 5000), st.floats(-5000, 5000)), min_size=1, max_size=6))
def test_avoid_obstacle_points_away_from_obstacles_in_one_half_plane(p, a, ahead):
    n = np.array([np.cos(np.radians(a)), np.sin(np.radians(a))])
    obs = p + np.array([t * n + s * np.array([-n[1], n[0]]) for t, s in ahead])  # all ahead
    assert avoid_obstacle(p, obs) @ n < 0


def test_single_obstacle_repulsion_is_the_opposite_of_the_printed_eq_3_3():
    # eq. 3.3 as printed: Σ (x_o − x_r, y_o − y_r)/D³, pointing *to* the obstacle. The text
    # (repulsive force; z2^O = 180° for an obstacle in front, Fig. 3.8a) needs the opposite
    # sign, which the package uses. Errata.
    p, o = np.array([100.0, 200.0]), np.array([400.0, 600.0])
    printed = (o - p) / norm(o - p) ** 3
    assert np.allclose(obstacle_force(p, [o]), -printed, rtol=1e-12)
    assert fis_inputs([0, 0], 90, [1000, 0], [2000, 0], [[0, 500]])["O"][1] == 180


@given(st.floats(0, 360), POINT, st.floats(-180, 180))
def test_wall_follow_is_perpendicular_and_towards_the_route(a, r, heading):
    o = np.array([np.cos(np.radians(a)), np.sin(np.radians(a))])
    assume(norm(r) > 1e-3)
    r = r / norm(r)
    w = wall_follow(o, r, heading)
    assert norm(w) == pytest.approx(1) and abs(w @ o) < 1e-12 and w @ r >= -1e-12


def test_wall_follow_tie_breaks():
    # V̂_R antiparallel to V̂_O (a U-shaped trap, Fig. 3.4): the heading decides, then CCW.
    assert np.allclose(wall_follow([0, -1], [0, 1], heading=10), [1, 0])
    assert np.allclose(wall_follow([0, -1], [0, 1], heading=170), [-1, 0])
    assert np.allclose(wall_follow([0, -1], [0, 1], heading=90), [1, 0])   # ccw of (0, −1)
    assert wall_follow([0, 0], [0, 1]).tolist() == [0.0, 0.0]


@given(st.floats(0, 360), POINT, st.floats(-180, 180), st.sampled_from([1, -1]),
       st.floats(0, 90))
def test_wall_follow_keeps_its_side_exactly_inside_the_band(a, r, heading, side, keep):
    # Ch3Params.wall_follow_keep_deg: the side of the cycle before is kept while V̂_R lies
    # within keep_deg of the line of V̂_O, and only then; keep_deg = 0 is the plain rule
    o = np.array([np.cos(np.radians(a)), np.sin(np.radians(a))])
    assume(norm(r) > 1e-3)
    r = r / norm(r)
    plain = wall_follow(o, r, heading)
    w = wall_follow(o, r, heading, side=side, keep_deg=keep)
    assert abs(w @ o) < 1e-12 and norm(w) == pytest.approx(1)
    inside = keep >= 90 or abs(o[0] * r[1] - o[1] * r[0]) < np.sin(np.radians(keep))
    if keep > 0 and inside:
        assert fz.wall_side(o, w) == side
    else:
        assert w.tolist() == plain.tolist()
    assert wall_follow(o, r, heading, side=None, keep_deg=keep).tolist() == plain.tolist()


def test_wall_follow_side_arguments_are_checked():
    with pytest.raises(FDESValueError, match="side"):
        wall_follow([1, 0], [0, 1], side=2)
    with pytest.raises(FDESValueError, match="keep_deg"):
        wall_follow([1, 0], [0, 1], keep_deg=120)
    with pytest.raises(FDESValueError, match="wall_follow_keep_deg"):
        fz.Ch3Params(wall_follow_keep_deg=-1)


def test_the_chapter_3_controller_carries_wall_follow_s_side():
    from fdes_theory.apps.nav_episode import Ch3Controller
    from fdes_theory.apps.sensitivity import ch3_params

    # at a U's base: V̂_O points back, V̂_R ahead, the heading straight on: a tie
    args = (np.array([0.0, 0.0, 90.0]), [0.0, 3000.0], [0.0, 4000.0], np.array(
        [[-300.0, 300.0], [0.0, 300.0], [300.0, 300.0]]), None)
    for side in (1, -1):
        kept = Ch3Controller("fuzzy", params=ch3_params(wall_follow_keep_deg=15.0))
        assert kept.decide(side, *args)[2] == side
    fresh = Ch3Controller("fuzzy")
    assert fresh.decide(1, *args)[2] == fresh.decide(-1, *args)[2]


@given(POINT, st.floats(-180, 180), POINT, POINT, OBSTACLES)
def test_motor_schemas_are_unit_and_wall_follow_is_normal_to_avoid(p, h, s1, s2, obs):
    assume(min(norm(s1 - p), norm(s2 - p)) > 1 and np.hypot(*(obs - p).T).min() > 1)
    S = motor_schemas(p, h, s1, s2, obs)
    assert S.shape == (4, 2)
    lengths = np.hypot(S[:, 0], S[:, 1])
    assert np.allclose(lengths[:2], 1)
    assert np.allclose(lengths[2:], lengths[2]) and lengths[2] in (0.0, pytest.approx(1))
    assert abs(S[2] @ S[3]) < 1e-12


def test_no_obstacle_in_sight():
    S = motor_schemas([0, 0], 0, [1000, 0], [2000, 0], np.empty((0, 2)))
    assert S[2:].tolist() == [[0, 0], [0, 0]]
    z = fis_inputs([0, 0], 0, [1000, 0], [2000, 0], [])
    assert z["O"].tolist() == [5000.0, 0.0] and z["R"].tolist() == [1000.0, 5000.0, 0.0]


# --- FIS inputs and coordination (§3.3.2, eq. 3.5, §3.4.2) -----------------------------------

def rot(a):
    c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
    return np.array([[c, -s], [s, c]])


@settings(max_examples=40)
@given(POINT, st.floats(-180, 180), POINT, POINT, OBSTACLES, st.floats(-180, 180), POINT)
def test_moving_the_scene_rotates_theta_and_keeps_the_weights(p, h, s1, s2, obs, a, shift):
    # Every FIS input is a distance or an angle difference, so a rigid motion of the scene
    # (robot, heading, subgoals, obstacles) keeps the weights and turns ∠V with the scene.
    d = np.hypot(*(obs - p).T)
    assume(min(norm(s1 - p), norm(s2 - p)) > 10 and d.min() > 10)
    assume(norm(obstacle_force(p, obs)) > 1e-3 * (1 / d**2).sum())
    R = rot(a)
    moved = (R @ p + shift, h + a, R @ s1 + shift, R @ s2 + shift, obs @ R.T + shift)
    for method in METHODS.values():
        b, b2 = method(p, h, s1, s2, obs), method(*moved)
        assert np.allclose(b, b2, rtol=1e-6, atol=0)
        S = motor_schemas(p, h, s1, s2, obs)
        if norm(b @ S) < 1e-6 * b.sum():  # V ≈ 0: ∠V is rounding noise
            continue
        th = coordinate(b, S, heading=h)
        th2 = coordinate(b2, motor_schemas(*moved), heading=h + a)
        assert angle_difference(th, th2) < 1e-6


@given(POINT, st.floats(-180, 180), POINT, POINT, OBSTACLES)
def test_fis_inputs_are_in_range(p, h, s1, s2, obs):
    assume(min(norm(s1 - p), norm(s2 - p)) > 1 and np.hypot(*(obs - p).T).min() > 1)
    z = fis_inputs(p, h, s1, s2, obs)
    assert z["O"].tolist() == z["W"].tolist() and z["R"][1] == z["T"][1] == z["O"][0]
    assert 0 <= z["O"][1] <= 180 and 0 <= z["R"][2] <= 180 and 0 <= z["T"][2] <= 180
    b = fuzzy_weights(p, h, s1, s2, obs)
    assert ((b > 0) & (b < 1)).all()


def test_method_1_is_the_conventional_potential_field():
    # §3.4.2 Method 1: β_O = |V_O|, β_W = 0, β_R = 1/D²(x1, y1), β_T = 1/D²(x2, y2), so
    # V = (g1 − p)/D1³ + (g2 − p)/D2³ + V_O.
    p, g1, g2 = np.array([0.0, 0]), np.array([800.0, 600]), np.array([0.0, 2000])
    obs = np.array([[300.0, 100], [250, -400]])
    b = conventional_weights(p, 0, g1, g2, obs)
    assert b[3] == 0 and b[0] == pytest.approx(1 / 1000**2) and b[1] == pytest.approx(1 / 2000**2)
    v = (g1 - p) / 1000**3 + (g2 - p) / 2000**3 + obstacle_force(p, obs)
    th = coordinate(b, motor_schemas(p, 0, g1, g2, obs))
    assert th == pytest.approx(np.degrees(np.arctan2(v[1], v[0])), abs=1e-9)


def test_method_2_is_the_plain_sum():
    S = motor_schemas([0, 0], 30, [1000, 0], [0, 1000], [[-300, 0]])
    assert unmodulated_weights([0, 0], 30, [1000, 0], [0, 1000], [[-300, 0]]).tolist() == [1] * 4
    v = S.sum(axis=0)
    assert coordinate([1, 1, 1, 1], S, heading=30) == pytest.approx(
        np.degrees(np.arctan2(v[1], v[0])) - 30)


def test_method_3_is_the_four_fis():
    args = ([0, 0], 45, [1200, 300], [2000, 1500], [[300, 400], [500, 100]])
    z = fis_inputs(*args)
    expected = [infer(P.fs_r, z["R"]), infer(P.fs_t, z["T"]), infer(P.fs_o, z["O"]),
                infer(P.fs_w, z["W"])]
    assert fuzzy_weights(*args).tolist() == expected
    assert sorted(METHODS) == [1, 2, 3] and METHODS[3] is fuzzy_weights


def test_coordinate_conventions():
    S = np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1]])
    assert coordinate([1, 0, 0, 0], S) == 0 and coordinate([0, 1, 0, 0], S) == 90
    assert coordinate([0, 0, 1, 0], S) == 180                 # (−180, 180]
    assert coordinate([0, 0, 1, 0], S, heading=-170) == -10   # the turn, on the circle
    assert coordinate([1, 0, 1, 0], S, heading=50) == 0       # V = 0: keep the heading
    batch = coordinate(np.eye(4), np.broadcast_to(S, (4, 4, 2)))
    assert batch.tolist() == [0, 90, 180, -90]


def test_params_rebuild_their_fis_on_replace():
    from dataclasses import replace

    q = replace(P, obstacle_distance=partition(0, 1000, 3))
    assert q.fs_o.inputs[0][1](500) == 1 and P.fs_o.inputs[0][1](1000) == 1
    assert q.fs_r.inputs[1] == q.obstacle_distance and q != P
    wide = replace(P, obstacle_angle=partition(0, 180, 5), beta_reactive=partition(0, 1, 7))
    assert wide.fs_o.shape == (3, 5) and wide.fs_w.table.max() == 6


# --- bad input names the argument ------------------------------------------------------------

MF = partition(0, 1, 2)
S4 = np.eye(4, 2)
SIT = ([0, 0], 0, [1000, 0], [2000, 0], [[0, 500]])


def case(id_, exc, name, f, *args, **kwargs):
    return pytest.param(f, args, kwargs, exc, name, id=id_)


CASES = [
    case("FIS-inputs-str", TE, "inputs", FIS, "abc", MF, [0, 1], (0, 1)),
    case("FIS-inputs-empty", VE, "inputs", FIS, (), MF, [0], (0, 1)),
    case("FIS-input-empty", VE, "inputs[0]", FIS, ((),), MF, [0], (0, 1)),
    case("FIS-input-not-mf", TE, "inputs[0][1]", FIS, ((MF[0], abs),), MF, [0, 1], (0, 1)),
    case("FIS-outputs-not-mf", TE, "outputs[0]", FIS, (MF,), [0.5], [0, 0], (0, 1)),
    case("FIS-rules-shape", VE, "rules", FIS, (MF, MF), MF, [0, 1, 1], (0, 1)),
    case("FIS-rules-range", VE, "rules", FIS, (MF,), MF, [0, 2], (0, 1)),
    case("FIS-rules-negative", VE, "rules", FIS, (MF,), MF, [-1, 0], (0, 1)),
    case("FIS-rules-fraction", TE, "rules", FIS, (MF,), MF, [0.5, 1], (0, 1)),
    case("FIS-rules-str", TE, "rules", FIS, (MF,), MF, "01", (0, 1)),
    case("FIS-range-order", VE, "output_range", FIS, (MF,), MF, [0, 1], (1, 0)),
    case("FIS-range-length", VE, "output_range", FIS, (MF,), MF, [0, 1], (0,)),
    case("FIS-range-nan", TE, "output_range", FIS, (MF,), MF, [0, 1], (0, float("nan"))),
    case("infer-z-length", VE, "z", infer, P.fs_o, [1.0, 2.0, 3.0]),
    case("infer-z-scalar", VE, "z", infer, P.fs_o, 1.0),
    case("infer-z-str", TE, "z", infer, P.fs_o, "ab"),
    case("infer-z-nan", VE, "z", infer, P.fs_o, [float("nan"), 0]),
    case("infer-z-bool", TE, "z", infer, P.fs_o, [True, False]),
    case("rules-n1-zero", VE, "n1", rules_fs_o, 0, 3),
    case("rules-n2-float", VE, "n2", rules_fs_r, 3, 2.5, 3),
    case("rules-n1-bool", VE, "n1", rules_fs_w, True, 3),
    case("rules-n3-none", VE, "n3", rules_fs_t, 3, 3, None),
    case("route-same-point", VE, "subgoal1", route_follow, [5, 5], [5, 5]),
    case("route-position-shape", VE, "position", route_follow, [0], [1, 1]),
    case("target-str", TE, "subgoal2", go_to_target, [0, 0], "xy"),
    case("force-obstacle-shape", VE, "obstacles", obstacle_force, [0, 0], [[1, 2, 3]]),
    case("force-obstacle-at-robot", VE, "obstacles", obstacle_force, [1, 2], [[5, 5], [1, 2]]),
    case("force-obstacle-nan", VE, "obstacles", obstacle_force, [0, 0], [[float("nan"), 1]]),
    case("wall-heading-str", TE, "heading", wall_follow, [1, 0], [0, 1], "north"),
    case("wall-v_o-shape", VE, "v_o", wall_follow, [1, 0, 0], [0, 1]),
    case("inputs-heading-inf", VE, "heading", fis_inputs, [0, 0], float("inf"), [1, 0], [2, 0],
         []),
    case("inputs-subgoal2-at-robot", VE, "subgoal2", fis_inputs, [0, 0], 0, [1, 0], [0, 0], []),
    case("method1-subgoal-at-robot", VE, "subgoal1", conventional_weights, [3, 4], 0, [3, 4],
         [5, 5], []),
    case("method2-obstacle-shape", VE, "obstacles", unmodulated_weights, *SIT[:4], [1, 2, 3]),
    case("method3-params", TE, "params", fuzzy_weights, *SIT, params={"sonar_range": 1}),
    case("coordinate-weights-length", VE, "weights", coordinate, [1, 1, 1], S4),
    case("coordinate-weights-nan", VE, "weights", coordinate, [1, 1, 1, float("nan")], S4),
    case("coordinate-schemas-shape", VE, "schemas", coordinate, [1, 1, 1, 1], np.eye(4, 3)),
    case("coordinate-heading-bool", TE, "heading", coordinate, [1, 1, 1, 1], S4, heading=True),
    case("params-outputs-count", VE, "beta_reactive", Ch3Params,
         beta_reactive=partition(0, 1, 4)),
    case("params-mfs-str", TE, "obstacle_distance", Ch3Params, obstacle_distance="near"),
    case("params-mfs-lambda", TE, "target_distance", Ch3Params, target_distance=(abs,)),
    case("params-sonar", VE, "sonar_range", Ch3Params, sonar_range=-1.0),
]


@pytest.mark.parametrize("f, args, kwargs, exc, name", CASES)
def test_bad_input_names_the_argument(f, args, kwargs, exc, name):
    with pytest.raises(exc, match=rf"^{re.escape(name)}: "):
        f(*args, **kwargs)


def test_membership_functions_are_piecewise_linear_everywhere():
    # Everything in CH3_PARAMS is a PiecewiseLinear, so the centroid of eq. 3.6 is exact.
    fields = ("obstacle_distance", "obstacle_angle", "subgoal_distance", "target_distance",
              "cooperation_angle", "beta_reactive", "beta_strategic")
    assert all(isinstance(f, PiecewiseLinear) for k in fields for f in getattr(P, k))
    assert fz.SCHEMAS == ("R", "T", "O", "W")
