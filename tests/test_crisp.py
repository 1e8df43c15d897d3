"""The crisp skeleton of an FDES (Remark 1), its libFAUDES cross-check and the supervisory
reading of the Arbiter.

The toolkit's own crisp evaluation (networkx, plain Python) and libFAUDES (the optional
``faudes`` package) must agree on reachable and co-reachable states, on the language up to
a length, and on controllability, for hypothesis-generated models.
"""

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fdes_theory import crisp
from fdes_theory import strategies as fst
from fdes_theory.automaton import FuzzyAutomaton, next_state, observable_events
from fdes_theory.behavior import decide, des, initial_state
from fdes_theory.errors import FDESError
from fdes_theory.structure import event_matrices, reach_structure
from fdes_theory.textbook import example1

needs_faudes = pytest.mark.skipif(not crisp.faudes_available(),
                                  reason="the optional package faudes is not installed")


def test_example1_skeleton_is_the_reach_structure():
    # Example 1 (Fig. 4.2) is the reach structure of Fig. 5.3: 9 transitions, all 3 states
    # initially possible; with d_e = 0.8 (eq. 4.8) every event also gets its unobservable
    # closure (self-loops and paths), and the events become unobservable.
    ex = example1()
    sk = crisp.skeleton(ex.events, ex.state)
    assert sk.graph.edges == reach_structure(3).edges
    assert sk.initial == {0, 1, 2} and sk.observable == (True, True, True)
    weighted = crisp.skeleton(ex.events, ex.state, ex.degrees)
    assert sk.transitions < weighted.transitions
    assert all((k, e, k) in weighted.transitions for k in range(3) for e in range(3))
    assert weighted.observable == (False, False, False)


_PLANT = crisp.arbiter_plant(reach_structure(3), 0)
_ND = crisp.Skeleton(2, 3, frozenset({(0, 0, 0), (0, 0, 1)}), frozenset({0}), frozenset({0, 1}),
                     (True,) * 3)  # event 0 leads from state 0 to 0 and to 1


def _renamed(state):
    """A one-state libFAUDES generator whose state is called ``state``."""
    import faudes

    g = faudes.Generator()
    g.InsState(state)
    g.InsEvent("a1")
    g.SetInitState(state)
    return g


@pytest.mark.parametrize("call, pattern", [
    (lambda: crisp.skeleton([[[1]]], [1], marked=[3]), r"marked: expected states in 0…0"),
    (lambda: crisp.skeleton([[[1]]], [1], marked="0"), r"marked: expected an iterable"),
    (lambda: crisp.skeleton([[[1]]], [1], marked=5), r"^marked: expected an iterable of states, "
     r"got int$"),
    (lambda: crisp.skeleton([[[1]]], [1], marked=[1]), r"^marked: expected states in 0…0, got 1$"),
    (lambda: crisp.language(crisp.skeleton([[[1]]], [1]), -1), r"max_length"),
    (lambda: crisp.reachable("sk"), r"sk: expected a Skeleton"),
    (lambda: crisp.arbiter_plant(reach_structure(3), 3), r"^initial: expected a state in 0…2, "
     r"got 3$"),
    (lambda: crisp.arbiter_plant(nx.MultiDiGraph(), 0), r"^structure: expected a structure"),
    (lambda: crisp.faudes_bounded_language(crisp.skeleton([[[1]]], [1]), -1),
     r"^max_length: expected a whole number ≥ 0, got -1$"),
    (lambda: crisp.is_controllable(_ND, _PLANT, []), r"^plant: expected a deterministic skeleton$"),
    (lambda: crisp.is_controllable(_PLANT, _ND, []), r"^spec: expected a deterministic skeleton$"),
    (lambda: crisp.is_controllable(_PLANT, crisp.arbiter_plant(reach_structure(2), 0), []),
     r"^spec: expected 3 events like the plant, got 2$"),
    (lambda: crisp.is_controllable(_PLANT, _PLANT, 1), r"^controllable: expected an iterable "
     r"of events, got int$"),
    (lambda: crisp.is_controllable(_PLANT, _PLANT, "0"), r"^controllable: expected an iterable"),
    (lambda: crisp.is_controllable(_PLANT, _PLANT, [3]), r"^controllable: expected events in "
     r"0…2, got 3$"),
    (lambda: crisp.is_controllable(_PLANT, _PLANT, [0.5]), r"^controllable: expected events"),
    (lambda: crisp.language(_PLANT, -1), r"^max_length: expected a whole number ≥ 0, got -1$"),
    (lambda: crisp.post(5, [0]), r"^sk: expected a Skeleton \(from skeleton\(\)\), got int$"),
    (lambda: crisp.post(_PLANT, [5]), r"^states: expected states in 0…2, got 5$"),
    (lambda: crisp.skeleton(example1().events, [0.4, 0.7]),
     r"^initial_state: expected 3 components to match the 3×3 events, got 2$"),
    (lambda: crisp.skeleton(example1().events, [example1().state] * 2),
     r"^initial_state, events: expected one state \(N,\) and one stack \(E, N, N\), got shapes "
     r"\(2, 3\) and \(3, 3, 3\)$"),
    (lambda: crisp.skeleton([example1().events] * 2, example1().state),
     r"^initial_state, events: expected one state \(N,\) and one stack \(E, N, N\), got shapes "
     r"\(3,\) and \(2, 3, 3, 3\)$"),
    (lambda: crisp.skeleton_of("g"), r"^g: expected a FuzzyAutomaton, got str$"),
    pytest.param(lambda: crisp.to_faudes(_PLANT, controllable=[7]),
                 r"^controllable: expected events in 0…2, got 7$", marks=needs_faudes),
])
def test_bad_input(call, pattern):
    with pytest.raises(FDESError, match=pattern):
        call()


@needs_faudes
@pytest.mark.parametrize("state", ["x1", "sx", "s"])
def test_from_faudes_names_a_state_it_cannot_read(state):
    with pytest.raises(FDESError, match=rf"^gen: expected names s1, s2, …, got '{state}'$"):
        crisp.from_faudes(_renamed(state), 1, 1)


def test_faudes_available_says_whether_faudes_imports():
    import importlib.util

    assert crisp.faudes_available() == (importlib.util.find_spec("faudes") is not None)


@given(fst.structures(max_states=4, max_events=4), st.data())
def test_an_arbiter_plant_is_its_structure_from_one_state_observed_in_full(g, data):
    # arbiter_plant: F_i's structure (E events, N states, whatever E and N) as a plant that
    # starts in `initial`, marks every state and observes every event (no degrees d_e).
    from fdes_theory.structure import patterns

    p = patterns(g)
    k = data.draw(st.integers(0, p.shape[1] - 1))
    sk = crisp.arbiter_plant(g, k)
    assert (sk.n_states, sk.n_events) == (p.shape[1], p.shape[0])
    assert (patterns(sk.graph) == p).all()
    assert sk.initial == {k} and sk.marked == set(range(p.shape[1]))
    assert sk.observable == (True,) * p.shape[0]


@needs_faudes
@given(fst.reach_structures(max_states=3), st.data())
@settings(max_examples=20)
def test_a_skeleton_comes_back_from_libfaudes_unchanged(g, data):
    # to_faudes then from_faudes: the same skeleton (every event observable, as a structure
    # gives it); and SupCon of a plant against itself keeps the plant, on states 0…N'−1.
    n = g.number_of_nodes()
    plant = crisp.arbiter_plant(g, data.draw(st.integers(0, n - 1)))
    assert crisp.from_faudes(crisp.to_faudes(plant), plant.n_states, plant.n_events) == plant
    sup = crisp.faudes_supcon(plant, plant, range(plant.n_events))
    states = {a for a, _, _ in sup.transitions} | {b for _, _, b in sup.transitions}
    assert states | sup.initial | sup.marked <= set(range(sup.n_states))
    assert sup.observable == (True,) * plant.n_events
    assert crisp.language(sup, 3) == crisp.language(plant, 3)


@given(fst.automata(max_states=4, max_events=4), st.data())
def test_a_skeleton_observes_each_event_by_its_degree(g, data):
    # Remark 1's skeleton: one observability flag per event (E of them, whatever N), True
    # without degrees and exactly where d_e = 1 with them.
    sk = crisp.skeleton(g.events, g.initial_state)
    assert sk.observable == (True,) * g.n_events
    d = data.draw(st.lists(st.sampled_from([0.5, 1.0]), min_size=g.n_events,
                           max_size=g.n_events))
    assert crisp.skeleton(g.events, g.initial_state, d).observable == tuple(v == 1 for v in d)


def test_a_skeleton_of_an_automaton_keeps_the_marked_states_it_is_given():
    g = FuzzyAutomaton(example1().events, example1().state)
    assert crisp.skeleton_of(g, marked=[0]).marked == {0}
    assert crisp.skeleton_of(g).marked == {0, 1, 2}


def _skel(n, n_events, trans):
    return crisp.Skeleton(n, n_events, frozenset(trans), frozenset({0}), frozenset(range(n)),
                          (True,) * n_events)


@pytest.mark.parametrize("plant, spec, cont, verdict", [
    # event 0 is undefined in the plant, event 1 (uncontrollable) leaves the empty spec
    (_skel(1, 2, {(0, 1, 0)}), _skel(1, 2, set()), [], False),
    # event 0 leaves the spec but is controllable, event 1 leaves it and is not
    (_skel(1, 2, {(0, 0, 0), (0, 1, 0)}), _skel(1, 2, set()), [0], False),
    (_skel(1, 2, {(0, 0, 0), (0, 1, 0)}), _skel(1, 2, set()), [0, 1], True),
    # the violation two steps in, after a word the spec follows
    (_skel(2, 2, {(0, 0, 1), (1, 1, 1)}), _skel(2, 2, {(0, 0, 1)}), [0], False),
])
def test_controllability_checks_every_event_of_every_reachable_pair(plant, spec, cont, verdict):
    # K is controllable when no uncontrollable event the plant allows after a word of K
    # leads out of K: every event of a state is examined, whatever the lower events do.
    assert crisp.is_controllable(plant, spec, cont) is verdict


def test_an_empty_specification_is_controllable():
    # K = ∅ when either automaton has no initial state: nothing can leave it.
    plant = crisp.arbiter_plant(reach_structure(3), 0)
    empty = crisp.Skeleton(3, 3, plant.transitions, frozenset(), plant.marked, plant.observable)
    assert crisp.is_controllable(plant, empty, []) and crisp.is_controllable(empty, plant, [])


def _support(s):
    return frozenset(np.nonzero(s != 0)[0].tolist())


@given(fst.automata(max_states=4, max_events=3, exact=True), st.data())
@settings(max_examples=30)
def test_skeleton_tracks_the_support_of_every_run(g, data):
    # Remark 1's crisp reading: a product of positive possibilities is positive, so after
    # any word the FDES puts possibility exactly on the states its skeleton reaches.
    sk = crisp.skeleton_of(g)
    weighted = g.events if g.degrees is None else observable_events(g.events, g.degrees)
    assert crisp.post(sk, _support(g.initial_state)) == _support(
        next_state(g.initial_state, g.events, g.degrees))
    word = data.draw(st.lists(st.integers(0, g.n_events - 1), max_size=4))
    s, states = g.initial_state, sk.initial
    for e in word:
        s = next_state(s, weighted[e:e + 1])
        states = sk.successors(states, e)
        assert _support(s) == states
    assert (tuple(word) in crisp.language(sk, len(word))) == bool(states)


def _marked(n):
    return st.sets(st.integers(0, n - 1))


@needs_faudes
@given(fst.automata(max_states=5, max_events=3), st.data())
@settings(max_examples=40)
def test_reachability_and_language_agree_with_libfaudes(g, data):
    sk = crisp.skeleton_of(g, marked=data.draw(_marked(g.n_states)))
    assert crisp.reachable(sk) == crisp.faudes_reachable(sk)
    assert crisp.coreachable(sk) == crisp.faudes_coreachable(sk)
    k = data.draw(st.integers(0, 4))
    assert crisp.language(sk, k) == crisp.faudes_bounded_language(sk, k)
    assert crisp.language(sk, k, marked=True) == crisp.faudes_bounded_language(sk, k,
                                                                               marked=True)


@st.composite
def deterministic(draw, n_events, max_states=4):
    n = draw(st.integers(1, max_states))
    trans = set()
    for a in range(n):
        for e in range(n_events):
            b = draw(st.none() | st.integers(0, n - 1))
            if b is not None:
                trans.add((a, e, b))
    return crisp.Skeleton(n, n_events, frozenset(trans), frozenset({0}), frozenset(range(n)),
                          (True,) * n_events)


@needs_faudes
@given(st.integers(1, 3).flatmap(lambda e: st.tuples(
    deterministic(e), deterministic(e), st.sets(st.integers(0, e - 1)))))
@settings(max_examples=60)
def test_controllability_agrees_with_libfaudes(args):
    plant, spec, cont = args
    assert crisp.is_controllable(plant, spec, cont) == crisp.faudes_is_controllable(
        plant, spec, cont)


# --- the supervisory reading of the Arbiter (§4.4 Step 5, eq. 4.14–4.15) ------------------
#
# Under the DES coordinator one event of F_i fires per cycle. For a behaviour outside [B̂]
# the Arbiter withholds every event but α¹ (eq. 4.15 gives them the smallest, i.e. 0,
# possibility) and keeps α¹ (eq. 4.14 gives it the largest): α² … α^N are the controllable
# events, α¹ is never withheld, so it is uncontrollable. The specification "a deactivated
# behaviour never gains activity" is then controllable, and the supervisor that enables α¹
# alone stays within its supremal controllable sublanguage.

def _no_rise(n, e, m):
    return m <= n


@given(fst.reach_structures(max_states=5), st.data())
@settings(max_examples=30)
def test_deactivation_is_a_controllable_specification(g, data):
    n = g.number_of_nodes()
    start = data.draw(st.integers(0, n - 1))
    cont = range(1, n)
    plant = crisp.arbiter_plant(g, start)
    spec = crisp.arbiter_plant(g, start, allowed=_no_rise)
    arbiter = crisp.arbiter_plant(g, start, allowed=lambda a, e, b: e == 0)
    assert crisp.is_controllable(plant, spec, cont)
    assert crisp.is_controllable(plant, arbiter, cont)
    # Holding the top activity state is not: α¹ always leads down and cannot be withheld.
    top = crisp.arbiter_plant(g, n - 1, allowed=lambda a, e, b: b == n - 1)
    assert crisp.is_controllable(crisp.arbiter_plant(g, n - 1), top, cont) == (n == 1)
    if crisp.faudes_available():
        assert crisp.faudes_is_controllable(plant, spec, cont)
        sup = crisp.faudes_supcon(plant, spec, cont)
        assert crisp.language(sup, n + 1) == crisp.language(spec, n + 1)
        assert crisp.language(arbiter, n + 1) <= crisp.language(sup, n + 1)


@given(fst.modulators(max_behaviors=3, max_states=4, max_sensors=2, crisp=True), st.data())
@settings(max_examples=30)
def test_des_coordinator_keeps_the_specification(mod, data):
    # decide() itself: under the DES coordinator a behaviour outside [B̂] moves to a state no
    # higher than the one it was in (the crisp specification above).
    mod = des(mod)
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod))
        d = decide(mod, state, z, angles)
        for i in np.nonzero(~d.cooperative)[0]:
            if d.executed[i].any():
                assert d.executed[i].argmax() <= state.behaviors[i].argmax()
        state = d.state


@needs_faudes
def test_export_names_and_attributes():
    ex = example1()
    sk = crisp.skeleton(ex.events, [0.4, 0, 0], [1, 0.8, 1], marked=[2])
    g = crisp.to_faudes(sk, controllable=[1, 2])
    assert g.Size() == 3 and g.TransRelSize() == len(sk.transitions)
    assert sorted(g.EventName(e) for e in g.ControllableEvents()) == ["a2", "a3"]
    assert sorted(g.EventName(e) for e in g.UnobservableEvents()) == ["a2"]
    back = crisp.from_faudes(g, 3, 3)
    assert back.transitions == sk.transitions and back.initial == {0} and back.marked == {2}


def test_without_faudes_message(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_faudes(name, *args, **kw):
        if name == "faudes":
            raise ImportError(name)
        return real(name, *args, **kw)

    monkeypatch.setattr(builtins, "__import__", no_faudes)
    assert not crisp.faudes_available()
    with pytest.raises(FDESError, match=r"^faudes: the optional package is not installed "
                                        r"\(pip install faudes\)$"):
        crisp.to_faudes(crisp.skeleton(event_matrices(reach_structure(2), [1, 0]), [1, 0]))
