"""The register of claims: what the thesis says its methods do, and whether the toolkit agrees.

Each entry is a claim the toolkit can test, in our words, with where the thesis
makes it and how it is tested. A :class:`Claim` is judged by a quick
computation (a worked example recomputed from the equations, a theorem checked
on the example model). A :class:`StudyClaim` is judged on a stored study
(:mod:`fdes_theory.studies`): its ``criterion`` reads the result of one setting
and says whether the claim holds there (True, False, or None when that result
cannot decide it); the *verdict* is the criterion on the default reconstruction,
and the *share of settings* is the fraction of the study's settings (the
plausible space of the open choices it varies) in which the claim holds.

Verdicts are ``"holds"``, ``"fails"`` or ``"undecided"``. :func:`evaluate`
judges one claim, :func:`scorecard` all of them (the book's scorecard page and
``python -m fdes_theory claims`` print it).

Examples
--------
>>> row = evaluate(claim("ch4.example1"))
>>> row["verdict"], row["share_of_settings"]
('holds', None)
>>> sorted({c.chapter for c in CLAIMS})
[3, 4, 5, 6, 7]
"""

from __future__ import annotations

import decimal
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import studies
from .errors import FDESTypeError, FDESValueError

__all__ = ["CLAIMS", "VERDICTS", "Claim", "StudyClaim", "Verdict", "by_option", "claim",
           "evaluate", "scorecard", "sensitivity"]

VERDICTS = ("holds", "fails", "undecided")


@dataclass(frozen=True)
class Verdict:
    """The judgement of one claim."""

    verdict: str
    share_of_settings: float | None
    evidence: str


@dataclass(frozen=True)
class Claim:
    """A claim judged by a quick computation: ``check()`` returns a :class:`Verdict`."""

    id: str
    chapter: int
    section: str
    text: str
    test: str
    """The tests that check it (pytest node ids)."""
    notebook: str
    """The book page (and section label) that shows it, e.g. ``"ch4_fdes"``."""
    check: Callable[[], Verdict]


@dataclass(frozen=True)
class StudyClaim:
    """A claim judged on the stored study ``study`` (see the module docstring)."""

    id: str
    chapter: int
    section: str
    text: str
    study: str
    criterion: Callable
    """``criterion(result_of_one_setting) -> True | False | None``."""
    describe: Callable
    """``describe(result_of_one_setting) -> str``: the numbers behind the verdict."""
    notebook: str
    test: str = ""


def _word(holds) -> str:
    return "undecided" if holds is None else "holds" if holds else "fails"


def _decimals(x) -> int:
    return max(0, -decimal.Decimal(str(x)).as_tuple().exponent)


def _agree(printed, recomputed) -> bool:
    """Whether every printed number is the recomputed one rounded to its printed digits."""
    p = np.ravel(np.asarray(printed, dtype=float))
    r = np.ravel(np.asarray(recomputed, dtype=float))
    tol = np.array([0.5 * math.pow(10.0, -_decimals(x)) for x in np.ravel(printed)]) + 1e-12
    return p.shape == r.shape and bool((np.abs(p - r) <= tol).all())


def _fmt(v) -> str:
    return "[" + ", ".join(f"{float(x):.6g}" for x in np.ravel(v)) + "]"


def _printed_check(key: str, compute: Callable, what: str) -> Callable[[], Verdict]:
    """A check that compares PRINTED[key] with compute() (rounded to the printed digits)."""

    def check():
        from .textbook import PRINTED

        printed, got = PRINTED[key], compute()
        ok = _agree(printed, got)
        return Verdict(_word(ok), None, f"{what}: printed {_fmt(printed)}, "
                                        f"recomputed {_fmt(got)}")

    return check


# --- Chapter 4: the worked examples and theorems, recomputed --------------------------------

def _ex1(exact=True):
    from .textbook import example1

    return example1(exact=exact)


def _ex1_states():
    from .automaton import event_next_states

    e = _ex1()
    return event_next_states(e.state, e.events)


def _ex1_next():
    from .automaton import next_state

    e = _ex1()
    return next_state(e.state, e.events)


def _ex2_step():
    from .automaton import step

    e = _ex1()
    return step(e.state, e.events, e.degrees, L=e.L, W=e.W)


def _ex2_unobservable():
    from .algebra import unobservable

    return np.stack([unobservable(a) for a in _ex1().events])


def _ex3_controllability():
    from .automaton import controllability
    from .textbook import PRINTED

    e = _ex1()
    return controllability(e.state, np.array(PRINTED["ex2.next_state"]), e.W.astype(float))


def _ex4_outputs():
    from .automaton import next_state
    from .structure import event_matrices, reach_structure
    from .textbook import EXAMPLE4

    g = reach_structure(3)
    return np.stack([next_state(s, event_matrices(g, p)) for s, p in
                     zip(EXAMPLE4["sensor_states"], EXAMPLE4["possibilities"], strict=True)])


def _ex4_gamma():
    from .behavior import combine_outputs
    from .textbook import PRINTED

    return combine_outputs(np.array(PRINTED["ex4.sensor_outputs"]))


def _ex4_next():
    from .automaton import next_state
    from .structure import event_matrices, reach_structure
    from .textbook import EXAMPLE4, PRINTED

    return next_state(EXAMPLE4["behavior_state"],
                      event_matrices(reach_structure(3), np.array(PRINTED["ex4.gamma"])))


def _ex5_arbiter():
    from .behavior import arbitrate
    from .textbook import EXAMPLE5, PRINTED

    e = EXAMPLE5
    win, coop = arbitrate(e["predicted"], e["priorities"], e["angles"], e["delta"])
    got = (int(win) + 1, (np.flatnonzero(coop) + 1).tolist())
    want = (PRINTED["ex5.winner"], PRINTED["ex5.cooperative"])
    return Verdict(_word(got == want), None, f"winner B{got[0]}, cooperative "
                   f"{[f'B{i}' for i in got[1]]}; printed B{want[0]}, "
                   f"{[f'B{i}' for i in want[1]]}")


def _ex5_deactivating():
    from .behavior import deactivating_events
    from .structure import reach_structure
    from .textbook import EXAMPLE5

    ev = deactivating_events(reach_structure(3), EXAMPLE5["predicted"][0])
    return ev.max(axis=(1, 2))[:2]


def _ex5_executed():
    """Theorem 1 and eq. 4.14–4.15 bound what Example 5 can print as the executed states."""
    from .automaton import next_state
    from .behavior import deactivating_events
    from .structure import reach_structure
    from .textbook import EXAMPLE5, PRINTED

    p, printed = EXAMPLE5["predicted"], np.array(PRINTED["ex5.executed"])
    bound = next_state(np.ones(3), deactivating_events(reach_structure(3), p[0])).max()
    b1_ok = printed[0].max() <= bound + 1e-12
    coop_ok = _agree(printed[1:], p[1:])
    return Verdict(_word(b1_ok and coop_ok), None,
                   f"printed ṡ̃₁ has {printed[0].max():g} > {bound:.2f}, the most eq. 4.14–4.15 "
                   f"allow; printed ṡ̃₂, ṡ̃₃ = {_fmt(printed[1:])} but Theorem 1 gives the "
                   f"predictions {_fmt(p[1:])}")


def _ex5_beta():
    from .behavior import defuzzify
    from .textbook import PRINTED

    return defuzzify(np.array(PRINTED["ex5.executed"]))


def _ex5_angle():
    from .behavior import weighted_action
    from .textbook import EXAMPLE5

    return list(weighted_action(_ex5_beta(), EXAMPLE5["magnitudes"], EXAMPLE5["angles"]))


def _ex7():
    from .behavior import operation_count
    from .textbook import example_modulator

    return [operation_count(example_modulator(3, 6)), operation_count(example_modulator(3, 3))]


def _ex8_L():
    from .structure import inconsistency_matrix
    from .textbook import EXAMPLE8

    return inconsistency_matrix(EXAMPLE8["overlaps"])


def _ex8_W():
    from .structure import reach_structure, undesired_transitions

    return undesired_transitions(reach_structure(3))


def _theorem1():
    """Theorem 1 on the example modulator: every cooperative F_i executes its prediction."""
    from .behavior import decide, initial_state
    from .textbook import example_modulator

    mod = example_modulator()
    rng = np.random.default_rng(1)
    state, checked, bad = initial_state(mod), 0, 0
    for _ in range(200):
        z = [rng.uniform(0, 1, len(b.sensors)).tolist() for b in mod.behaviors]
        d = decide(mod, state, z, rng.uniform(0, 90, len(mod.behaviors)).tolist())
        for i in np.flatnonzero(d.cooperative):
            checked += 1
            bad += not np.array_equal(d.executed[i], d.predicted[i])
        state = d.state
    return Verdict(_word(bad == 0), None, f"{checked} cooperative behaviours in 200 cycles of "
                   f"the example modulator, {bad} executed other than predicted; also "
                   f"property-tested on random models")


def _theorem2():
    """Theorem 2's deactivation: eq. 4.14–4.15 never raise β for N ≤ 3, but can for N = 4."""
    from .automaton import next_state
    from .behavior import deactivating_events, defuzzify
    from .errors import exact
    from .structure import event_matrices, reach_structure

    g4 = reach_structure(4)
    s4 = exact([0.25, 0, 0, 0.75])
    p4 = next_state(s4, event_matrices(g4, exact([0.4, 0.3, 0.1, 0])))
    x4 = next_state(s4, deactivating_events(g4, p4))
    b_pred, b_exec = float(defuzzify(p4)), float(defuzzify(x4))
    return Verdict(_word(b_exec <= b_pred), None,
                   f"N = 4, s = [1/4, 0, 0, 3/4], γ = [0.4, 0.3, 0.1, 0]: β {b_pred:.3f} "
                   f"predicted, {b_exec:.3f} after the deactivating events (for N ≤ 3 they never "
                   f"raise β: property-tested)")


def _des_oc():
    """§5.6.2: the DES coordinator gives O_a = C_a = 1 (from its crisp initial state)."""
    from .apps import navigation as nav
    from .behavior import decide, initial_state

    mod = nav.coordinator("des")
    rng = np.random.default_rng(2)
    state, worst = initial_state(mod), 1.0
    for _ in range(100):
        z = [[float(rng.uniform(0, 3000)), float(rng.uniform(0, 1500)),
              float(rng.uniform(0, 180))], [float(rng.uniform(0, 3000)),
              float(rng.uniform(0, 1500)), float(rng.uniform(0, 180))],
             [float(rng.uniform(0, 3000)), float(rng.uniform(0, 180)),
              float(rng.uniform(0, 180))]]
        d = decide(mod, state, z, rng.uniform(-180, 180, 3).tolist())
        worst = min(worst, float(d.observability.min()), float(d.controllability.min()))
        state = d.state
    return Verdict(_word(worst == 1.0), None, f"smallest O_i or C_i over 100 random cycles of "
                   f"the DES coordinator: {worst:g} (it starts crisp; from the fuzzy initial "
                   f"state of §5.3 the first cycle has O < 1, see the errata)")


_T = "tests/test_textbook.py"
_CH4 = (
    Claim("ch4.example1", 4, "Example 1, eq. 4.4–4.5",
          "Example 1's per-event next states and the overall next state follow from the "
          "max-product step.", f"{_T}::test_example1_next_states_exact", "ch4_fdes",
          _printed_check("ex1.event_next_states", _ex1_states, "ṡ¹, ṡ², ṡ³")),
    Claim("ch4.example1-next", 4, "Example 1, eq. 4.5",
          "Example 1's overall next state is the element-wise maximum.",
          f"{_T}::test_example1_next_states_exact", "ch4_fdes",
          _printed_check("ex1.next_state", _ex1_next, "ṡ")),
    Claim("ch4.example2-unobservable", 4, "Example 2, eq. 4.6",
          "Example 2's unobservable forms of the three events follow from eq. 4.6.",
          f"{_T}::test_example2_unobservable_forms_exact", "ch4_fdes",
          _printed_check("ex2.unobservable", _ex2_unobservable, "ά¹, ά², ά³")),
    Claim("ch4.example2-states", 4, "Example 2, eq. 4.8",
          "Example 2's observability-weighted next states follow from eq. 4.8.",
          f"{_T}::test_example2_event2_third_component_is_misprinted", "errata",
          _printed_check("ex2.event_next_states", lambda: _ex2_step().event_next_states,
                         "ṡ¹, ṡ², ṡ³")),
    Claim("ch4.example2-observability", 4, "Example 2, eq. 4.9",
          "Example 2's state-based observability is O = 0.8758.",
          f"{_T}::test_example2_observability_recomputed", "errata",
          _printed_check("ex2.observability", lambda: _ex2_step().observability, "O")),
    Claim("ch4.example3", 4, "Example 3, eq. 4.10",
          "Example 3's state-based controllability is C = 0.8992.",
          f"{_T}::test_example3_controllability_exact", "ch4_fdes",
          _printed_check("ex3.controllability", _ex3_controllability, "C")),
    Claim("ch4.example4-outputs", 4, "Example 4, eq. 4.11",
          "Example 4's sensor FDES outputs follow from its printed event possibilities "
          "(with current states chosen for the lost Fig. 4.3).",
          f"{_T}::test_example4_sensor_outputs_from_chosen_initial_states", "ch4_fdes",
          _printed_check("ex4.sensor_outputs", _ex4_outputs, "ṡ_i1, ṡ_i2")),
    Claim("ch4.example4-gamma", 4, "Example 4, eq. 4.13",
          "Example 4's event possibilities of F_i are the element-wise mean of the F_ij outputs.",
          f"{_T}::test_example4_gamma_is_the_elementwise_mean", "ch4_fdes",
          _printed_check("ex4.gamma", _ex4_gamma, "γ")),
    Claim("ch4.example4-next", 4, "Example 4, eq. 4.12",
          "Example 4's next state of F_i follows from eq. 4.12 with the printed γ.",
          f"{_T}::test_example4_behaviour_state_cannot_be_reproduced_with_the_reach_structure",
          "errata", _printed_check("ex4.next_state", _ex4_next, "ṡ_i")),
    Claim("ch4.example5-arbiter", 4, "Example 5, §4.4 Steps 1–4",
          "In Example 5 the Arbiter picks B₂ and makes B₂, B₃ cooperative.",
          f"{_T}::test_example5_arbiter_steps_1_to_4", "ch4_fdes", _ex5_arbiter),
    Claim("ch4.example5-deactivating", 4, "Example 5, eq. 4.14–4.15",
          "In Example 5 the deactivating events of B₁ have possibilities 0.42 and 0.12.",
          f"{_T}::test_example5_step5_deactivating_events", "ch4_fdes",
          _printed_check("ex5.deactivating", _ex5_deactivating, "α̃¹, α̃²")),
    Claim("ch4.example5-executed", 4, "Example 5, Theorem 1, eq. 4.14–4.15",
          "Example 5's executed states are consistent with Theorem 1 and the deactivating "
          "events.", f"{_T}::test_example5_printed_executed_state_of_b1_is_impossible",
          "errata", _ex5_executed),
    Claim("ch4.example5-beta", 4, "Example 5, eq. 4.16",
          "Example 5's modulating factors follow from its executed states by the centroid.",
          f"{_T}::test_example5_beta_and_action", "ch4_fdes",
          _printed_check("ex5.beta", _ex5_beta, "β")),
    Claim("ch4.example5-action", 4, "Example 5, eq. 4.1",
          "Example 5's combined action is 1.6∠55.665°.", f"{_T}::test_example5_beta_and_action",
          "errata", _printed_check("ex5.action", _ex5_angle, "|A|, ∠A")),
    Claim("ch4.example7", 4, "Example 7, §4.4.1",
          "A two-level decomposition halves the operations of one cycle (810 → 405).",
          f"{_T}::test_example7_operation_counts", "ch4_fdes",
          _printed_check("ex7.operations", _ex7, "operations")),
    Claim("ch4.example8-L", 4, "Example 8, eq. 4.18–4.19",
          "Example 8's inconsistency matrix follows from neighbouring overlaps of 0.5.",
          f"{_T}::test_example8_L_from_overlaps_exact", "ch4_fdes",
          _printed_check("ex8.L", _ex8_L, "L")),
    Claim("ch4.example8-W", 4, "Example 8, §4.5.4",
          "Example 8's W marks the direct transitions between states 1 and 3 as undesired.",
          f"{_T}::test_example8_W_from_the_structure", "ch4_fdes",
          _printed_check("ex8.W", _ex8_W, "W")),
    Claim("ch4.theorem1", 4, "Theorem 1",
          "A cooperative behaviour executes exactly its predicted state.",
          "tests/test_theorem1.py", "ch4_fdes", _theorem1),
    Claim("ch4.theorem2", 4, "Theorem 2, eq. 4.14–4.15",
          "The deactivating events of a non-cooperative behaviour never raise its "
          "modulating factor.", "tests/test_properties.py", "errata", _theorem2),
    Claim("ch5.des-oc", 5, "§5.6.2",
          "The DES coordinator always has O_a = C_a = 1.", "tests/test_modulator.py",
          "errata", _des_oc),
)


# --- Studies: the shared rule for seeded trials ----------------------------------------------

#: A statement about single runs (the thesis reports one run per cell) holds for a setting
#: when it holds in more than this share of its seeded trials.
TRIAL_RULE = 0.5


def _rows(result, **match):
    return [r for r in result["rows"] if all(r.get(k) == v for k, v in match.items())]


def _rate(rows, pred) -> float | None:
    return None if not rows else sum(bool(pred(r)) for r in rows) / len(rows)


def _mostly(rate) -> bool | None:
    return None if rate is None else rate > TRIAL_RULE


def _all_cases(result, coordinator, pred, cases):
    rates = [_rate(_rows(result, case=c, coordinator=coordinator), pred) for c in cases]
    if any(r is None for r in rates):
        return None
    return all(_mostly(r) for r in rates)


def _case_rates(result, coordinator, pred, cases) -> str:
    parts = []
    for c in cases:
        rows = _rows(result, case=c, coordinator=coordinator)
        k = sum(bool(pred(r)) for r in rows)
        parts.append(f"{c}: {k}/{len(rows)}")
    return ", ".join(parts)


_CASES5 = ("I", "II", "III")


def _clean_arrival(r):
    return r["reached"] and r["COL"] == 0


def _fail(r):
    return not r["reached"]


def _ratio_dtra(result, c):
    def mean(coord):
        v = [r["D_tra_mm"] for r in _rows(result, case=c, coordinator=coord) if r["reached"]]
        return float(np.mean(v)) if v else None
    a, b = mean("fdes"), mean("unmodulated")
    return None if a is None or b is None else a / b


#: Table 5.1's largest FDES / unmodulated distance ratio is 10591 / 8519 = 1.24 (Case II).
DTRA_RATIO = 1.25


def _ch5_distance(result):
    ratios = [_ratio_dtra(result, c) for c in _CASES5]
    return None if any(x is None for x in ratios) else all(x <= DTRA_RATIO for x in ratios)


def _ch5_distance_text(result):
    return ", ".join(f"{c}: {'–' if x is None else f'{x:.2f}'}"
                     for c in _CASES5 for x in [_ratio_dtra(result, c)])


def _near_far(result):
    """The FDES runs of §5.7's moving obstacle that were both near it and far from it."""
    return [r for r in _rows(result, case="moving", coordinator="fdes")
            if r.get("oc_near") == r.get("oc_near") and r.get("oc_far") == r.get("oc_far")
            and "oc_near" in r]


def _slows(result):
    return _mostly(_rate(_near_far(result), lambda r: r["oc_near"] < r["oc_far"]))


def _slows_text(result):
    rows = _near_far(result)
    if not rows:
        return "the robot was never both near (< 1.5 m) and far (> 2.5 m) from the mover"
    k = sum(r["oc_near"] < r["oc_far"] for r in rows)
    near = float(np.mean([r["oc_near"] for r in rows]))
    far = float(np.mean([r["oc_far"] for r in rows]))
    return (f"O_a·C_a lower near the mover in {k}/{len(rows)} runs (mean {near:.2f} within "
            f"1.5 m, {far:.2f} beyond 2.5 m)")


def _study5(id_, section, text, criterion, describe):
    return StudyClaim(id_, 5, section, text, "ch5", criterion, describe,
                      "ch5_navigation", "tests/test_nav.py")


_CH5 = (
    _study5("ch5.fdes-reaches-every-case", "§5.5, Table 5.1",
            "The FDES coordinator reaches the goal without collision in Cases I–III.",
            lambda r: _all_cases(r, "fdes", _clean_arrival, _CASES5),
            lambda r: "clean arrivals " + _case_rates(r, "fdes", _clean_arrival, _CASES5)),
    _study5("ch5.des-fails-case-III", "§5.5, §5.6.2, Table 5.1",
            "The DES coordinator fails Case III (the narrow passage).",
            lambda r: _mostly(_rate(_rows(r, case="III", coordinator="des"), _fail)),
            lambda r: "failures " + _case_rates(r, "des", _fail, ("III",))),
    _study5("ch5.des-reaches-I-II", "§5.5, Table 5.1",
            "The DES coordinator reaches the goal without collision in Cases I and II.",
            lambda r: _all_cases(r, "des", _clean_arrival, ("I", "II")),
            lambda r: "clean arrivals " + _case_rates(r, "des", _clean_arrival, ("I", "II"))),
    _study5("ch5.arbitration-fails-every-case", "§5.5, §5.6.3, Table 5.1",
            "Behaviour arbitration fails every case.",
            lambda r: _all_cases(r, "arbitration", _fail, _CASES5),
            lambda r: "failures " + _case_rates(r, "arbitration", _fail, _CASES5)),
    _study5("ch5.unmodulated-collides", "§5.5, §5.6.1, Table 5.1",
            "The unmodulated coordinator collides in every case.",
            lambda r: _all_cases(r, "unmodulated", lambda x: x["COL"] > 0, _CASES5),
            lambda r: "trials with a collision "
                      + _case_rates(r, "unmodulated", lambda x: x["COL"] > 0, _CASES5)),
    _study5("ch5.fdes-distance", "§5.6.4, Table 5.1",
            f"The FDES coordinator travels about as far as the unmodulated one (mean D_tra at "
            f"most {DTRA_RATIO}× in every case, the thesis's largest ratio being 1.24).",
            _ch5_distance, lambda r: "D_tra ratio FDES/unmodulated " + _ch5_distance_text(r)),
    _study5("ch5.oc-slows-near-mover", "§5.6.4, §5.7, Fig. 5.13",
            "With the FDES coordinator, O_a·C_a drops (the robot slows down and samples "
            "faster) when the moving obstacle is near.", _slows, _slows_text),
)


def _ch6_rate(result, method, key):
    rows = _rows(result, method=method)
    return _rate(rows, lambda r: r[key])


def _ch6_col(result, method, key="collisions"):
    return _rate(_rows(result, method=method), lambda r: r[key] > 0)


def _ch6_text(result):
    parts = []
    for m in ("fdes", "sequencing"):
        rows = _rows(result, method=m)
        ok = sum(r["anchoring_success"] for r in rows)
        col = sum(r["collisions"] > 0 for r in rows)
        obs = sum(r.get("obstacle_collisions", 0) > 0 for r in rows)
        episodes = sum(r["collisions"] for r in rows)
        parts.append(f"{m}: anchored {ok}/{len(rows)}, trials with a collision {col}/{len(rows)} "
                     f"({obs} at an obstacle; {episodes} contact episodes)")
    return "; ".join(parts)


def _within_wilson(result, method, target):
    from .stats import wilson

    rows = _rows(result, method=method)
    if not rows:
        return None
    lo, hi = wilson(sum(r["anchoring_success"] for r in rows), len(rows))
    return lo <= target <= hi


def _reaches(result, method, target):
    """Whether the 95 % Wilson interval of the anchoring rate reaches ``target`` or above."""
    from .stats import wilson

    rows = _rows(result, method=method)
    if not rows:
        return None
    return wilson(sum(r["anchoring_success"] for r in rows), len(rows))[1] >= target


def _gt(a, b):
    return None if a is None or b is None else a > b


def _lt(a, b):
    return None if a is None or b is None else a < b


def _misread(result):
    m = result.get("misread")
    if m is None:
        return None
    clear, blocked = m["clear"], m["obstacle"]
    return blocked["z41_mm"] < clear["z41_mm"] - 500 and blocked["beta4"] > blocked["beta6"]


def _misread_text(result):
    m = result.get("misread")
    if m is None:
        return "no Case II scene stored"
    c, b = m["clear"], m["obstacle"]
    return (f"z41 {c['z41_mm']:.0f} mm clear, {b['z41_mm']:.0f} mm with the obstacle beside the "
            f"line of sight; then β4 = {b['beta4']:.2f}, β6 = {b['beta6']:.2f}, winner B"
            f"{b['winner']}")


def _study6(id_, section, text, criterion, describe=_ch6_text):
    return StudyClaim(id_, 6, section, text, "ch6", criterion, describe, "ch6_box_pulling",
                      "tests/test_pulling.py")


_CH6 = (
    _study6("ch6.fdes-anchors-more", "§6.5, Table 6.2",
            "The FDES coordinator anchors the box more often than perceptual sequencing.",
            lambda r: _gt(_ch6_rate(r, "fdes", "anchoring_success"),
                          _ch6_rate(r, "sequencing", "anchoring_success"))),
    _study6("ch6.fdes-anchoring-90", "§6.5, Table 6.2",
            "The FDES coordinator anchors in about 90 % of trials (9 of 10) or more: the 95 % "
            "Wilson interval of our rate reaches 0.9.",
            lambda r: _reaches(r, "fdes", 0.9)),
    _study6("ch6.sequencing-anchoring-60", "§6.5, Table 6.2",
            "Perceptual sequencing anchors in about 60 % of trials (6 of 10; our 95 % Wilson "
            "interval contains 0.6).",
            lambda r: _within_wilson(r, "sequencing", 0.6)),
    _study6("ch6.fdes-no-collisions", "§6.5, Table 6.2",
            "The FDES coordinator does not collide (0 collisions in 10 trials; here: in at most "
            "one trial in ten).",
            lambda r: None if _ch6_col(r, "fdes") is None else _ch6_col(r, "fdes") <= 0.1),
    _study6("ch6.sequencing-collides", "§6.5, Table 6.2",
            "Perceptual sequencing collides with the obstacle at p₁ (4 collisions in 10 trials; "
            "here: a collision with an obstacle in at least one trial in ten).",
            lambda r: None if _ch6_col(r, "sequencing", "obstacle_collisions") is None
            else _ch6_col(r, "sequencing", "obstacle_collisions") >= 0.1),
    _study6("ch6.fdes-fewer-collisions", "§6.5, Table 6.2",
            "The FDES coordinator has fewer trials with a collision than perceptual sequencing.",
            lambda r: _lt(_ch6_col(r, "fdes"), _ch6_col(r, "sequencing"))),
    _study6("ch6.case2-misread", "§6.5, Case II",
            "An obstacle between the robot and the box is read as the box (the range comes from "
            "the sonar along the box's bearing), so swirl-object rises instead of "
            "swirl-obstacle.", _misread, _misread_text),
)


# --- Chapter 7: the experiments of §7.4.3 on the stored traces -------------------------------

def _trace(result, number):
    return [t for t in result["rows"] if t["experiment"] == number]


def _per_seed(result, number, pred):
    runs = _trace(result, number)
    return _rate(runs, pred)


def _saturation_cycle(run) -> int:
    w = np.array(run["weight"])
    return int(np.argmax(w >= w.max() - 0.01)) + 1          # 1-based, as the thesis counts


def _switch_cycle(run, to="yellow card"):
    names = run["attended"]
    return next((k for k, n in enumerate(names) if n == to), None)


def _cue_response(run, start, name, within=5):
    names = run["attended"][start:start + within]
    return name in names


#: A cue "peaks" (Fig. 7.12(a)) when the attended weight during the cue, without first dipping
#: more than PEAK_MARGIN below the level just before it, rises more than PEAK_MARGIN above
#: both that level and the level after the cue ends (means of the 3 cycles either side).
PEAK_MARGIN = 0.02


def _cue_levels(run, start, length=10):
    from .apps.attention import cue_levels

    return cue_levels(run["weight"], start, length)


def _cue_peak(run, start):
    before, low, high, after = _cue_levels(run, start)
    return low >= before - PEAK_MARGIN and high > max(before, after) + PEAK_MARGIN


def _learned_in_order(run, onsets=(22, 44), names=("red box", "yellow card", "green book"),
                      within=20):
    """Three objects learned one after another: the k-th learned is ``names[k]``, the first by
    cycle ``within``, each later one within ``within`` cycles of its onset."""
    got, prev = [], 0
    for k, n in enumerate(run["n_learned"]):
        if n > prev:
            got.append((k, run["attended"][k]))
        prev = n
    if [name for _, name in got[:3]] != list(names):
        return False
    limits = (within, onsets[0] + within, onsets[1] + within)
    return all(k <= lim for (k, _), lim in zip(got, limits, strict=False))


def _learned_text(run):
    got, prev = [], 0
    for k, n in enumerate(run["n_learned"]):
        if n > prev:
            got.append(f"{run['attended'][k]} by cycle {k + 1}")
        prev = n
    return "; ".join(got) or "nothing learned"


def _centred(run):
    return abs(run["pan_deg"][-1]) < 0.5 and abs(run["tilt_deg"][-1]) < 0.5


def _study7(id_, section, text, number, pred, describe):
    return StudyClaim(id_, 7, section, text, "ch7",
                      lambda r: _mostly(_per_seed(r, number, pred)),
                      describe, "ch7_visual_attention", "tests/test_attention.py")


def _describe7(number, what):
    fn = _DESCRIBE[what]
    return lambda result: f"{what}: " + ", ".join(str(fn(run)) for run in _trace(result, number))


_DESCRIBE = {
    "saturation cycle per seed": _saturation_cycle,
    "last pan, tilt command per seed (deg)": lambda run: (round(run["pan_deg"][-1], 2),
                                                          round(run["tilt_deg"][-1], 2)),
    "first cycle on the yellow card per seed (0-based)": _switch_cycle,
    "learned per seed": _learned_text,
    "attended 5 cycles after the location cue (75)": lambda run: run["attended"][80],
    "attended after the feature cues (85, 100)": lambda run: (run["attended"][88],
                                                              run["attended"][103]),
    "weight before, lowest and highest during, after cues 75, 85, 100": lambda run: tuple(
        tuple(round(v, 2) for v in _cue_levels(run, c)) for c in (75, 85, 100)),
}

_CH7 = (
    _study7("ch7.exp1-saturation", "§7.4.3, Fig. 7.8(a)",
            "In experiment 1 the weight of the attended object climbs and saturates by about "
            "the 6th decision cycle (here: in the 5th to 7th, counting from 1).", 1,
            lambda run: 5 <= _saturation_cycle(run) <= 7,
            _describe7(1, "saturation cycle per seed")),
    _study7("ch7.exp1-centred", "§7.4.3, Fig. 7.8(c)",
            "In experiment 1 the pan and tilt commands converge to 0 as the object is centred "
            "(here: both below 0.5° in the last cycle).", 1, _centred,
            _describe7(1, "last pan, tilt command per seed (deg)")),
    _study7("ch7.exp2-switch", "§7.4.3, Fig. 7.9",
            "In experiment 2 the red object is attended first and the novelty bias moves "
            "attention to the yellow one after the 10th decision cycle.", 2,
            lambda run: run["attended"][0] == "red disc" and _switch_cycle(run) in (10, 11),
            _describe7(2, "first cycle on the yellow card per seed (0-based)")),
    _study7("ch7.exp3-learning", "§7.4.3, Fig. 7.11",
            "In experiment 3 the three objects are learned one after another, the red box "
            "first, then the yellow card, then the green book (here: the first by cycle 20, "
            "each later one within 20 cycles of its onset).", 3, _learned_in_order,
            _describe7(3, "learned per seed")),
    _study7("ch7.exp3-location-cue", "§7.4.3, Fig. 7.12",
            "In experiment 3 the location cue (cycle 75) brings the green book into attention.",
            3, lambda run: _cue_response(run, 75, "green book"),
            _describe7(3, "attended 5 cycles after the location cue (75)")),
    _study7("ch7.exp3-feature-cues", "§7.4.3, Fig. 7.12",
            "In experiment 3 the feature cues bring the yellow card (cycle 85) and then the red "
            "box (cycle 100) into attention.", 3,
            lambda run: _cue_response(run, 85, "yellow card")
            and _cue_response(run, 100, "red box"),
            _describe7(3, "attended after the feature cues (85, 100)")),
    _study7("ch7.exp3-cue-peaks", "§7.4.3, Fig. 7.12(a)",
            "In experiment 3 the weight of the attended object peaks at each cue (75, 85, 100): "
            "it rises above the level before and after the cue without dipping first (by more "
            f"than {PEAK_MARGIN}).", 3, lambda run: all(_cue_peak(run, c) for c in (75, 85, 100)),
            _describe7(3, "weight before, lowest and highest during, after cues 75, 85, 100")),
)


# --- Chapter 3: the statements of §3.4.3 ------------------------------------------------------

def _ch3_claims():
    """One StudyClaim per statement that apps.ch3_results.claims() checks."""
    from .apps.ch3_results import CASES, METHOD_NAMES, THESIS

    names = []
    for c in CASES:
        for m in METHOD_NAMES:
            t = THESIS[(c, m)]
            if t["reached"] is not None:
                names.append((f"ch3.{c}.{m}.reached",
                              f"Case {c}: {METHOD_NAMES[m]} "
                              f"{'reaches' if t['reached'] else 'does not reach'} the target"))
            if t["collided"] is not None:
                names.append((f"ch3.{c}.{m}.collided",
                              f"Case {c}: {METHOD_NAMES[m]} "
                              f"{'collides' if t['collided'] else 'does not collide'}"))
    names += [("ch3.method2-most-collisions", "Method 2 collides the most"),
              ("ch3.method2-shortest-path", "Method 2 has the shortest path"),
              ("ch3.method2-shortest-time", "Method 2 has the shortest time"),
              ("ch3.method2-smoothest", "Method 2 has the smoothest trajectory (least Δv)"),
              ("ch3.method1-longer-path", "Cases III, IV: Method 1 has a longer path than "
                                          "Method 3"),
              ("ch3.method1-longer-time", "Cases III, IV: Method 1 has a longer time than "
                                          "Method 3")]

    def pick(text, key):
        def f(result):
            from .apps.ch3_results import claims as check

            for row in check(result["rows"]):
                if row["claim"] == text:
                    return row[key]
            return None
        return f

    return tuple(StudyClaim(i, 3, "§3.4.3", t + ".", "ch3", pick(t, "holds"), pick(t, "ours"),
                            "ch3_fuzzy_schemas", "tests/test_ch3_results.py")
                 for i, t in names)


#: Every registered claim, by chapter.
CLAIMS: tuple = (*_CH4, *_ch3_claims(), *_CH5, *_CH6, *_CH7)


def claim(id: str):
    """The registered claim ``id``."""
    if not isinstance(id, str):
        raise FDESTypeError(f"id: expected a claim's id, got {type(id).__name__}")
    for c in CLAIMS:
        if c.id == id:
            return c
    raise FDESValueError(f"id: no claim {id!r} is registered")


def _study_verdict(c: StudyClaim, study: dict) -> Verdict:
    default = studies.default_result(study)
    holds = c.criterion(default)
    share = None
    if len(study["settings"]) > 1:
        judged = [c.criterion(r) for r in study["results"]]
        judged = [j for j in judged if j is not None]
        share = sum(map(bool, judged)) / len(judged) if judged else None
    return Verdict(_word(holds), share, c.describe(default))


def by_option(c: StudyClaim, study: dict) -> dict:
    """``{option: {value: share}}``: for each option the study varies, the share of the
    settings with that value in which the claim holds (settings it cannot decide left out)."""
    settings, results = study["settings"], study["results"]
    options = sorted({k for s in settings for k in s["options"]})
    out = {}
    for opt in options:
        by = {}
        for s, r in zip(settings, results, strict=True):
            j = c.criterion(r)
            if j is not None and opt in s["options"]:
                by.setdefault(repr(s["options"][opt]), []).append(bool(j))
        out[opt] = {v: sum(x) / len(x) for v, x in by.items() if x}
    return out


def sensitivity(c: StudyClaim, study: dict, top: int = 2) -> list[tuple[str, float]]:
    """The options of ``study`` the claim depends on most: ``[(option, spread)]``.

    For each option the study varies, the spread is the largest difference, across the
    option's values, of the share of settings in which the claim holds.
    """
    out = [(opt, max(v.values()) - min(v.values()))
           for opt, v in by_option(c, study).items() if len(v) > 1]
    return sorted(out, key=lambda t: -t[1])[:top]


def evaluate(c, *, folder=None) -> dict:
    """The scorecard row of one claim: ``id, chapter, section, text, verdict,
    share_of_settings, evidence, test, notebook`` and ``sensitive_to`` (study claims)."""
    row = {"id": c.id, "chapter": c.chapter, "section": c.section, "text": c.text,
           "test": c.test, "notebook": c.notebook, "sensitive_to": []}
    if isinstance(c, Claim):
        v = c.check()
    elif not studies.exists(c.study, folder):
        v = Verdict("undecided", None, f"no stored study {c.study!r}: run `python -m "
                                       f"fdes_theory claims --chapter {c.chapter} --recompute`")
    else:
        study = _load(c.study, folder)
        v = _study_verdict(c, study)
        row["sensitive_to"] = [o for o, spread in sensitivity(c, study) if spread > 0]
        row["test"] = c.test or f"study {c.study}"
    row.update(verdict=v.verdict, share_of_settings=v.share_of_settings, evidence=v.evidence)
    return row


def _load(name, folder):
    return studies.load(name, folder)


def scorecard(chapter: int | None = None, *, folder=None) -> list[dict]:
    """Every registered claim (of one chapter) judged: :func:`evaluate`'s rows."""
    return [evaluate(c, folder=folder) for c in CLAIMS
            if chapter is None or c.chapter == chapter]
