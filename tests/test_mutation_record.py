"""The mutation-testing record (``make mutants``): its bookkeeping, without running mutmut.

tests/mutation/score.py turns mutmut's results into a score that leaves out exactly the
equivalent mutants of tests/mutation/equivalent.toml; the book shows the stored
tests/mutation/score.json. Here: the list is well formed, the stored record adds up, and
the score's arithmetic and matching are what score.py's docstring says.
"""

import importlib.util
import json
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent / "mutation"
spec = importlib.util.spec_from_file_location("mutation_score", HERE / "score.py")
score = importlib.util.module_from_spec(spec)
spec.loader.exec_module(score)


def test_every_equivalent_mutant_has_a_reason_and_a_configured_function():
    targets = score.load_targets()
    modules = {score.module_of(f): fs for f, fs in targets.items()}
    entries = score.load_equivalents()
    assert entries
    for e in entries:
        assert len(e["reason"].split()) >= 5
        assert e["was"].strip() and e["now"].strip() and e["was"] != e["now"]
        mod, _, func = e["function"].rpartition(".")
        if mod not in modules:  # a method: module.Class.method
            mod, _, cls = mod.rpartition(".")
            func = f"{cls}.{func}"
        assert mod in modules
        assert modules[mod] is None or func in modules[mod]


def test_names_and_changes_are_read_as_mutmut_writes_them():
    assert score.function_of("fdes_theory.algebra.x_unobservable__mutmut_12") == \
        "fdes_theory.algebra.unobservable"
    assert score.function_of("fdes_theory.membership.xǁPiecewiseLinearǁ__call____mutmut_3") \
        == "fdes_theory.membership.PiecewiseLinear.__call__"
    diff = ("--- a.py\n+++ a.py\n@@ -1,3 +1,3 @@\n def f(a):\n-    n = a.shape[-1]\n"
            "+    n = a.shape[-2]\n     return n")
    assert score.change_of(diff) == ("n = a.shape[-1]", "n = a.shape[-2]")
    pats = score.patterns({"fdes_theory/algebra.py": None,
                           "fdes_theory/explain.py": ["_argmax", "Term.as_dict"]})
    assert pats == ["fdes_theory.algebra.*", "fdes_theory.explain.x__argmax__mutmut_*",
                    "fdes_theory.explain.xǁTermǁas_dict__mutmut_*"]


def test_the_score_leaves_out_exactly_the_listed_equivalents():
    m = lambda k, status, was="x", now="y": {  # noqa: E731
        "name": f"fdes_theory.algebra.x_f__mutmut_{k}", "function": "fdes_theory.algebra.f",
        "file": "fdes_theory/algebra.py", "status": status, "was": was, "now": now}
    mutants = [m(1, "killed"), m(2, "timeout"), m(3, "survived", "a", "b"),
               m(4, "survived", "c", "d"), m(5, "not checked", "e", "f")]
    listed = [{"function": "fdes_theory.algebra.f", "was": "a", "now": "b", "reason": "r"},
              {"function": "fdes_theory.algebra.f", "was": "e", "now": "f", "reason": "r"},
              {"function": "fdes_theory.algebra.f", "was": "gone", "now": "g", "reason": "r"}]
    r = score.score(mutants, listed)
    assert (r["mutants"], r["detected"], r["equivalent"], r["survived"]) == (5, 2, 2, 1)
    assert r["score"] == round(2 / 3, 4)
    assert [s["was"] for s in r["survivors"]] == ["c"]
    assert [e["was"] for e in r["stale_equivalents"]] == ["gone"]


def test_the_stored_record_adds_up():
    path = HERE / "score.json"
    if not path.exists():
        pytest.skip("no stored result (make mutants writes tests/mutation/score.json)")
    r = json.loads(path.read_text("utf-8"))
    assert r["tool"] == "mutmut" and r["date"] and r["tool_version"]
    assert r.get("commit") is None or int(r["commit"], 16) >= 0 and len(r["commit"]) == 40
    assert r["mutants"] == sum(r["by_status"].values())
    assert r["detected"] == sum(r["by_status"].get(s, 0) for s in score.DETECTED)
    assert r["mutants"] - r["detected"] == r["equivalent"] + r["survived"]
    assert r["score"] == round(r["detected"] / (r["mutants"] - r["equivalent"]), 4)
    assert len(r["survivors"]) == r["survived"] and len(r["equivalents"]) == r["equivalent"]
    assert sum(f["mutants"] for f in r["files"].values()) == r["mutants"]
    assert all(e["reason"] for e in r["equivalents"])


def test_fresh_mutants_drop_the_verdicts_an_interrupted_rerun_kept(tmp_path, monkeypatch):
    # build/mutants-kept.json holds the verdicts of the mutants as they were; a later
    # --rerun-survivors or --resume would put them back into the new mutants' results.
    kept = tmp_path / "mutants-kept.json"
    kept.write_text('{"rerun": [], "kept": {}}')
    monkeypatch.setattr(score, "_KEPT", kept)
    monkeypatch.setattr(score, "_mutants_dir", lambda: tmp_path / "mutants")
    monkeypatch.setattr(score.subprocess, "run",
                        lambda *a, **k: score.subprocess.CompletedProcess(a, 0, "", ""))
    score.generate()
    assert not kept.exists()
