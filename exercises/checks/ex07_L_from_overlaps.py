"""Checks for exercise 7: L from membership overlaps (§4.5.3, eq. 4.18–4.19; §5.3)."""

import numpy as np

from fdes_theory.classroom import expect_close, expect_equal
from fdes_theory.membership import inconsistency_from_memberships, overlap, triangle
from fdes_theory.structure import inconsistency_matrix

MFS = (triangle(0, 0, 800), triangle(400, 1000, 1600), triangle(1200, 2000, 2000))


def checks(ns):
    lam = [overlap(MFS[0], MFS[1]), overlap(MFS[1], MFS[2])]
    lam5 = 1 - 0.4 / 0.5                                   # eq. 4.18 with l_12 = 0.4
    l13 = inconsistency_matrix([lam5, lam5])[0, 2]         # eq. 4.19
    return [
        expect_close(ns, "lam", lam, tol=1e-6,
                     hint="near falls as 1 - z/800, medium rises as (z - 400)/600: "
                          "solve for the crossing, then evaluate either line there."),
        expect_close(ns, "L", inconsistency_from_memberships(MFS), tol=1e-6,
                     hint="states 1 and 3 are two steps apart: |n - m|/(N - 1) = 1 and "
                          "λ13 = λ12·λ23."),
        expect_close(ns, "lam_ch5", lam5, tol=1e-9, hint="0.5·(1 - λ) = 0.4."),
        expect_close(ns, "l13_ch5", l13, tol=1e-9, hint="1·(1 - λ·λ)."),
        expect_equal(ns, "consistent", bool(np.isclose(l13, 0.8)),
                     hint="compare your l13_ch5 with the printed 0.8 (the book's errata "
                          "page discusses it)."),
    ]
