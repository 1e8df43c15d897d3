"""``make mutants``: mutation testing of the core, its score and its survivors.

Runs mutmut on the modules that ``[tool.mutmut] only_mutate`` of pyproject.toml
lists (whole, or only the functions ``[tool.fdes_theory.mutation] functions``
names for a file), with the tests of ``pytest_add_cli_args_test_selection``
under the hypothesis profile ``mutation`` (derandomised: the same examples for
every mutant and every run). mutmut runs a mutant only against the tests that
called its function on the original code; ``[tool.fdes_theory.mutation] tests``
narrows that, module by module, to some test files (tests/conftest.py). Then it
reads mutmut's results, sets aside the mutants that ``equivalent.toml`` beside
this file lists with the reason each is equivalent, prints the score and every
other survivor with its diff, and keeps the result in ``score.json`` beside this
file (the book's formal-checks page reads it; it never runs mutmut itself).

The score is detected / (mutants − equivalent), where a mutant is detected when
a test fails on it (killed), it runs past mutmut's time limit (timeout, e.g.
a loop that no longer ends) or it crashes the test process (segfault). The exit
status is 1 when a survivor is not listed as equivalent, or a listed equivalent no
longer survives (the entry is stale).

Usage::

    python tests/mutation/score.py [--jobs N] [--report] [FILE ...]

``FILE`` restricts the run to some of the configured files (for work on one module;
score.json is then left alone unless ``--record``, and marked incomplete); ``--report``
re-reads the last run's results without running mutmut (with ``--record``, it also
rescores score.json against the equivalents listed now). ``--rerun-survivors`` runs only
the last run's survivors again (not the mutants it did not reach), against the tests as
they are now, and keeps every other mutant's result (mutmut itself would re-test every
function an edited test file covers): valid when tests were only added since that run,
since a test added cannot un-kill a mutant. The record says so (``rerun``). mutmut
resets the verdicts of every function an edited test file covers, in every file; the
rerun puts back those it did not run (and, if it was interrupted, the next
``--rerun-survivors`` does, from build/mutants-kept.json). A run without
``--rerun-survivors`` (or ``--resume``, which runs the mutants an interrupted run did not
reach, in the same way) starts from fresh mutants: it drops the verdicts of every file,
the ones not given too. A run skips the listed equivalents; ``--check-equivalents`` then
runs them, in the same way, and an entry whose mutant a test kills is reported stale (its
reason is wrong).
"""

from __future__ import annotations

import argparse
import datetime
import fnmatch
import json
import os
import platform
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
SEP = "ǁ"  # mutmut's separator between class and method in a mutant's name
# killed: a test failed; timeout: past mutmut's time limit; segfault: the test process
# crashed (e.g. the compiled kernel reading past a mutated layout's arrays), which fails any
# test run just as loudly
DETECTED = ("killed", "timeout", "segfault")


def load_targets(pyproject: Path = ROOT / "pyproject.toml") -> dict:
    """``{file: None (all of it) or [function names]}`` from pyproject.toml."""
    tool = tomllib.loads(pyproject.read_text("utf-8"))["tool"]
    parts = tool.get("fdes_theory", {}).get("mutation", {}).get("functions", {})
    files = tool["mutmut"]["only_mutate"]
    unknown = sorted(set(parts) - set(files))
    if unknown:
        raise SystemExit(f"[tool.fdes_theory.mutation] functions: {unknown} are not in "
                         "[tool.mutmut] only_mutate")
    return {f: parts.get(f) for f in files}


def module_of(path: str) -> str:
    return path.removesuffix(".py").replace("/", ".")


def patterns(targets: dict) -> list[str]:
    """mutmut's mutant-name patterns for the targets (``Class.method`` for a method)."""
    out = []
    for path, functions in targets.items():
        mod = module_of(path)
        if functions is None:
            out.append(f"{mod}.*")
            continue
        for f in functions:
            cls, _, name = f.rpartition(".")
            out.append(f"{mod}.x{SEP}{cls}{SEP}{name}__mutmut_*" if cls
                       else f"{mod}.x_{name}__mutmut_*")
    return out


def function_of(mutant: str) -> str:
    """``fdes_theory.algebra.x_compose__mutmut_3`` → ``fdes_theory.algebra.compose``."""
    head = mutant.rpartition("__mutmut_")[0]
    mod, _, mangled = head.rpartition(".")
    if mangled.startswith("x" + SEP):
        cls, _, name = mangled[2:].partition(SEP)
        return f"{mod}.{cls}.{name}"
    return f"{mod}.{mangled.removeprefix('x_')}"


def change_of(diff: str) -> tuple[str, str]:
    """The removed and the added lines of a mutant's diff, stripped, one per line."""
    lines = [ln for ln in diff.splitlines() if not ln.startswith(("---", "+++"))]
    was = "\n".join(ln[1:].strip() for ln in lines if ln.startswith("-"))
    now = "\n".join(ln[1:].strip() for ln in lines if ln.startswith("+"))
    return was, now


def load_equivalents(path: Path = HERE / "equivalent.toml") -> list[dict]:
    entries = tomllib.loads(path.read_text("utf-8")).get("mutant", [])
    for k, e in enumerate(entries):
        missing = {"function", "was", "now", "reason"} - set(e)
        if missing or not e["reason"].strip():
            raise SystemExit(f"{path.name}: entry {k} needs function, was, now and a reason")
    return entries


def _mutants_dir() -> Path:
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["tool"]["mutmut"]
    return ROOT / tool.get("mutants_dir", "mutants")


_GENERATE = """
import os
from mutmut.__main__ import create_mutants
from mutmut.configuration import config, get_mutants_dir
from mutmut.mutation.trampoline import set_mutant_under_test
from mutmut.utils.file_utils import copy_also_copy_files, copy_src_dir, setup_source_paths
set_mutant_under_test("mutant_generation")
config()
os.makedirs(get_mutants_dir(), exist_ok=True)
copy_src_dir(); copy_also_copy_files(); setup_source_paths(); create_mutants(2)
"""


_KEPT = ROOT / "build" / "mutants-kept.json"  # the verdicts a rerun keeps, while it runs


def _env() -> dict:
    one = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                            "NUMBA_NUM_THREADS")}  # one core per mutant: --jobs are the cores
    return {**os.environ, **one, "HYPOTHESIS_PROFILE": "mutation", "PYTHONHASHSEED": "0"}


def generate() -> None:
    """A fresh set of mutants (what ``mutmut run`` does first), without running any."""
    shutil.rmtree(_mutants_dir(), ignore_errors=True)
    _KEPT.unlink(missing_ok=True)  # an interrupted rerun's verdicts are of the old mutants
    proc = subprocess.run([sys.executable, "-c", _GENERATE], cwd=ROOT, env=_env(),
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"mutant generation failed:\n{proc.stdout[-2000:]}{proc.stderr[-3000:]}")


def run_mutmut(names: list[str], jobs: int, log: Path) -> float:
    """mutmut on the mutants ``names`` (names or patterns); returns the wall time in s."""
    log.parent.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    with log.open("w") as out:
        proc = subprocess.run([sys.executable, "-m", "mutmut", "run", "--max-children",
                               str(jobs), *names], cwd=ROOT, env=_env(), stdout=out,
                              stderr=subprocess.STDOUT)
    seconds = time.monotonic() - start
    if proc.returncode != 0:
        tail = log.read_text(errors="replace")[-3000:]
        raise SystemExit(f"mutmut run failed (exit {proc.returncode}); the end of {log}:\n{tail}")
    return seconds


def collect(targets: dict, pats: list[str], *, changes_of=None) -> list[dict]:
    """Every targeted mutant with its status (mutmut's words) and, unless it was detected,
    its change; ``changes_of`` (a set of functions) computes the change of every mutant of
    those functions whatever its status."""
    os.chdir(ROOT)  # mutmut reads its configuration and mutants from the project root
    from mutmut.mutation.diff_apply import get_diff_for_mutant
    from mutmut.stats import status_by_exit_code

    out = []
    for path in targets:
        meta = _mutants_dir() / (path + ".meta")
        if not meta.exists():
            continue
        codes = json.loads(meta.read_text("utf-8"))["exit_code_by_key"]
        for name, code in sorted(codes.items(), key=lambda kv: _natural(kv[0])):
            if not any(fnmatch.fnmatchcase(name, p) for p in pats):
                continue
            entry = {"name": name, "function": function_of(name), "file": path,
                     "status": status_by_exit_code[code]}
            if entry["status"] not in DETECTED or (changes_of and entry["function"] in
                                                    changes_of):
                entry["was"], entry["now"] = change_of(get_diff_for_mutant(name, path=path))
            out.append(entry)
    return out


def _exit_codes(targets: dict) -> dict:
    """``{file: mutmut's exit_code_by_key}`` as the last run left them."""
    out = {}
    for path in targets:
        meta = _mutants_dir() / (path + ".meta")
        if meta.exists():
            out[path] = json.loads(meta.read_text("utf-8"))["exit_code_by_key"]
    return out


def _restore_exit_codes(targets: dict, kept: dict, rerun: set) -> None:
    """Put back the results of the mutants that were not run again (mutmut resets those of
    functions whose tests changed)."""
    for path, codes in kept.items():
        meta = _mutants_dir() / (path + ".meta")
        data = json.loads(meta.read_text("utf-8"))
        for name, code in codes.items():
            if name not in rerun:
                data["exit_code_by_key"][name] = code
        meta.write_text(json.dumps(data, indent=4), "utf-8")


def _recover_kept() -> None:
    """After an interrupted ``--rerun-survivors`` (mutmut had reset the verdicts of every
    function an edited test covers): put back the kept verdicts of the mutants that are
    still unchecked and were not to be rerun."""
    if not _KEPT.exists():
        return
    saved = json.loads(_KEPT.read_text("utf-8"))
    rerun = set(saved["rerun"])
    for path, codes in saved["kept"].items():
        meta = _mutants_dir() / (path + ".meta")
        if not meta.exists():
            continue
        data = json.loads(meta.read_text("utf-8"))
        now = data["exit_code_by_key"]
        for name, code in codes.items():
            if name in now and now[name] is None and name not in rerun:
                now[name] = code
        meta.write_text(json.dumps(data, indent=4), "utf-8")
    _KEPT.unlink()
    print(f"recovered the kept verdicts of an interrupted rerun ({_KEPT.name})")


def _matches(m: dict, e: dict) -> bool:
    return (e["function"] == m["function"] and e["was"].strip() == m.get("was")
            and e["now"].strip() == m.get("now"))


def _listed(m: dict, equivalents: list[dict]) -> bool:
    return any(_matches(m, e) for e in equivalents)


def _natural(name):
    head, _, num = name.rpartition("__mutmut_")
    return head, int(num) if num.isdigit() else 0


def score(mutants: list[dict], equivalents: list[dict]) -> dict:
    """Counts, the score excluding the listed equivalents, survivors and stale entries."""
    used = [False] * len(equivalents)
    survivors, equivalent = [], []
    for m in mutants:
        if m["status"] in DETECTED:
            continue
        hit = next((k for k, e in enumerate(equivalents) if _matches(m, e)), None)
        if hit is None:
            survivors.append(m)
        else:
            used[hit] = True
            equivalent.append({**m, "reason": " ".join(equivalents[hit]["reason"].split())})
    counts = {s: sum(m["status"] == s for m in mutants)
              for s in sorted({m["status"] for m in mutants})}
    detected = sum(m["status"] in DETECTED for m in mutants)
    considered = len(mutants) - len(equivalent)
    files = {}
    for m in mutants:
        f = files.setdefault(m["file"], {"mutants": 0, "detected": 0, "equivalent": 0})
        f["mutants"] += 1
        f["detected"] += m["status"] in DETECTED
    for m in equivalent:
        files[m["file"]]["equivalent"] += 1
    return {
        "mutants": len(mutants), "detected": detected, "equivalent": len(equivalent),
        "survived": len(survivors), "by_status": counts,
        "score": round(detected / considered, 4) if considered else 1.0,
        "files": files,
        "survivors": [{k: m[k] for k in ("name", "function", "status", "was", "now")}
                      for m in survivors],
        "equivalents": [{k: m[k] for k in ("name", "function", "status", "was", "now",
                                           "reason")}
                        for m in equivalent],
        "stale_equivalents": [{k: e[k] for k in ("function", "was", "now")}
                              for e, u in zip(equivalents, used) if not u],
    }


def _version() -> str:
    from importlib.metadata import version

    return version("mutmut")


def _commit() -> str | None:
    """The commit the mutants were made from (mutmut notes it with its test statistics)."""
    stats = _mutants_dir() / "mutmut-stats.json"
    return json.loads(stats.read_text("utf-8")).get("git_commit") if stats.exists() else None


def report(result: dict) -> str:
    lines = [f"mutation score {100 * result['score']:.1f} %: {result['detected']} of "
             f"{result['mutants'] - result['equivalent']} mutants detected "
             f"({result['mutants']} made, {result['equivalent']} equivalent and listed in "
             f"tests/mutation/equivalent.toml; by status {result['by_status']})"]
    if "seconds" in result:
        lines[0] += f"; {result['seconds'] / 60:.1f} min with {result['jobs']} jobs"
    for path, f in result["files"].items():
        lines.append(f"  {path}: {f['detected']}/{f['mutants'] - f['equivalent']} detected"
                     f" ({f['equivalent']} equivalent)")
    if result["survivors"]:
        lines.append(f"{len(result['survivors'])} survivors not listed as equivalent:")
        for m in result["survivors"]:
            lines.append(f"  {m['name']} ({m['status']})")
            lines += [f"    - {ln}" for ln in m["was"].splitlines()]
            lines += [f"    + {ln}" for ln in m["now"].splitlines()]
    else:
        lines.append("every survivor is a listed equivalent mutant")
    for e in result["stale_equivalents"]:
        lines.append(f"stale entry of equivalent.toml (no such survivor): {e['function']}: "
                     f"{e['was']!r} -> {e['now']!r}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", help="only these configured files")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--report", action="store_true", help="re-read the last run, run nothing")
    ap.add_argument("--check-equivalents", action="store_true",
                    help="run the last run's listed equivalents (each must survive), "
                         "keep the other results")
    ap.add_argument("--rerun-survivors", action="store_true",
                    help="run the last run's survivors again, keep the other results")
    ap.add_argument("--resume", action="store_true",
                    help="run the mutants the last run did not reach, keep the other results")
    ap.add_argument("--record", action="store_true",
                    help="keep a run of some FILEs in score.json too (marked incomplete)")
    args = ap.parse_args(argv)
    targets = load_targets()
    if args.files:
        unknown = sorted(set(args.files) - set(targets))
        if unknown:
            ap.error(f"not configured in [tool.mutmut] only_mutate: {unknown}")
        targets = {f: targets[f] for f in args.files}
    pats = patterns(targets)
    equivalents = load_equivalents()
    seconds = None
    rerun = None
    if args.rerun_survivors or args.resume or args.check_equivalents:
        _recover_kept()
        kind = ("equivalents" if args.check_equivalents else
                "resumed" if args.resume else "survivors")
        # the listed equivalents a run skips; the mutants an interrupted run did not reach;
        # or the ones that ran and survived
        names = [m["name"] for m in collect(targets, pats)
                 if (_listed(m, equivalents) == (kind == "equivalents")
                     and (m["status"] == "not checked") == (kind != "survivors")
                     and m["status"] not in DETECTED)]
        kept = _exit_codes(load_targets())  # mutmut resets verdicts in every file, not only these
        _KEPT.write_text(json.dumps({"rerun": names, "kept": kept}), "utf-8")
        seconds = run_mutmut(names, args.jobs, ROOT / "build" / "mutants.log") if names else 0.0
        _restore_exit_codes(targets, kept, set(names))
        _KEPT.unlink()
        rerun = {"date": datetime.date.today().isoformat(), "mutants": len(names),
                 "seconds": round(seconds), "kind": kind}
    elif not args.report:
        generate()
        listed = {e["function"] for e in equivalents}
        mutants = collect(targets, pats, changes_of=listed)
        skip = {m["name"] for m in mutants if _listed(m, equivalents)}
        names = [m["name"] for m in mutants if m["name"] not in skip]
        seconds = run_mutmut(names, args.jobs, ROOT / "build" / "mutants.log") if names else 0.0
    result = score(collect(targets, pats), equivalents)
    if args.files:  # a part: equivalents of the other files are not stale
        mods = tuple(module_of(f) + "." for f in targets)
        result["stale_equivalents"] = [e for e in result["stale_equivalents"]
                                       if e["function"].startswith(mods)]
    if seconds is not None:
        result.update(seconds=round(seconds), jobs=args.jobs)
    print(report(result))
    if args.report and args.record:  # re-scored against equivalent.toml as it is now
        old = json.loads((HERE / "score.json").read_text("utf-8"))
        seconds = old.get("seconds")
        result.update(seconds=seconds, jobs=old.get("jobs"), rescored=True,
                      **({"rerun": old["rerun"]} if old.get("rerun") else {}))
    if rerun is not None:
        old = json.loads((HERE / "score.json").read_text("utf-8"))
        result.update(seconds=old.get("seconds"), jobs=old.get("jobs"),
                      rerun=old.get("rerun", []) + [rerun])
        complete = bool(old.get("complete")) and not args.files
    else:
        complete = not args.files
    # complete: every configured file, and every mutant of them run (or a listed equivalent)
    complete = complete and not any(m["status"] == "not checked" for m in result["survivors"])
    if seconds is not None and (args.record or not args.files):
        record = {"date": datetime.date.today().isoformat(), "tool": "mutmut",
                  "tool_version": _version(), "python": platform.python_version(),
                  "cpus": os.cpu_count(), "commit": _commit(), "complete": complete,
                  "targets": targets, **result}
        (HERE / "score.json").write_text(json.dumps(record, indent=1, ensure_ascii=False)
                                         + "\n", "utf-8")
        print("written: tests/mutation/score.json")
    return 1 if result["survivors"] or result["stale_equivalents"] else 0


if __name__ == "__main__":
    sys.exit(main())
