"""Checks for exercise 12: L_i1 and the W of Fig. 7.5 (§7.4.2, eq. 4.18–4.19, §4.5.4)."""

import numpy as np

from fdes_theory.classroom import expect, expect_close
from fdes_theory.structure import inconsistency_matrix

# §7.4.2 as printed: L_i1 and the W matrices of F_i1 (= F_i2), F_i3, F_i4, F_i5 (= F_i6, F_i).
L_I1 = [[0, 0.125, 0.375, 0.65625, 0.9375], [0.125, 0, 0.125, 0.375, 0.65625],
        [0.375, 0.125, 0, 0.125, 0.375], [0.65625, 0.375, 0.125, 0, 0.125],
        [0.9375, 0.65625, 0.375, 0.125, 0]]
LOW = [[1, 0, 0, 0, 0], [1, 1, 0, 0, 0], [1, 1, 1, 0, 0]]
W_PRINTED = {
    "F_i1": [[0, 0, 0, 0, 0], [0, 0, 0, 0, 0], *LOW],
    "F_i3": [[0, 0, 0, 0, 1], [0, 0, 0, 0, 0], *LOW],
    "F_i4": [[0, 0, 0, 1, 1], [0, 0, 0, 0, 1], *LOW],
    "F_i5": [[0, 0, 1, 1, 1], [0, 0, 0, 1, 1], [1, 0, 0, 0, 1], *LOW[1:]],
}


def checks(ns):
    out = [expect_close(ns, "lam", 0.5, tol=1e-9,
                        hint="neighbours: l = (1/4)·(1 - λ) = 0.125."),
           expect_close(ns, "L_i1", L_I1, tol=1e-12,
                        hint="inconsistency_matrix takes the N - 1 adjacent overlaps.")]
    # the printed L_i1 is exactly eq. 4.18–4.19 with λ = 0.5 (asserted, not assumed)
    assert np.allclose(inconsistency_matrix([0.5] * 4), L_I1, atol=1e-12)
    w = ns.get("W", ...)
    if not isinstance(w, dict) or set(w) != set(W_PRINTED):
        out.append(expect("W", False, passed="",
                          failed=f"`W` must be a dict with the keys {sorted(W_PRINTED)}; "
                                 f"got {w if w is ... else type(w).__name__}."))
        return out
    for name, printed in W_PRINTED.items():
        out.append(expect_close({f"W['{name}']": w[name]}, f"W['{name}']", printed,
                                hint=f"{name} may jump up as far as Fig. 7.5 allows, and down "
                                     "one state at a time."))
    return out
