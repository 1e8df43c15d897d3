"""Checks for exercise 11: operation counts (§4.4.1–4.4.2, Examples 6 and 7: 810 vs 405)."""

from fdes_theory.behavior import DecisionTree, Modulator, operation_count
from fdes_theory.classroom import expect, expect_equal
from fdes_theory.textbook import PRINTED


def checks(ns):
    flat_printed, tree_printed = PRINTED["ex7.operations"]    # 810, 405 (Example 7)
    out = []
    flat = ns.get("flat", ...)
    if isinstance(flat, Modulator):
        n = operation_count(flat)
        out.append(expect("flat", len(flat.behaviors) == 6 and n == flat_printed,
                          passed=f"flat: 6 behaviours, {n} operations per cycle (Example 7).",
                          failed=f"flat should hold 6 behaviours with 3 sensors each "
                                 f"({flat_printed} operations); yours has "
                                 f"{len(flat.behaviors)} behaviours and {n} operations."))
    else:
        out.append(expect("flat", False, passed="", failed="`flat` must be a Modulator."))
    out.append(expect_equal(ns, "flat_ops", flat_printed, hint="(2M + J)·N³ with M = 6, J = 18."))
    tree = ns.get("tree", ...)
    if isinstance(tree, DecisionTree):
        try:
            first, second = tree.active(set()), tree.active({"object-anchored"})
            done = tree.active({"object-anchored", "at-goal"})
            ok = (first is not None and second is not None and done is None
                  and first[0][-1] == "anchoring" and second[0][-1] == "navigate-to-goal"
                  and all(isinstance(x[1], Modulator) and operation_count(x[1]) == tree_printed
                          for x in (first, second)))
        except Exception as exc:  # noqa: BLE001
            ok, first, second = False, f"{exc}", None
        out.append(expect("tree", ok,
                          passed="tree runs anchoring, then navigate-to-goal, then nothing; "
                                 f"each modulator costs {tree_printed} operations.",
                          failed=f"tree.active(set()) gave {first!r:.80}; expected anchoring "
                                 "first, navigate-to-goal after 'object-anchored', None after "
                                 "'at-goal', each a modulator of 3 behaviours.",
                          hint="DecisionTree(name, labels, children, done events)."))
    else:
        out.append(expect("tree", False, passed="", failed="`tree` must be a DecisionTree."))
    out.append(expect_equal(ns, "tree_ops", tree_printed,
                            hint="only one modulator runs per decision cycle."))
    out.append(expect_equal(ns, "flat_ops_n5", (2 * 6 + 18) * 5 ** 3, hint="N³ = 125."))
    out.append(expect_equal(ns, "tree_ops_n5", (2 * 3 + 9) * 5 ** 3))
    return out
