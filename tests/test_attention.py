"""Chapter 7's attention model: Fig. 7.5's structures and their L and W (§7.4.2), the
saliency of Table 7.1's objects, tracking (§7.3), the biases, the commands of eq. 7.1–7.4,
the experiments of §7.4.3 and determinism."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fdes_theory.apps.attention import (
    CH7,
    PRINTED_L,
    PRINTED_W,
    AttentionSystem,
    Cue,
    inconsistency,
    membership_functions,
    run_experiment,
    saliency,
    sensor_structures,
)
from fdes_theory.errors import FDESError
from fdes_theory.membership import inconsistency_from_memberships
from fdes_theory.structure import patterns, undesired_transitions
from fdes_theory.vision import Detection

N = 5
TABLE_7_1 = np.array([  # §7.4.1: red apple, green apple, golden apple, orange
    [0.6583, 0.1394, 0.1335, 0.5361, 0.0761, 0.6307],
    [0.7419, 0.3517, 0.2101, 0.3238, 0.1174, 0.6806],
    [0.8107, 0.7, 0.1396, 0.0244, 0.0642, 0.629],
    [0.9102, 0.602, 0.0788, 0.0736, 0.1597, 0.7233],
])


# --- §7.4.2: structures, L, W, memberships --------------------------------------------------

def test_printed_L_is_eq_4_18_with_the_chosen_overlap():
    """§7.4.2: 'L_i1 is determined using (4.18)'; λ = 0.5 between neighbours reproduces it."""
    assert np.abs(inconsistency() - np.array(PRINTED_L)).max() < 1e-12
    from_mfs = inconsistency_from_memberships(membership_functions()[0])
    assert np.abs(from_mfs - np.array(PRINTED_L)).max() < 1e-12


def test_W_of_every_structure_equals_the_printed_W():
    """§7.4.2: W_i1 = W_i2, W_i3, W_i4, W_i5 = W_i6 = W_i from the unreachable transitions."""
    sens, overall = sensor_structures()
    names = [f"F_i{j}" for j in range(1, 7)]
    for name, g in zip(names, sens, strict=True):
        assert undesired_transitions(g).tolist() == np.array(PRINTED_W[name], float).tolist()
    assert undesired_transitions(overall).tolist() == np.array(PRINTED_W["F_i"], float).tolist()


def test_event_patterns_of_F_i1_are_the_printed_matrices():
    """§7.4.2, α_i1^1 … α_i1^5: event 1 lowers by one (1 stays), event 5 leads anywhere to 5."""
    p = patterns(sensor_structures()[0][0]).astype(int)
    alpha1 = [[1, 0, 0, 0, 0], [1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0]]
    alpha3 = [[0, 0, 1, 0, 0], [0, 0, 1, 0, 0], [0, 0, 1, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0]]
    assert p[0].tolist() == alpha1
    assert p[2].tolist() == alpha3
    assert p[4].tolist() == [[0, 0, 0, 0, 1]] * 5


def test_F_i_rises_one_state_per_cycle():
    """Fig. 7.5(d), α_i^5: from state k the top event leads to k + 1 only."""
    p = patterns(sensor_structures()[1]).astype(int)
    assert [int(np.argmax(row)) for row in p[4]] == [1, 2, 3, 4, 4]


@given(st.floats(0.0, 1.0))
def test_hue_memberships_are_the_saturation_ones_reversed(z):
    """§7.4.2: f_i3^(5−e+1) = f_i1^e; f_ij = f_i1 for j = 2, 4, 5, 6."""
    mfs = membership_functions()
    for e in range(N):
        assert mfs[2][N - 1 - e](z) == mfs[0][e](z)
        for j in (1, 3, 4, 5):
            assert mfs[j][e](z) == mfs[0][e](z)


def test_F_i_event_2_sends_state_3_to_state_2_not_as_printed():
    """§7.4.2 prints α_i² with its third row [0 0 γ 0 0] (state 3 stays in 3); F_i 'has the same
    state-transition structure as F_i5 and F_i6', whose printed α_i5² sends 3 to 2, and Fig. 7.5's
    legend labels an edge α^{1-2} = {α¹, α²}. The code follows the structure (errata page)."""
    sens, overall = sensor_structures()
    P = patterns(overall)
    printed_row3 = [0, 0, 1, 0, 0]
    assert P[1][2].tolist() == [0, 1, 0, 0, 0] != printed_row3
    assert (P == patterns(sens[4])).all() and (P == patterns(sens[5])).all()
    assert P[0][2].tolist() == [0, 1, 0, 0, 0]     # α¹ also goes 3 → 2: the edge α^{1-2}


def test_default_state_has_five_components():
    """§7.4.2 prints [0.9 0.1 0.1 0.1 0.1 0.1] (six entries) for a 5-state FDES (errata)."""
    assert CH7.default_state == (0.9, 0.1, 0.1, 0.1, 0.1)
    assert CH7.delta_deg == 0.0


# --- saliency of Table 7.1 -------------------------------------------------------------------

def _reference_saliency(z, cycles, rescale="per_behavior"):
    """A plain-loop recomputation of §7.4.2 (eq. 4.11–4.13, 4.16) for one object.

    Triangles peaking at k/4 with half-width 1/4 (λ = 0.5 at the crossings); structures by
    the clamp rule of Fig. 7.5; max-product steps; the six F_ij outputs rescaled by their
    joint largest component (per_behavior) or each by its own (per_sensor), F_i by its own.
    """
    def mf(e, x):
        return max(0.0, 1 - abs(x - e / 4) * 4) if 0 < e < 4 else (
            min(1.0, max(0.0, 1 - x * 4)) if e == 0 else min(1.0, max(0.0, x * 4 - 3)))

    def step(s, poss, up):
        nxt = [0.0] * N
        for e in range(N):
            for k in range(N):
                m = min(max(e, k - 1), k + up)
                nxt[m] = max(nxt[m], s[k] * poss[e])
        return nxt

    ups = (4, 4, 3, 2, 1, 1)
    sens = [list(CH7.default_state) for _ in range(6)]
    state = list(CH7.default_state)
    beta = None
    for _ in range(cycles):
        raw = []
        for j in range(6):
            poss = [mf(N - 1 - e, z[j]) if j == 2 else mf(e, z[j]) for e in range(N)]
            raw.append(step(sens[j], poss, ups[j]))
        top = max(max(r) for r in raw)
        sens = [[v / (max(r) if rescale == "per_sensor" else top) for v in r] for r in raw]
        gamma = [sum(sens[j][e] for j in range(6)) / 6 for e in range(N)]
        nxt = step(state, gamma, 1)
        beta = sum(v * k / 4 for k, v in enumerate(nxt)) / sum(nxt)
        state = [v / max(nxt) for v in nxt]
    return beta


@pytest.mark.parametrize("rescale", ["per_behavior", "per_sensor"])
@pytest.mark.parametrize("cycles", [1, N, 10])
def test_saliency_of_table_7_1_matches_a_plain_recomputation(cycles, rescale):
    got = saliency(TABLE_7_1, cycles=cycles, params=replace(CH7, rescale=rescale))
    want = [_reference_saliency(z, cycles, rescale) for z in TABLE_7_1]
    assert np.abs(got - want).max() < 1e-12


def test_saliency_ordering_of_table_7_1():
    """After N cycles: green apple > orange > red apple > golden apple, and after one cycle
    green apple > orange > golden > red (the thesis prints no ordering; this pins the model's,
    with the default rescale='per_behavior'): the ordering depends on the state, as §7.3
    intends."""
    assert np.argsort(-saliency(TABLE_7_1, cycles=N)).tolist() == [1, 3, 0, 2]
    assert np.argsort(-saliency(TABLE_7_1, cycles=1)).tolist() == [1, 3, 2, 0]


@given(st.lists(st.floats(0, 1), min_size=6, max_size=6), st.integers(1, 8))
def test_the_most_and_least_salient_objects(z, cycles):
    """Saturated, bright, red (hue 0), contrasting, textured and large is the most salient
    object; its opposite the least. (Strength is not monotone in each feature on its own:
    z_i1 = 0.875 shares two events and can give a larger β than z_i1 = 1.)"""
    best, worst = saliency([[1, 1, 0, 1, 1, 1], [0, 0, 1, 0, 0, 0]], cycles=cycles)
    assert worst - 1e-12 <= saliency([z], cycles=cycles)[0] <= best + 1e-12


@given(st.lists(st.floats(0, 1), min_size=6, max_size=6), st.integers(1, 8))
def test_saliency_lies_in_the_unit_interval(z, cycles):
    assert 0 <= saliency([z], cycles=cycles)[0] <= 1


# --- one decision cycle: tracking, biases, commands --------------------------------------

RED = np.array([0.75, 0.3, 0.01, 0.7, 0.03, 0.4])
YELLOW = np.array([0.7, 0.65, 0.15, 0.35, 0.02, 0.25])


def det(z, x=160.0 - 0.5 + 40, y=120.0 - 0.5, label=1):
    return Detection(label, (x, y), 1000, np.asarray(z, float))


def test_tracking_keeps_an_objects_state_and_a_new_object_starts_from_the_default():
    sys_ = AttentionSystem()
    sys_.cycle([det(RED)])
    state_after_one = sys_.table[0].state.copy()
    r = sys_.cycle([det(YELLOW, x=60, label=1), det(RED + 0.01, label=2)])
    assert r["tracks"] == (1, 0)          # the red object keeps id 0, yellow gets a new id
    assert state_after_one.shape == (N,)
    # The state the red object started this cycle from was the one stored after cycle 1:
    sys2 = AttentionSystem()
    sys2.cycle([det(RED)])
    sys2.table[0].state[:] = [0.1, 0.1, 0.1, 0.1, 1.0]   # mark the stored state
    sys2.cycle([det(RED + 0.01)])
    assert sys2.table[0].track_id == 0
    assert np.argmax(sys2.table[0].state) >= 3    # continued from the marked high state
    sys3 = AttentionSystem()
    sys3.cycle([det(RED)])
    sys3.table[0].state[:] = [0.1, 0.1, 0.1, 0.1, 1.0]
    sys3.cycle([det(YELLOW)])             # too far in feature space: a new object
    assert sys3.table[0].track_id == 1 and np.argmax(sys3.table[0].state) <= 1


def test_matching_is_by_nearest_feature_vector_not_by_order():
    sys_ = AttentionSystem()
    sys_.cycle([det(RED, x=100), det(YELLOW, x=220)])
    ids = {tuple(t.features): t.track_id for t in sys_.table}
    r = sys_.cycle([det(YELLOW + 0.005, x=215), det(RED - 0.005, x=105)])
    assert r["tracks"] == (ids[tuple(YELLOW)], ids[tuple(RED)])


def test_the_pan_tilt_commands_follow_eq_7_1_to_7_4():
    """One object D_pan = 40 px right, D_tilt = 30 px up: ∠A = FV/WFV·D, FV/HFV·D, times O_a C_a."""
    sys_ = AttentionSystem()
    r = sys_.cycle([det(RED, x=159.5 + 40, y=119.5 - 30)])
    oc = r["Oa"] * r["Ca"]
    assert 0 < oc <= 1
    assert r["pan_deg"] == pytest.approx(oc * 63 / 320 * 40, abs=1e-9)
    assert r["tilt_deg"] == pytest.approx(oc * 63 / 240 * 30, abs=1e-9)


def _learn(sys_, z, cycles):
    for _ in range(cycles):
        r = sys_.cycle([det(z)])
    return r


def test_long_term_memory_learns_a_new_object_for_2N_cycles_then_novelty_moves_on():
    sys_ = AttentionSystem()
    flags = [sys_.cycle([det(RED, x=170), det(YELLOW, x=40)]) for _ in range(12)]
    attended = [f["attended"] for f in flags]
    first = attended[0]
    assert attended[:CH7.learn_cycles] == [first] * CH7.learn_cycles
    assert all(f["learning"] for f in flags[:CH7.learn_cycles])
    assert attended[CH7.learn_cycles] != first
    assert flags[CH7.learn_cycles]["bias"] == "novelty"
    assert sys_.n_learned == 1


def test_working_memory_overrides_the_novelty_bias():
    sys_ = AttentionSystem()
    _learn(sys_, RED, CH7.learn_cycles)
    cue = Cue(0, "feature", tuple(RED))
    r = sys_.cycle([det(RED, x=170), det(YELLOW, x=40)], cue=cue)
    assert r["bias"] == "feature" and r["attended"] == sys_.table[0].track_id
    assert sys_.table[0].features.tolist() == RED.tolist()
    r = sys_.cycle([det(RED, x=170), det(YELLOW, x=40)])
    assert r["bias"] == "novelty"


def test_a_location_cue_selects_the_object_nearest_to_a_direction():
    sys_ = AttentionSystem()
    dets = [det(RED, x=250, y=119.5), det(YELLOW, x=60, y=119.5)]
    az_yellow = (60 - 159.5) * 63 / 320
    r = sys_.cycle(dets, camera=(0.0, 0.0), cue=Cue(0, "location", (az_yellow - 1.0, 0.0)))
    assert r["bias"] == "location" and r["index"] == 1


detections = st.lists(
    st.tuples(st.floats(0, 319), st.floats(0, 239),
              st.lists(st.floats(0, 1), min_size=6, max_size=6)),
    min_size=1, max_size=4)


@given(detections, st.integers(1, 3))
def test_measures_are_fuzzy_and_commands_stay_between_the_objects(objs, cycles):
    """O_a, C_a and β lie in [0, 1]; eq. 7.1–7.2 average unit vectors with weights β ≥ 0,
    so the command lies between the smallest and largest ∠A_i, scaled by O_a C_a ≤ 1."""
    sys_ = AttentionSystem()
    dets = [Detection(k + 1, (x, y), 500, np.array(z)) for k, (x, y, z) in enumerate(objs)]
    pan = [63 / 320 * (x - 159.5) for x, _, _ in objs]
    tilt = [63 / 240 * (119.5 - y) for _, y, _ in objs]
    for _ in range(cycles):
        r = sys_.cycle(dets)
        for key in ("Oa", "Ca", "weight"):
            assert 0 <= r[key] <= 1
        oc = r["Oa"] * r["Ca"]
        for got, angles in ((r["pan_deg"], pan), (r["tilt_deg"], tilt)):
            lo, hi = oc * min(angles), oc * max(angles)
            assert lo - 1e-9 <= got <= hi + 1e-9


def test_no_object_no_command():
    r = AttentionSystem().cycle([])
    assert r["attended"] is None and r["pan_deg"] == r["tilt_deg"] == 0.0


# --- experiments of §7.4.3 ---------------------------------------------------------------

@pytest.fixture(scope="module")
def exp2():
    return run_experiment(2, 0)


def test_experiment_1_centres_the_object_and_the_weight_needs_cycles_to_saturate():
    """§7.4.3: the weight rises over several cycles (F_i climbs one state per cycle,
    Fig. 7.5(d)) and the commands converge to 0 as the object is centred."""
    run = run_experiment(1, 0, cycles=10)
    w = run.trace("weight")
    assert np.all(np.diff(w[:4]) > 0)                 # rising while F_i climbs
    assert w[:3].max() < w.max() - 0.01               # not saturated before the 4th cycle
    assert abs(run.records[-1].pan_deg) < 0.1 and abs(run.records[-1].tilt_deg) < 0.5
    assert {r.attended_name for r in run.records} == {"red disc"}


def test_experiment_2_under_the_executed_reading_the_first_winner_is_held_until_learned():
    """§7.4.3: the red object is focused first and, once learned (2N = 10 times), the
    novelty bias moves attention to the yellow one. Carrying the executed vector, the
    Arbiter's first choice (the red disc, nearer the centre: the higher priority of §7.2)
    is held because the loser is pushed to low activity every cycle."""
    run = run_experiment(2, 0, params=replace(CH7, carry="executed"))
    names = [r.attended_name for r in run.records]
    k = CH7.learn_cycles
    assert names[:k] == ["red disc"] * k
    assert names[k] == "yellow card" and run.records[k].bias == "novelty"


def test_experiment_2_under_the_predicted_reading_bottom_up_strength_decides(exp2):
    """Carrying the predicted vector, an unattended object keeps its bottom-up strength: with
    no object learned yet (no top-down bias: both are novel) the Arbiter picks, each cycle,
    the object whose predicted state is highest (§4.4 Steps 1-3), so the yellow card takes
    attention before the red disc is learned, against §7.4.3's story."""
    names = [r.attended_name for r in exp2.records]
    biases = [r.bias for r in exp2.records]
    assert exp2.experiment.objects[1].width_deg == CH7.exp2_yellow_deg[0]
    assert names[0] == "red disc" and "yellow card" in names[1:10]
    assert set(biases[:10]) == {"none"}
    k = next(i for i, r in enumerate(exp2.records) if r.n_learned == 1)
    assert biases[k + 1] == "novelty" and names[k + 1] != exp2.records[k].attended_name


def test_carry_decides_what_an_unattended_object_keeps():
    """The lookup table of §7.3 keeps ṡ_i(k−1) (predicted) or s̃̇_i(k−1) (executed): for the
    object that lost, the first keeps its rising bottom-up state, the second the state the
    deactivating events (eq. 4.14–4.15) pushed towards state 1."""
    kept = {}
    for carry in ("predicted", "executed"):
        sys_ = AttentionSystem(replace(CH7, carry=carry))
        for _ in range(3):
            r = sys_.cycle([det(RED, x=165), det(RED * 0.9, x=40)])
        loser = next(t for t in sys_.table if t.track_id != r["attended"])
        kept[carry] = int(np.argmax(loser.state))
    assert kept["predicted"] >= 1 and kept["executed"] == 0


def test_a_cue_favours_the_best_match_or_every_similar_object():
    """§7.3: 'The best match is determined by calculating the Euclidean distance' against
    'The objects similar to the user defined specification are considered by the Arbiter'."""
    dets = [det(RED, x=250), det(RED + 0.02, x=60), det(YELLOW, x=160)]
    cue = Cue(0, "feature", tuple(RED))
    near = AttentionSystem(replace(CH7, cue_match="nearest"))
    similar = AttentionSystem(replace(CH7, cue_match="similar", cue_feature_radius=0.1))
    assert near.cycle(dets, cue=cue)["index"] == 0
    r = similar.cycle(dets, cue=cue)
    assert r["bias"] == "feature" and r["index"] in (0, 1)
    far = Cue(0, "feature", (0.0, 0.0, 1.0, 0.0, 1.0, 0.0))      # nothing similar: no bias
    assert AttentionSystem(replace(CH7, cue_match="similar")).cycle(dets, cue=far)["bias"] \
        == "none"


def test_an_empty_frame_clears_the_lookup_table_or_not():
    for clear, kept in ((True, 0), (False, 1)):
        sys_ = AttentionSystem(replace(CH7, clear_on_empty=clear))
        sys_.cycle([det(RED)])
        sys_.cycle([])
        assert len(sys_.table) == kept


def test_novelty_lasts_until_the_object_is_learned_or_only_until_it_is_first_seen():
    for until, switch in (("learned", CH7.learn_cycles), ("seen", 1)):
        sys_ = AttentionSystem(replace(CH7, novel_until=until, carry="executed"))
        att = [sys_.cycle([det(RED, x=170), det(YELLOW, x=40)])["attended"]
               for _ in range(CH7.learn_cycles + 1)]
        assert att[:switch] == [att[0]] * switch and att[switch] != att[0]


def test_experiment_3_follows_the_cues():
    run = run_experiment(3, 0)
    at = {r.cycle: r for r in run.records}
    assert at[30].attended_name == "yellow card" and at[50].attended_name == "green book"
    assert at[80].bias == "location" and at[80].attended_name == "green book"
    assert at[90].bias == "feature" and at[90].attended_name == "yellow card"
    assert at[105].bias == "feature" and at[105].attended_name == "red box"


def test_same_seed_same_frames_and_traces(exp2):
    a = run_experiment(2, 0, keep_frames=(0, 11), cycles=12)
    b = run_experiment(2, 0, keep_frames=(0, 11), cycles=12)
    assert a.records == b.records == exp2.records[:12]
    assert all(np.array_equal(fa, fb) for (_, fa), (_, fb) in zip(a.frames, b.frames))
    c = run_experiment(2, 1, keep_frames=(0,), cycles=1)
    assert not np.array_equal(a.frames[0][1], c.frames[0][1])


@pytest.mark.parametrize(("call", "match"), [
    (lambda: run_experiment(4, 0), "number: expected an experiment 1, 2 or 3"),
    (lambda: run_experiment(1, -1), "seed: expected a whole number"),
    (lambda: saliency([[0.1] * 5]), "feature_vectors: expected rows of six"),
    (lambda: Cue(0, "colour", (1, 2)), "kind: expected 'feature' or 'location'"),
    (lambda: Cue(0, "location", (1, 2, 3)), "value: expected 2 numbers"),
    (lambda: AttentionSystem().cycle([1]), r"detections\[0\]: expected a vision.Detection"),
])
def test_bad_input_is_reported_by_name(call, match):
    with pytest.raises(FDESError, match=match):
        call()
