"""The reproduction ledger: the register of choices against the code, and the claims register.

An unregistered value is a failing test here, not a silent choice: every field of every
parameter set and every numeric module-level constant of the applications and the
simulator must be in :mod:`fdes_theory.choices` with the value the code uses.
"""

import dataclasses
import importlib
import inspect
import json
import numbers
import pkgutil

import pytest

import fdes_theory.apps
import fdes_theory.sim
from fdes_theory import choices as ch
from fdes_theory import claims as cl
from fdes_theory import studies

_MODULES = [importlib.import_module(f"{pkg.__name__}.{m.name}")
            for pkg in (fdes_theory.apps, fdes_theory.sim)
            for m in pkgutil.iter_modules(pkg.__path__)]
_MODULES += [importlib.import_module(n) for n in ("fdes_theory.art2", "fdes_theory.vision")]
_SETS = {s: getattr(importlib.import_module(s.partition(":")[0]), s.partition(":")[2])
         for s in ch.PARAMETER_SETS}
_ENTRIES = [*ch.CHOICES.values(), *ch.PRINTED.values()]


def _numeric(v) -> bool:
    """A value a result can depend on: a number, or a container holding one."""
    if isinstance(v, bool):
        return False
    if isinstance(v, numbers.Number):
        return True
    if isinstance(v, tuple | list | frozenset):
        return any(_numeric(x) for x in v)
    if isinstance(v, dict):
        return any(_numeric(x) for x in v.values())
    return dataclasses.is_dataclass(v) and not isinstance(v, type)


def _constants():
    for mod in _MODULES:
        for name, v in vars(mod).items():
            bare = name.lstrip("_")
            if not bare or not bare.isupper() or inspect.ismodule(v) or callable(v):
                continue
            if isinstance(v, tuple(_SETS.values())):     # CH5 = NavParams() and the like
                continue
            if _numeric(v):
                yield f"{mod.__name__}:{name}"


@pytest.mark.parametrize("entry", _ENTRIES, ids=lambda e: getattr(e, "name", e.where))
def test_every_entry_names_code_that_exists_with_the_registered_value(entry):
    kind, v = ch.resolve(entry.where)
    if kind == "callable":           # a convention implemented by a function: no value
        assert isinstance(entry.value, str), "a convention's value is its description"
        return
    assert ch.data(v) == ch.data(entry.value), f"{entry.where}: code has {ch.data(v)}"


@pytest.mark.parametrize("parameter_set", ch.PARAMETER_SETS)
def test_every_field_of_every_parameter_set_is_registered(parameter_set):
    rows = ch.parameters(parameter_set)
    missing = [r["field"] for r in rows if r["source"] == "unregistered"]
    assert not missing, f"{parameter_set}: register {missing} in fdes_theory.choices"
    for r in rows:
        if r["source"] == "part":    # a nested parameter set is registered on its own
            assert r["where"] in ch.PARAMETER_SETS


def test_every_parameter_set_of_the_applications_is_listed():
    found = {f"{mod.__name__}:{name}" for mod in _MODULES for name, v in vars(mod).items()
             if inspect.isclass(v) and dataclasses.is_dataclass(v)
             and v.__module__ == mod.__name__ and name.endswith(("Params", "Spec"))}
    assert found <= set(ch.PARAMETER_SETS), f"add {found - set(ch.PARAMETER_SETS)}"


def test_every_numeric_constant_is_registered_or_explained():
    known = {e.where for e in _ENTRIES} | set(ch.NOT_CHOICES)
    missing = sorted(set(_constants()) - known)
    assert not missing, f"register these in fdes_theory.choices (or NOT_CHOICES): {missing}"


def test_not_choices_are_real_and_explained():
    for where, why in ch.NOT_CHOICES.items():
        ch.resolve(where)
        assert len(why) > 5


def test_the_register_is_json_and_complete():
    rows = ch.table()
    json.dumps(rows)
    assert len(rows) == len(ch.CHOICES)
    for r in rows:
        assert r["thesis"] and r["why"] and r["used_by"], r["name"]
    assert {r["name"] for r in ch.table(6)} < {r["name"] for r in rows}


@pytest.mark.parametrize("bad, match", [
    (dict(kind="whim"), "kind: expected one of"),
    (dict(used_by=(9,)), "used_by: expected chapters"),
])
def test_a_malformed_choice_is_refused(bad, match):
    args = dict(name="x", value=1, alternatives=(), thesis="t", why="w", used_by=(5,),
                kind="map", where="m:x")
    with pytest.raises(ValueError, match=match):
        ch.Choice(**{**args, **bad})


def test_unknown_names_are_refused():
    with pytest.raises(ValueError, match="name: no choice 'nope'"):
        ch.value("nope")
    with pytest.raises(ValueError, match="where: .* does not exist"):
        ch.resolve("fdes_theory.apps.navigation:NavParams.nope")
    with pytest.raises(ValueError, match="id: no claim"):
        cl.claim("nope")


# --- the claims register --------------------------------------------------------------------

def test_claims_are_unique_and_well_formed():
    ids = [c.id for c in cl.CLAIMS]
    assert len(ids) == len(set(ids))
    for c in cl.CLAIMS:
        assert c.chapter in (3, 4, 5, 6, 7) and c.section and c.text and c.notebook
        if isinstance(c, cl.StudyClaim):
            assert c.study in studies.RUNNERS, c.id


def test_every_study_claim_has_a_stored_study():
    # every verdict rests on a computation or a stored study, never on nothing
    for name in {c.study for c in cl.CLAIMS if isinstance(c, cl.StudyClaim)}:
        assert studies.exists(name), f"store the study {name!r}: claims --recompute"


@pytest.mark.parametrize("c", [c for c in cl.CLAIMS if isinstance(c, cl.Claim)],
                         ids=lambda c: c.id)
def test_computed_claims_give_a_verdict(c):
    row = cl.evaluate(c)
    assert row["verdict"] in cl.VERDICTS and row["evidence"]


def test_worked_example_verdicts_match_the_errata():
    # the errata page lists exactly these disagreements between print and equations (§4.3–4.4)
    fails = {r["id"] for r in cl.scorecard(4) if r["verdict"] == "fails"}
    assert fails == {"ch4.example2-states", "ch4.example2-observability", "ch4.example4-next",
                     "ch4.example5-executed", "ch4.example5-action", "ch4.theorem2"}


def test_study_verdicts_and_shares(tmp_path):
    # a study with two settings: the verdict reads the default, the share counts both
    rows_ok = [{"method": m, "seed": s, "anchoring_success": m == "fdes" or s == 0,
                "goal_reached": True, "collisions": 0} for m in ("fdes", "sequencing")
               for s in range(4)]
    rows_bad = [dict(r, anchoring_success=False) for r in rows_ok]
    studies.save("ch6", design="test", folder=tmp_path,
                 settings=[{"options": {"carry": "a"}, "default": True},
                           {"options": {"carry": "b"}, "default": False}],
                 results=[{"rows": rows_ok}, {"rows": rows_bad}])
    row = cl.evaluate(cl.claim("ch6.fdes-anchors-more"), folder=tmp_path)
    assert row["verdict"] == "holds" and row["share_of_settings"] == 0.5
    assert row["sensitive_to"] == ["carry"]     # it holds with carry "a", not with "b"
    row = cl.evaluate(cl.claim("ch6.fdes-fewer-collisions"), folder=tmp_path)
    assert row["verdict"] == "fails"            # 0 and 0 trials with a collision: not fewer


def test_a_missing_study_is_undecided(tmp_path):
    row = cl.evaluate(cl.claim("ch5.fdes-reaches-every-case"), folder=tmp_path)
    assert row["verdict"] == "undecided" and "--recompute" in row["evidence"]


def test_studies_refuse_malformed_input(tmp_path):
    with pytest.raises(ValueError, match="exactly one default"):
        studies.save("x", design="d", settings=[{"options": {}}], results=[{}], folder=tmp_path)
    with pytest.raises(ValueError, match="one result per setting"):
        studies.save("x", design="d", settings=[], results=[{}], folder=tmp_path)
    with pytest.raises(ValueError, match="no stored study"):
        studies.load("absent", folder=tmp_path)
    with pytest.raises(ValueError, match="name: expected a study name"):
        studies.load("a/b")
