"""Checks for exercise 9: DES against FDES under sonar noise (Ch. 5, Remark 1, §5.5 Δv)."""

import dataclasses
import math

from fdes_theory.apps.nav_episode import run
from fdes_theory.classroom import expect, expect_close, expect_equal, expect_instance
from fdes_theory.sim.robot import RobotSpec

KEYS = [(c, lv) for c in ("des", "fdes") for lv in ("quiet", "noisy")]
NOISY = dataclasses.replace(RobotSpec(), range_sd_mm=100.0, spurious_prob=0.05)


def checks(ns):
    wrong = expect_instance(ns, "results", dict, "a dict")
    if wrong:
        return [wrong]
    res = ns["results"]
    missing = [k for k in KEYS if k not in res]
    out = [expect("keys", not missing, passed="results has the four (coordinator, level) keys.",
                  failed=f"results lacks the keys {missing}.",
                  hint="keys are tuples such as ('des', 'quiet').")]
    if missing:
        return out
    # Determinism: the same seed gives the same Δv to the last digit, so one entry is recomputed.
    want = run(5, 1, "des", 0, time_limit_s=15.0, robot=NOISY).metrics["dv_deg_s2"]
    out.append(expect_close({"results[('des', 'noisy')]": res[("des", "noisy")]},
                            "results[('des', 'noisy')]", want, tol=1e-9,
                            hint="use SEED, T and NOISE['noisy'] from the first cell, Case I."))
    v = {k: float(res[k]) for k in KEYS}
    out.append(expect_equal(ns, "smoother", min(("des", "fdes"), key=lambda c: v[(c, "noisy")]),
                            hint="lower Δv is smoother; compare the two 'noisy' entries."))
    for c in ("des", "fdes"):
        f = v[(c, "noisy")] / v[(c, "quiet")] if v[(c, "quiet")] else math.inf
        out.append(expect_close(ns, f"factor_{c}", f, tol=1e-6 * max(1.0, abs(f)),
                                hint="noisy Δv divided by quiet Δv, from your table."))
    return out
