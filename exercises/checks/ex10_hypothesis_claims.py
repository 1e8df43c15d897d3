"""Checks for exercise 10: proving or refuting claims with hypothesis (§4.3.1, eq. 4.2–4.5)."""

import numpy as np

from fdes_theory.automaton import next_state
from fdes_theory.classroom import expect, expect_equal
from fdes_theory.structure import event_matrices, reach_structure


# Broken versions of next_state: a test of the claim must catch them. Each breaks the claim
# on almost every input, so hypothesis finds a violation at once (the check stays reliable).
def _inflated(state, events, degrees=None):   # breaks claim A: raises every component
    return np.minimum(1.0, next_state(state, events, degrees) + 0.5)


def _shifted(state, events, degrees=None):    # breaks claim C: an offset is not homogeneous
    return np.minimum(1.0, next_state(state, events, degrees) + 0.05)


def _runs(fn):
    try:
        fn()
        return None
    except Exception as exc:  # noqa: BLE001 - the student's test failing is the point
        return f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"


def _test_checks(ns, name, broken, claim):
    fn = ns.get(name, ...)
    if fn is ... or not callable(fn) or not hasattr(fn, "hypothesis"):
        return [expect(name, False, passed="", failed=f"`{name}` must be a function decorated "
                       "with @given" + (" (it is not answered yet)." if fn is ... else "."))]
    err = _runs(fn)
    out = [expect(name, err is None, passed=f"{name} passes with the real next_state.",
                  failed=f"{name} fails with the real next_state: {err}",
                  hint=f"claim {claim} holds in exact arithmetic; allow for rounding (1e-12, "
                       "np.allclose) and, for C, exclude float underflow with assume().")]
    saved = ns.get("next_state")
    ns["next_state"] = broken
    try:
        err = _runs(fn)
    finally:
        ns["next_state"] = saved
    out.append(expect(f"{name} (broken next_state)", err is not None,
                      passed=f"{name} catches a broken next_state: good, it tests something.",
                      failed=f"{name} still passes when next_state is broken: it does not "
                             f"test claim {claim}.",
                      hint="call next_state (the notebook's name) inside the test and assert "
                           "the claim on its result."))
    return out


def checks(ns):
    out = _test_checks(ns, "test_claim_a", _inflated, "A")
    ce = ns.get("counterexample", ...)
    if ce is ...:
        out.append(expect("counterexample", False, passed="",
                          failed="`counterexample` is not answered yet (it is still `...`)."))
    else:
        try:
            s, p = (np.asarray(x, dtype=float) for x in ce)
            ok_in = (s.shape == (3,) and p.shape == (3,) and ((0 <= s) & (s <= 1)).all()
                     and s.max() > 0 and ((0 < p) & (p <= 1)).all())
            nxt = next_state(s, event_matrices(reach_structure(3), p)) if ok_in else None
        except (TypeError, ValueError) as exc:
            ok_in, nxt = False, f"{exc}"
        if not ok_in:
            out.append(expect("counterexample", False, passed="",
                              failed=f"counterexample must be (a state in [0, 1]^3, not all "
                                     f"zero; three possibilities in (0, 1]); got {ce!r}."))
        else:
            out.append(expect("counterexample", nxt.min() == 0,
                              passed=f"refuted: next state {nxt.round(4).tolist()} has a zero.",
                              failed=f"your pair gives the next state {nxt.round(4).tolist()}, "
                                     "with no zero component.",
                              hint="in Fig. 5.3 a state moves one step at most: which "
                                   "states can reach state 3 in one transition?"))
    out.append(expect_equal(ns, "claim_c", True,
                            hint="(c·s)∘α = c·(s∘α) for every c ≥ 0."))
    out += _test_checks(ns, "test_claim_c", _shifted, "C")
    return out
