"""The classroom exercises: every reference solution passes its checks, every untouched
student notebook runs and fails them, and the student edition holds no solution.

Notebooks run in this process (fdes_theory.classroom.execute_in_process), which is much
faster than a kernel per notebook; one test goes through the command and nbclient as
`make check` does.
"""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdes_theory.classroom import (
    execute_in_process,
    exercise_names,
    report,
    run_checks,
    student_edition,
)

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "exercises"
NAMES = exercise_names(EX)


def test_there_are_enough_exercises_across_chapters_4_to_7():
    assert len(NAMES) >= 12
    chapters = set()
    for n in NAMES:
        title = next(ln for ln in (EX / f"{n}.md").read_text().splitlines() if ln.startswith("# "))
        chapters |= set(re.findall(r"\d", re.search(r"\(Chapters? ([^)]*)\)", title).group(1)))
        assert (EX / "solutions" / f"{n}.md").is_file(), n
    assert {"4", "5", "6", "7"} <= chapters


@pytest.mark.parametrize("name", NAMES)
def test_solution_passes_and_student_notebook_fails(name):
    ns, errors = execute_in_process(EX / "solutions" / f"{name}.md")
    results = run_checks(name, ns, root=EX)
    assert not errors and results and all(r.passed for r in results), \
        report(name, results, errors)
    ns, errors = execute_in_process(EX / f"{name}.md")
    results = run_checks(name, ns, root=EX)
    assert not errors, errors                   # the untouched notebook runs ...
    assert not any(r.passed for r in results), report(name, results)  # ... and answers nothing
    assert all(r.message for r in results)


def test_feedback_names_expected_value_got_value_and_hint():
    ns, _ = execute_in_process(EX / "solutions" / "ex01_next_state.md")
    ns["next_state"] = ns["next_state"] * 0.5
    (r,) = [r for r in run_checks("ex01_next_state", ns, root=EX) if r.name == "next_state"]
    assert not r.passed
    assert "expected next_state = [0.48, 0.32, 0.72]" in r.message
    assert "got [0.24, 0.16, 0.36]" in r.message and "Hint:" in r.message


def test_student_edition_has_no_solutions_and_never_overwrites(tmp_path):
    out = tmp_path / "student"
    done = student_edition(root=EX, out=out)
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.md" for n in NAMES)
    assert all(what == "written" for _, what in done)
    solutions = {p.read_text() for p in (EX / "solutions").glob("*.md")}
    for p in out.iterdir():
        assert p.read_text() not in solutions
        assert "Reference solution" not in p.read_text()
    edited = out / f"{NAMES[0]}.md"
    edited.write_text(edited.read_text() + "\nmy work\n")
    done = dict(student_edition(root=EX, out=out))
    assert edited.read_text().endswith("my work\n")            # kept
    assert "kept" in done[str(edited)]
    assert (out / f"{NAMES[0]}.new.md").read_text() == (EX / f"{NAMES[0]}.md").read_text()
    assert done[str(out / f"{NAMES[1]}.md")] == "unchanged"


def _command(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "fdes_theory.classroom", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def test_check_command_runs_the_notebook_in_a_kernel():
    r = _command("check", "ex01_next_state", "--notebook", "exercises/solutions/ex01_next_state.md")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "4/4 checks pass: all checks pass." in r.stdout
    r = _command("check", "ex01_next_state", "--notebook", "exercises/ex01_next_state.md")
    assert r.returncode == 1
    assert "not answered yet" in r.stdout and "0/4 checks pass" in r.stdout


@pytest.mark.parametrize("args, message", [
    (("check", "no_such_exercise"), "no exercise 'no_such_exercise'"),
    (("check", "ex01_next_state", "--notebook", "missing.md"), "--notebook: no file missing.md"),
    (("bogus",), "invalid choice"),
])
def test_check_command_bad_input(args, message):
    r = _command(*args)
    assert r.returncode == 2
    assert message in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_cell_that_raises_is_reported_and_the_other_answers_still_checked(tmp_path):
    text = (EX / "solutions" / "ex05_arbiter.md").read_text()
    broken = text.replace("winner = 3\n", "winner = 3\nraise RuntimeError('oops')\n", 1)
    assert broken != text
    path = tmp_path / "ex05_arbiter.md"
    path.write_text(broken)
    ns, errors = execute_in_process(path)
    assert errors == ["code cell 2 raised RuntimeError: oops"]
    results = {r.name: r for r in run_checks("ex05_arbiter", ns, root=EX)}
    assert results["winner"].passed and not results["cooperative"].passed
    assert results["beta"].passed          # later cells ran
    text = report("ex05_arbiter", list(results.values()), errors)
    assert "ERROR  code cell 2 raised RuntimeError: oops" in text and "not yet" in text


def test_answers_of_the_wrong_type_get_feedback_not_a_crash():
    ns, _ = execute_in_process(EX / "solutions" / "ex05_arbiter.md")
    ns["cooperative"] = np.array([2, 3])       # == on arrays is ambiguous
    ns["beta"] = "0.2, 0.75, 0.72"
    results = {r.name: r for r in run_checks("ex05_arbiter", ns, root=EX)}
    assert not results["cooperative"].passed and "expected cooperative = {2, 3}" in \
        results["cooperative"].message
    assert not results["beta"].passed and "not numbers" in results["beta"].message
