"""Fuzzing the boundary: malformed input always gets the toolkit's own error, naming the field.

``test_validation.py`` pins one message per hand-picked bad argument. Here hypothesis
generates the bad arguments: it takes a valid call of a public function (or a valid
model file), breaks exactly one argument in one of many ways (a bad entry such as NaN,
±inf, a value outside [0, 1], a string, None, a bool or a complex number; a wrong,
missing or extra dimension; a ragged nested list; a non-sequence), and asserts that the
call raises an :class:`~fdes_theory.errors.FDESError` whose message starts with the
broken argument's name. Any other exception, or no exception (a silent answer), fails.
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fdes_theory.automaton import FuzzyAutomaton, controllability, next_state, observability, step
from fdes_theory.behavior import SensorFDES, defuzzify, weighted_action
from fdes_theory.errors import FDESError
from fdes_theory.membership import PiecewiseLinear, memberships, partition
from fdes_theory.model import load_model, model_from_dict
from fdes_theory.structure import event_matrices, inconsistency_matrix, reach_structure
from fdes_theory.textbook import EXAMPLE1

FUZZ = settings(max_examples=150, deadline=None,
                suppress_health_check=[HealthCheck.too_slow])

# Entries that are never a possibility, a degree or a membership value.
BAD_ENTRIES = st.sampled_from([float("nan"), float("inf"), -float("inf"), -0.25, 1.5, -1e-9,
                               1 + 1e-9, 7, "0.5", None, True, False, 1j, [0.5], {"a": 1}])
# Entries that are never a finite real number.
BAD_REALS = st.sampled_from([float("nan"), float("inf"), -float("inf"), "1", None, True, 1j,
                             [1.0], {}])


def _nested(a):
    return a.tolist() if isinstance(a, np.ndarray) else copy.deepcopy(a)


@st.composite
def broken(draw, valid, entries=BAD_ENTRIES, *, batched=False, free_axes=()):
    """``(way, value)``: ``valid`` (an array-like of numbers) broken one way: a bad entry,
    not an array at all, a wrong shape or a ragged row. ``batched`` arguments broadcast
    over leading axes, so an extra leading axis is not a fault for them; the length of a
    ``free_axes`` axis may be anything (the number of events, say)."""
    arr = np.asarray(valid, dtype=object)
    ways = ["entry", "not an array", "shape", "ragged"]
    if arr.ndim < 2 and "ragged" in ways:
        ways.remove("ragged")
    way = draw(st.sampled_from(ways))
    if way == "entry":
        out = arr.copy()
        idx = tuple(draw(st.integers(0, n - 1)) for n in arr.shape)
        out[idx] = draw(entries)
        return way, _nested(out)
    if way == "not an array":  # (None means "not given")
        return way, draw(st.sampled_from(["abc", {"x": 1}, {0.5}, object(), 3.5]))
    if way == "ragged":
        rows = _nested(arr)
        target = rows
        while isinstance(target[0], list) and isinstance(target[0][0], list):
            target = target[draw(st.integers(0, len(target) - 1))]
        k = draw(st.integers(0, len(target) - 1))
        target[k] = target[k][:-1] if len(target[k]) > 1 else target[k] + [0.0, 0.0]
        return way, rows
    # shape: add a leading axis, drop the last axis, or change one length
    fixed = [k for k in range(arr.ndim) if k not in free_axes]
    change = draw(st.sampled_from(["drop"] + (["length"] if fixed else [])
                                  + ([] if batched else ["add"])))
    if change == "add":
        return way, [_nested(arr)]
    if change == "drop":
        return way, _nested(arr[..., 0])
    axis = draw(st.sampled_from(fixed))
    if draw(st.booleans()):  # one more row/column
        return way, _nested(np.concatenate([arr, np.take(arr, [0], axis=axis)], axis=axis))
    return way, _nested(np.take(arr, range(arr.shape[axis] - 1), axis=axis))


def expect_named_error(call, name, way="entry", fields=()):
    """``call()`` raises FDESError naming ``name``; for a shape fault, which may show as
    a mismatch with another argument, naming any of ``fields`` will do."""
    with pytest.raises(FDESError) as info:
        call()
    msg = str(info.value)
    named = {n.split("[")[0].strip() for n in msg.split(":")[0].split(",")}
    allowed = {name} | (set(fields) if way in ("shape", "ragged") else set())
    assert named <= allowed, msg
    assert "\n" not in msg and len(msg) < 400, msg


# --- one transition (eq. 4.4-4.10), Example 1's data as the valid call -------------------

E1 = dict(state=EXAMPLE1.state, events=EXAMPLE1.events, degrees=EXAMPLE1.degrees,
          L=EXAMPLE1.L, W=EXAMPLE1.W)


def _call_step(kw):
    return lambda: step(kw["state"], kw["events"], kw["degrees"], L=kw["L"], W=kw["W"])


@FUZZ
@given(data=st.data(), field=st.sampled_from(sorted(E1)))
def test_step_names_the_broken_argument(data, field):
    kw = dict(E1)
    way, kw[field] = data.draw(broken(E1[field], batched=True))
    expect_named_error(_call_step(kw), field, way, E1)


@FUZZ
@given(data=st.data(), which=st.sampled_from(["next_state", "observability", "controllability"]))
def test_transition_functions_name_the_broken_argument(data, which):
    s, ev, d, L, W = (E1[k] for k in ("state", "events", "degrees", "L", "W"))
    es = step(s, ev, d).event_next_states
    ns = next_state(s, ev, d)
    calls = {
        "next_state": (next_state, dict(state=s, events=ev, degrees=d)),
        "observability": (observability, dict(event_states=es, L=L)),
        "controllability": (controllability, dict(state=s, next_state=ns, W=W)),
    }
    fn, kw = calls[which]
    field = data.draw(st.sampled_from(sorted(kw)))
    way, value = data.draw(broken(kw[field], batched=True,
                                  free_axes=(0,) if field == "event_states" else ()))
    bad = dict(kw, **{field: value})
    expect_named_error(lambda: fn(**bad), field, way, kw)


@FUZZ
@given(data=st.data(), field=st.sampled_from(["events", "initial_state", "degrees", "L", "W"]))
def test_automaton_constructor_names_the_broken_argument(data, field):
    kw = dict(events=E1["events"], initial_state=E1["state"], degrees=E1["degrees"],
              L=E1["L"], W=E1["W"])
    way, kw[field] = data.draw(broken(kw[field]))
    expect_named_error(lambda: FuzzyAutomaton(**kw), field, way, kw)


# --- the model file ----------------------------------------------------------------------

DOC = {"state": E1["state"].tolist(), "events": E1["events"].tolist(),
       "observability_degrees": E1["degrees"].tolist(), "L": E1["L"].tolist(),
       "W": E1["W"].tolist()}


@FUZZ
@given(data=st.data(), field=st.sampled_from(sorted(DOC)))
def test_model_file_names_the_broken_field(data, field, tmp_path_factory):
    doc = copy.deepcopy(DOC)
    way, value = data.draw(broken(DOC[field]))
    try:
        json.dumps(value, allow_nan=True)
    except TypeError:  # not representable in JSON (complex, object, set): dict input only
        doc[field] = value
        expect_named_error(lambda: model_from_dict(doc), field, way, DOC)
        return
    doc[field] = value
    path = tmp_path_factory.mktemp("fuzz") / "model.json"
    path.write_text(json.dumps(doc, allow_nan=True))
    expect_named_error(lambda: load_model(path), field, way, DOC)


@FUZZ
@given(doc=st.recursive(st.none() | st.booleans() | st.floats() | st.text(max_size=3),
                        lambda c: st.lists(c, max_size=3) | st.dictionaries(
                            st.sampled_from(sorted(DOC) + ["x"]), c, max_size=4),
                        max_leaves=12))
def test_arbitrary_json_is_rejected_or_is_a_valid_model(doc):
    """Random JSON documents: either a valid model (then its step is a fuzzy vector)
    or the toolkit's own error, never another exception."""
    try:
        model = model_from_dict(doc)
    except FDESError as e:
        assert str(e) and "\n" not in str(e)
        return
    r = model.step().next_state
    assert np.all((r >= 0) & (r <= 1))


# --- structures, membership functions, sensors, β ------------------------------------------

G = reach_structure(3)
MFS = partition(0.0, 1.0, 3)


@FUZZ
@given(data=st.data())
def test_event_matrices_names_the_broken_possibilities(data):
    way, bad = data.draw(broken([0.9, 0.3, 0.1], batched=True))
    expect_named_error(lambda: event_matrices(G, bad), "possibilities", way)


@FUZZ
@given(data=st.data())
def test_inconsistency_matrix_names_the_broken_overlaps(data):
    way, bad = data.draw(broken([0.35, 0.35], free_axes=(0,)))
    expect_named_error(lambda: inconsistency_matrix(bad), "overlaps", way)


@FUZZ
@given(data=st.data(), field=st.sampled_from(["xs", "ys"]))
def test_piecewise_linear_names_the_broken_argument(data, field):
    kw = {"xs": (0.0, 0.5, 1.0), "ys": (0.0, 1.0, 0.0)}
    entries = BAD_REALS if field == "xs" else BAD_ENTRIES
    way, kw[field] = data.draw(broken(kw[field], entries))
    expect_named_error(lambda: PiecewiseLinear(**kw), field, way, kw)


@FUZZ
@given(value=st.sampled_from([float("nan"), float("inf"), -float("inf"), "1", None, True, 1j,
                              {}, [1.0, "x"], [[1.0], [2.0, 3.0]]]))
def test_memberships_names_the_broken_reading(value):
    expect_named_error(lambda: memberships(MFS, value), "z", "shape")


@FUZZ
@given(data=st.data(), field=st.sampled_from(["initial_state", "degrees"]))
def test_sensor_names_the_broken_argument(data, field):
    kw = dict(structure=G, mfs=MFS, initial_state=[0.1, 0.9, 0.1], degrees=[1.0, 1.0, 1.0])
    way, kw[field] = data.draw(broken(kw[field]))
    expect_named_error(lambda: SensorFDES(**kw), field, way, kw)


@FUZZ
@given(data=st.data())
def test_defuzzify_names_the_broken_state(data):
    way, bad = data.draw(broken([0.2, 0.5, 0.3], batched=True, free_axes=(0,)))
    expect_named_error(lambda: defuzzify(bad), "state", way)


@FUZZ
@given(data=st.data(), field=st.sampled_from(["magnitudes", "angles_deg"]))
def test_weighted_action_names_the_broken_argument(data, field):
    kw = dict(beta=[0.5, 1.0], magnitudes=[1.0, 2.0], angles_deg=[10.0, 100.0])
    way, kw[field] = data.draw(broken(kw[field], BAD_REALS))
    expect_named_error(lambda: weighted_action(**kw), field, way, kw)


# --- one decision cycle of the Chapter 5 modulator (§5.3) ----------------------------------

@FUZZ
@given(data=st.data(), field=st.sampled_from(["readings", "angles"]))
def test_decide_names_the_broken_input(data, field):
    from fdes_theory.apps.navigation import modulator
    from fdes_theory.behavior import decide, initial_state

    mod = modulator()
    kw = {"readings": [[500.0, 300.0, 40.0], [500.0, 300.0, 60.0], [500.0, 40.0, 60.0]],
          "angles": [10.0, 20.0, 100.0]}
    way, kw[field] = data.draw(broken(kw[field], BAD_REALS))
    expect_named_error(lambda: decide(mod, initial_state(mod), kw["readings"], kw["angles"]),
                       field, way, kw)


@FUZZ
@given(data=st.data(), field=st.sampled_from(["lo", "hi", "n", "overlap"]))
def test_partition_names_the_broken_argument(data, field):
    kw = dict(lo=0.0, hi=1000.0, n=3, overlap=0.2)
    bad = {"lo": BAD_REALS, "hi": BAD_REALS | st.just(-5.0),
           "n": st.sampled_from([0, -1, 2.5, "3", None, True]),
           "overlap": st.sampled_from([float("nan"), -0.1, 1.5, "0.2", None])}[field]
    kw[field] = data.draw(bad)
    expect_named_error(lambda: partition(kw["lo"], kw["hi"], kw["n"], overlap=kw["overlap"]),
                       field, "shape", ("lo", "hi"))
