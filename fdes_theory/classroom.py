"""Classroom exercises: run a student's notebook, check its answers, build the student edition.

An exercise ``NAME`` is three files under ``exercises/``:

- ``NAME.md``: the student notebook (jupytext MyST markdown). Every answer is a
  variable set to ``...`` (Ellipsis) until the student replaces it;
- ``solutions/NAME.md``: the reference solution, the same notebook answered;
- ``checks/NAME.py``: a function ``checks(ns)`` that takes the notebook's
  namespace (a dict of its variables) and returns a list of :class:`Result`,
  built with :func:`expect_close`, :func:`expect_equal` and :func:`expect`
  (:func:`expect_instance` first, where an answer must be an object of some type).

The commands (``make check EX=NAME`` and ``make exercises`` call them)::

    python -m fdes_theory.classroom check NAME [--notebook PATH]
    python -m fdes_theory.classroom student-edition [--out build/student]
    python -m fdes_theory.classroom list

``check`` executes the notebook in a fresh kernel with nbclient, runs the
checks inside that kernel and prints one line per check: what was expected,
what the notebook gave, and a hint. Its exit status is 0 when every check
passes, 1 when one fails, 2 on bad input. ``student-edition`` copies the
student notebooks (never the solutions) and never overwrites a notebook a
student has edited: it writes the new version alongside as ``NAME.new.md`` and
says so.

Examples
--------
>>> ns = {"x": [0.5, 0.25], "y": ...}
>>> expect_close(ns, "x", [0.5, 0.25]).passed
True
>>> r = expect_close(ns, "y", [1.0])
>>> r.passed, r.message
(False, '`y` is not answered yet (it is still `...`).')
>>> print(expect_close({"x": [0.5, 0.2]}, "x", [0.5, 0.25], tol=1e-3, hint="eq. 4.5").message)
expected x = [0.5, 0.25] (to within 0.001), got [0.5, 0.2]. Hint: eq. 4.5
"""

from __future__ import annotations

import argparse
import filecmp
import importlib.util
import json
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import FDESValueError

__all__ = ["Result", "execute_in_process", "execute_notebook", "exercise_names", "expect",
           "expect_close", "expect_equal", "expect_instance", "report", "run_checks",
           "student_edition"]

_MARK = "<<FDES-CHECKS>>"


@dataclass(frozen=True)
class Result:
    """The outcome of one check: its name, whether it passed, and the feedback."""

    name: str
    passed: bool
    message: str


def _show(v) -> str:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        return repr(v)
    if a.ndim == 0:
        return f"{float(a):.6g}"
    return "[" + ", ".join(_show(x) for x in a) + "]"


def _missing(ns, name) -> Result | None:
    if name not in ns:
        return Result(name, False, f"`{name}` is not defined: did you run every cell "
                                   "and keep the variable's name?")
    if ns[name] is Ellipsis:
        return Result(name, False, f"`{name}` is not answered yet (it is still `...`).")
    return None


def _hint(hint) -> str:
    return f" Hint: {hint}" if hint else ""


def expect_close(ns, name, expected, *, tol=1e-9, hint="") -> Result:
    """Check that ``ns[name]`` equals the numbers ``expected`` to within ``tol``."""
    miss = _missing(ns, name)
    if miss:
        return miss
    got = ns[name]
    want = np.asarray(expected, dtype=float)
    try:
        a = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return Result(name, False, f"expected {name} = {_show(want)}, got {got!r}, which is "
                                   f"not numbers.{_hint(hint)}")
    if a.shape != want.shape:
        return Result(name, False, f"expected {name} with shape {want.shape}, got shape "
                                   f"{a.shape}: {_show(a)}.{_hint(hint)}")
    if not np.allclose(a, want, rtol=0, atol=tol):
        return Result(name, False, f"expected {name} = {_show(want)} (to within {tol:g}), got "
                                   f"{_show(a)}.{_hint(hint)}")
    return Result(name, True, f"{name} = {_show(a)}: correct.")


def expect_equal(ns, name, expected, *, hint="") -> Result:
    """Check that ``ns[name] == expected`` (strings, integers, sets, tuples)."""
    miss = _missing(ns, name)
    if miss:
        return miss
    got = ns[name]
    try:
        same = bool(got == expected)
    except (TypeError, ValueError):
        same = False
    if not same:
        return Result(name, False, f"expected {name} = {expected!r}, got {got!r}.{_hint(hint)}")
    return Result(name, True, f"{name} = {got!r}: correct.")


def expect(name, ok, *, passed, failed, hint="") -> Result:
    """A check of any condition: ``passed`` or ``failed`` (plus the hint) is the feedback."""
    return Result(name, bool(ok), passed if ok else failed + _hint(hint))


def expect_instance(ns, name, kind, what: str) -> Result | None:
    """A failing Result unless ``ns[name]`` is a ``kind`` (described to the student as
    ``what``); None when it is, so the checks can go on.

    >>> print(expect_instance({"g": ...}, "g", dict, "a dict").message)
    `g` must be a dict; it is not answered yet.
    >>> expect_instance({"g": {}}, "g", dict, "a dict") is None
    True
    """
    value = ns.get(name, ...)
    if isinstance(value, kind):
        return None
    got = "not answered yet" if value is ... else f"a {type(value).__name__}"
    return expect(name, False, passed="", failed=f"`{name}` must be {what}; it is {got}.")


def _root(root) -> Path:
    return Path.cwd() / "exercises" if root is None else Path(root)


def exercise_names(root=None) -> list[str]:
    """The exercises under ``root`` (default ``./exercises``): names with checks and a notebook."""
    r = _root(root)
    return sorted(p.stem for p in (r / "checks").glob("*.py")
                  if not p.name.startswith("_") and (r / f"{p.stem}.md").is_file())


def _load_checks(name, root):
    r = _root(root)
    path = r / "checks" / f"{name}.py"
    if not path.is_file():
        known = ", ".join(exercise_names(r)) or "none"
        raise FDESValueError(f"NAME: no exercise {name!r} under {r} (known: {known})")
    spec = importlib.util.spec_from_file_location(f"_fdes_checks_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_checks(name, ns, *, root=None) -> list[Result]:
    """Run exercise ``name``'s checks on the namespace ``ns`` (a dict of the notebook's names).

    A check that raises (say, on a value of an unexpected type) becomes a
    failed result naming the exception, so one bad answer does not hide the others.
    """
    module = _load_checks(name, root)
    try:
        return list(module.checks(ns))
    except Exception as exc:  # noqa: BLE001 - a student's value may break any check
        return [Result("checks", False, f"the checks could not run on your notebook: "
                                        f"{type(exc).__name__}: {exc}")]


def execute_in_process(path) -> tuple[dict, list[str]]:
    """Execute a notebook's code cells in this process; return its namespace and errors.

    Faster than a kernel (the tests use it); a cell that raises is reported and
    the following cells still run, as a student running all cells would see.
    The cells run in the notebook's folder, as in a kernel; figures are drawn
    with matplotlib's Agg backend (switched on for this process) and closed.
    """
    import contextlib

    import jupytext
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path).resolve()
    nb = jupytext.read(path)
    ns = {"__name__": "__main__"}
    errors = []
    with contextlib.chdir(path.parent):
        for k, cell in enumerate(c for c in nb.cells if c.cell_type == "code"):
            try:
                exec(compile(cell.source, f"<{path.name} cell {k + 1}>", "exec"), ns)
            except Exception as exc:  # noqa: BLE001
                errors.append(f"code cell {k + 1} raised {type(exc).__name__}: {exc}")
    plt.close("all")
    return ns, errors


def execute_notebook(path, name, *, root=None, timeout=600) -> tuple[list[Result], list[str]]:
    """Execute a notebook with nbclient in a fresh kernel and run the checks inside it."""
    import jupytext
    import nbformat
    from nbclient import NotebookClient

    path = Path(path).resolve()
    nb = jupytext.read(path)
    n_code = sum(c.cell_type == "code" for c in nb.cells)
    checks_root = str(_root(root).resolve())
    nb.cells.append(nbformat.v4.new_code_cell(
        "import json as _json\nfrom dataclasses import asdict as _asdict\n"
        "from fdes_theory.classroom import run_checks as _run_checks\n"
        f"print({_MARK!r} + _json.dumps([_asdict(r) for r in "
        f"_run_checks({name!r}, globals(), root={checks_root!r})]))"))
    NotebookClient(nb, timeout=timeout, kernel_name="python3", allow_errors=True,
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    errors = []
    code_cells = [c for c in nb.cells if c.cell_type == "code"]
    for k, cell in enumerate(code_cells[:n_code]):
        for o in cell.get("outputs", []):
            if o.get("output_type") == "error":
                errors.append(f"code cell {k + 1} raised {o['ename']}: {o['evalue']}")
    text = "".join(o.get("text", "") for o in code_cells[-1].get("outputs", [])
                   if o.get("output_type") == "stream")
    lines = [ln for ln in text.splitlines() if ln.startswith(_MARK)]
    if not lines:
        err = [f"{o['ename']}: {o['evalue']}" for o in code_cells[-1].get("outputs", [])
               if o.get("output_type") == "error"]
        return [Result("checks", False, "the checks did not run: " + "; ".join(err))], errors
    return [Result(**d) for d in json.loads(lines[-1][len(_MARK):])], errors


def report(name, results, errors=()) -> str:
    """The feedback a student reads: errors first, then one line per check, then a summary."""
    out = [f"Exercise {name}"]
    out += [f"  ERROR  {e}" for e in errors]
    out += [f"  {'ok  ' if r.passed else 'FAIL'}   {r.message}" for r in results]
    n_ok = sum(r.passed for r in results)
    verdict = "all checks pass" if n_ok == len(results) and results else "not yet"
    out.append(f"{n_ok}/{len(results)} checks pass: {verdict}.")
    return "\n".join(out)


def student_edition(*, root=None, out="build/student") -> list[tuple[str, str]]:
    """Copy the student notebooks (never the solutions) to ``out``.

    Returns ``(file, what happened)`` pairs. A notebook already in ``out`` that
    differs from the fresh copy (a student's work) is never overwritten: the
    fresh copy goes alongside as ``NAME.new.md``.
    """
    r, out = _root(root), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    done = []
    for name in exercise_names(r):
        src, dst = r / f"{name}.md", out / f"{name}.md"
        if not dst.exists():
            shutil.copyfile(src, dst)
            done.append((str(dst), "written"))
        elif filecmp.cmp(src, dst, shallow=False):
            done.append((str(dst), "unchanged"))
        else:
            new = out / f"{name}.new.md"
            shutil.copyfile(src, new)
            done.append((str(dst), f"kept (it differs from the exercise: edited?); the fresh "
                                   f"copy is {new}"))
    return done


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no usage dump
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def main(argv=None) -> int:
    p = _Parser(prog="python -m fdes_theory.classroom",
                description="exercises: check a notebook, build the student edition")
    p.add_argument("--root", default="exercises", help="the exercises folder (default exercises)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    c = sub.add_parser("check", help="execute a student's notebook and check its answers")
    c.add_argument("name", help="the exercise, e.g. ex01_next_state")
    c.add_argument("--notebook", help="default: build/student/NAME.md if it exists, "
                                      "else exercises/NAME.md")
    s = sub.add_parser("student-edition", help="copy the student notebooks, no solutions")
    s.add_argument("--out", default="build/student")
    sub.add_parser("list", help="the exercises and their titles")
    a = p.parse_args(argv)
    root = Path(a.root)
    try:
        if a.command == "list":
            for name in exercise_names(root):
                title = next((ln.lstrip("# ").strip() for ln in
                              (root / f"{name}.md").read_text().splitlines()
                              if ln.startswith("# ")), "")
                print(f"{name:32s} {title}")
            return 0
        if a.command == "student-edition":
            for f, what in student_edition(root=root, out=a.out):
                print(f"{f}: {what}")
            print(f"student edition in {a.out}/ (solutions are not copied)")
            return 0
        _load_checks(a.name, root)  # an unknown exercise is bad input
        if a.notebook:
            nb = Path(a.notebook)
        else:
            edition = Path("build/student") / f"{a.name}.md"
            nb = edition if edition.is_file() else root / f"{a.name}.md"
        if not nb.is_file():
            raise FDESValueError(f"--notebook: no file {nb}")
        print(f"checking {nb}")
        results, errors = execute_notebook(nb, a.name, root=root)
    except FDESValueError as exc:
        sys.stderr.write(f"{p.prog}: error: {exc}\n")
        return 2
    except Exception as exc:  # noqa: BLE001 - a kernel that cannot start, a broken file
        sys.stderr.write(f"{p.prog}: error: {type(exc).__name__}: {exc}\n")
        return 2
    print(report(a.name, results, errors))
    return 0 if results and all(r.passed for r in results) and not errors else 1


if __name__ == "__main__":
    raise SystemExit(main())
