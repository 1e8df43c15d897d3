"""The ``python -m fdes_theory`` commands.

``step MODEL.json [--json] [--exact] [--explain]`` applies one transition to a model file
(see :mod:`fdes_theory.model`) and prints the next state, the next state per
event, and the observability and controllability when L and W are given;
``--explain`` adds the maximising term of each next-state component.

``nav --chapter {3,5} --case N --coordinator NAME --seed S [--json] [--plot FILE]``
runs one simulated navigation episode and prints its metrics (§5.5);
``--why K`` adds why the winner of decision cycle K won (Chapter 5).

``reproduce table-5.1 --trials T --seed S [--json] [--workers W] [--scheduler ADDR]``
runs every case and coordinator of Table 5.1 over T seeded trials, on W local
processes or a Dask cluster (the same table either way).

``bench [--json] [--quick]`` times one decision cycle, the naive baseline, the
batched engine and one episode (medians; the suite is benchmarks/suite.py of the source tree),
with the episode's CPU time per decision cycle against its physics alone
(``episode_us_per_cycle``, ``physics_us_per_cycle`` and their ratio).

``degrade --fault KIND --levels L... [--case N] [--trials T]`` runs seeded Chapter 5
episodes of every coordinator under a sensor fault and summarises success and collisions.

``attention --experiment {1,2,3} --seed S [--carry {predicted,executed}] [--json]
[--frames DIR]`` runs one visual-attention experiment of §7.4.3 and prints one line (or
JSON entry) per decision cycle; ``--frames`` writes the camera images as PNG files.

``pull --case N --method {fdes,sequencing} --seed S [--carry {predicted,executed}] [--json]
[--plot FILE]`` runs one box-pulling episode of Chapter 6; ``reproduce table-6.2 --trials T
--seed S [--carry ...] [--json]`` runs Table 6.2 (Case III) over T seeded trials per method.
``--carry`` is the modulator's reading of the carried-over vector (default: the
chapter's, "predicted").

``localize --mode {ideal,odometry,localized} --seed S [--json] [--plot FILE]`` runs
the FDES coordinator once on the large map of §5.8, with perfect odometry, drifting
odometry, or drifting odometry corrected by the scan-matching localiser.

``claims [--chapter N] [--json] [--recompute]`` judges every registered claim of the
thesis (:mod:`fdes_theory.claims`) on the stored studies; ``--recompute`` re-runs the
studies first (minutes). ``choices [--chapter N] [--json]`` lists every value chosen where
the thesis is silent (:mod:`fdes_theory.choices`).

Bad arguments or a bad model give exit status 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import json
import sys

from .errors import FDESError
from .model import load_model


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no usage dump
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m fdes_theory", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    s = sub.add_parser("step", help="one transition of a fuzzy automaton read from JSON")
    s.add_argument("model", help="path to MODEL.json")
    s.add_argument("--json", action="store_true", help="print the result as JSON")
    s.add_argument("--exact", action="store_true",
                   help="compute with exact rationals (printed as strings such as '63/100')")
    s.add_argument("--explain", action="store_true",
                   help="add, for each next-state component, the maximising (from_state, event)")
    n = sub.add_parser("nav", help="one simulated navigation episode (Chapters 3 and 5)")
    n.add_argument("--chapter", type=int, choices=(3, 5), required=True)
    n.add_argument("--case", type=int, required=True, help="3: 1-4; 5: 1-3, 4 = moving obstacle")
    n.add_argument("--coordinator", required=True,
                   help="chapter 3: schema, unmodulated, fuzzy; "
                        "chapter 5: unmodulated, des, arbitration, fdes")
    n.add_argument("--seed", type=int, default=0)
    n.add_argument("--time-limit", type=float, default=None,
                   help="robot seconds (default: the case's own limit)")
    n.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    n.add_argument("--plot", metavar="FILE", help="save the trajectory and weights as an image")
    n.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    n.add_argument("--why", type=int, metavar="K", default=None,
                   help="chapter 5: explain why the winner of decision cycle K (0-based) won")
    r = sub.add_parser("reproduce", help="reproduce a table of the thesis over seeded trials")
    r.add_argument("table", choices=("table-5.1", "table-6.2"))
    r.add_argument("--trials", type=int, default=3)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--time-limit", type=float, default=None,
                   help="robot seconds (default: table 5.1, twice the case's longest success "
                        "in the thesis; table 6.2, 300)")
    r.add_argument("--json", action="store_true",
                   help="print {\"rows\": [...]} as JSON (table 5.1: and \"calibration\")")
    r.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: every core; 1: no subprocesses)")
    r.add_argument("--carry", choices=("predicted", "executed"), default=None,
                   help="table-6.2: the carried-over vector (default: Chapter 6's)")
    r.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run the trials on the Dask cluster at ADDRESS (tcp://host:port)")
    d = sub.add_parser("degrade", help="how the Chapter 5 coordinators degrade under a sensor "
                                       "fault (seeded trials)")
    d.add_argument("--fault", required=True, choices=("dropout", "spurious", "dead", "slip"))
    d.add_argument("--levels", type=float, nargs="+", required=True,
                   help="fault levels (probabilities; a count of dead sonars; a slip fraction)")
    d.add_argument("--case", type=int, default=1, help="Chapter 5 case 1-4 (default 1)")
    d.add_argument("--trials", type=int, default=10, help="seeds 0..T-1 per level and coordinator")
    d.add_argument("--time-limit", type=float, default=None, help="robot seconds (default 300)")
    d.add_argument("--workers", type=int, default=None, help="local worker processes")
    d.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run the trials on the Dask cluster at ADDRESS (tcp://host:port)")
    d.add_argument("--json", action="store_true",
                   help="print {\"trials\": [...], \"rows\": [...]} as JSON")
    a = sub.add_parser("attention", help="one visual-attention experiment (Chapter 7)")
    a.add_argument("--experiment", type=int, choices=(1, 2, 3), required=True)
    a.add_argument("--seed", type=int, default=0)
    a.add_argument("--json", action="store_true",
                   help="print {\"cycles\": [...]} with one entry per decision cycle")
    a.add_argument("--frames", metavar="DIR", help="write the camera images into DIR")
    a.add_argument("--carry", choices=("predicted", "executed"), default=None,
                   help="the carried-over vector (default: Chapter 7's)")
    a.add_argument("--force", action="store_true",
                   help="write into DIR even if it holds files this command did not create")
    b = sub.add_parser("bench", help="time the engine against a straightforward baseline")
    b.add_argument("--json", action="store_true", help="print the medians as one JSON object")
    b.add_argument("--quick", action="store_true", help="fewer repetitions (noisier figures)")
    pl = sub.add_parser("pull", help="one simulated box-pulling episode (Chapter 6)")
    pl.add_argument("--case", type=int, choices=(1, 2, 3), required=True)
    pl.add_argument("--method", choices=("fdes", "sequencing"), required=True)
    pl.add_argument("--seed", type=int, default=0)
    pl.add_argument("--time-limit", type=float, default=None, help="robot seconds (default 180)")
    pl.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    pl.add_argument("--plot", metavar="FILE", help="save the trajectory and weights as an image")
    pl.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    pl.add_argument("--carry", choices=("predicted", "executed"), default=None,
                    help="the carried-over vector (default: Chapter 6's)")
    lo = sub.add_parser("localize", help="one episode on the large map of §5.8 (odometry error "
                                         "correction by scan matching)")
    lo.add_argument("--mode", choices=("ideal", "odometry", "localized"), required=True)
    lo.add_argument("--seed", type=int, default=0)
    lo.add_argument("--time-limit", type=float, default=None, help="robot seconds (default 300)")
    lo.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    lo.add_argument("--plot", metavar="FILE", help="save the paths and the fixes as an image")
    lo.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    c = sub.add_parser("claims", help="the thesis's claims and whether the toolkit reproduces "
                                      "them (from the stored studies)")
    c.add_argument("--chapter", type=int, choices=(3, 4, 5, 6, 7), default=None)
    c.add_argument("--json", action="store_true", help="print {\"claims\": [...]} as JSON")
    c.add_argument("--recompute", action="store_true",
                   help="re-run the chapter's stored studies first (minutes)")
    ch = sub.add_parser("choices", help="every value chosen where the thesis is silent")
    ch.add_argument("--chapter", type=int, choices=(3, 4, 5, 6, 7), default=None)
    ch.add_argument("--json", action="store_true", help="print {\"choices\": [...]} as JSON")
    return p


def _claims(args) -> int:
    from . import claims, studies

    if args.recompute:
        names = sorted({c.study for c in claims.CLAIMS if isinstance(c, claims.StudyClaim)
                        and args.chapter in (None, c.chapter)})
        for name in names:
            studies.recompute(name)
    rows = claims.scorecard(args.chapter)
    keys = ("id", "chapter", "section", "text", "verdict", "share_of_settings", "evidence")
    if args.json:
        print(json.dumps({"claims": [{k: r[k] for k in keys} for r in rows]}))
        return 0
    for r in rows:
        share = "" if r["share_of_settings"] is None else f" ({r['share_of_settings']:.0%})"
        print(f"{r['verdict']:<9}{share:<7} {r['id']}: {r['text']}  [{r['evidence']}]")
    return 0


def _choices(args) -> int:
    from .choices import table

    rows = table(args.chapter)
    keys = ("name", "value", "alternatives", "thesis", "why", "used_by")
    if args.json:
        print(json.dumps({"choices": [{k: r[k] for k in keys} for r in rows]}))
        return 0
    for r in rows:
        print(f"{r['name']:<34} {r['shown']}")
    return 0


def _at_least(value, flag: str, least: int) -> None:
    """Refuse a whole-number option below ``least`` (None: not given, nothing to check)."""
    if value is not None and value < least:
        raise FDESError(f"{flag}: expected a whole number >= {least}, got {value}")


def _episode_options(args) -> None:
    """Check an episode command's --plot (never overwritten without --force), --seed and
    --time-limit."""
    from pathlib import Path

    if args.plot and Path(args.plot).exists() and not args.force:
        raise FDESError(f"--plot: {args.plot} exists; add --force to overwrite it")
    _at_least(args.seed, "--seed", 0)
    if args.time_limit is not None and not args.time_limit > 0:
        raise FDESError(f"--time-limit: expected a number of seconds > 0, got {args.time_limit}")


def _print_doc(doc: dict, as_json: bool, *, width: int) -> int:
    """Print a command's result: one JSON object, or one aligned ``key value`` line each."""
    if as_json:
        print(json.dumps(doc))
    else:
        print("\n".join(f"{k:<{width}} {v}" for k, v in doc.items()))
    return 0


def _plain(x, exact):
    if x is None:
        return None
    if hasattr(x, "tolist"):
        x = x.tolist()
    if isinstance(x, list):
        return [_plain(v, exact) for v in x]
    return str(x) if exact else float(x)


def step_result(model, *, exact=False, explain=False) -> dict:
    """The ``step`` command's JSON document for a loaded model.

    ``explain`` adds ``"explanation"``: per component of ``next_state`` the
    maximising term ``{"from_state", "event", "value"}`` (0-based), or None
    where the component is 0 (see :mod:`fdes_theory.explain`).
    """
    r = model.step()
    doc = {
        "next_state": _plain(r.next_state, exact),
        "event_next_states": _plain(r.event_next_states, exact),
        "observability": _plain(r.observability, exact),
        "controllability": _plain(r.controllability, exact),
    }
    if explain:
        from .explain import explain_next_state

        terms = explain_next_state(model.initial_state, model.events, model.degrees)
        doc["explanation"] = [None if t is None else t.as_dict(exact=exact) for t in terms]
    return doc


def _summary(doc) -> str:
    fmt = lambda v: v if isinstance(v, str) else f"{v:.6g}"  # noqa: E731
    vec = lambda xs: "[" + ", ".join(fmt(v) for v in xs) + "]"  # noqa: E731
    lines = [f"next state       {vec(doc['next_state'])}"]
    for e, s in enumerate(doc["event_next_states"]):
        lines.append(f"  after event {e}  {vec(s)}")
    for key, matrix in (("observability", "L"), ("controllability", "W")):
        v = doc[key]
        lines.append(f"{key:<17}" + (f"- (no {matrix} given)" if v is None else fmt(v)))
    for m, t in enumerate(doc.get("explanation", ())):
        lines.append(f"  component {m}  " + ("0: no term" if t is None else
                     f"= state {t['from_state']} x event {t['event']}: {fmt(t['value'])}"))
    return "\n".join(lines)


def _nav(args) -> int:

    from .apps.cases import case
    from .apps.nav_episode import controller, run_episode

    _episode_options(args)
    if args.why is not None and (args.chapter != 5 or args.coordinator == "unmodulated"
                                 or args.why < 0):
        raise FDESError("--why: expected a cycle number >= 0 with a chapter 5 coordinator "
                        "other than unmodulated")
    scenario = case(args.chapter, args.case)
    ep = run_episode(scenario, controller(args.chapter, args.coordinator,
                                          trace=args.why is not None),
                     args.seed, time_limit_s=args.time_limit)
    if args.why is not None and args.why >= len(ep.trace):
        raise FDESError(f"--why: the episode has {len(ep.trace)} decision cycles "
                        f"(0…{len(ep.trace) - 1}), got {args.why}")
    doc = {"chapter": args.chapter, "case": args.case, "coordinator": args.coordinator,
           "seed": args.seed, **{k: (None if isinstance(v, float) and v != v else v)
                                 for k, v in ep.metrics.items()}}
    if args.why is not None:
        doc["why"] = ep.trace[args.why].summary()
    if args.plot:
        from .plotting import plot_episode

        fig = plot_episode(ep, scenario)
        fig.savefig(args.plot, dpi=100)
    return _print_doc(doc, args.json, width=12)


def _clean(v):
    if isinstance(v, float) and v != v:
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    return [_clean(x) for x in v] if isinstance(v, tuple | list) else v


def _pull(args) -> int:

    from .apps.pull_cases import pull_case
    from .apps.pull_episode import run_pull

    _episode_options(args)
    scenario = pull_case(args.case)
    ep = run_pull(scenario, args.method, args.seed, time_limit_s=args.time_limit,
                  params=_pull_params(args.carry))
    doc = {k: _clean(v) for k, v in ep.metrics.items()}
    if args.plot:
        from .plotting import plot_pull_episode

        plot_pull_episode(ep, scenario).savefig(args.plot, dpi=100)
    return _print_doc(doc, args.json, width=20)


def _pull_params(carry):
    from dataclasses import replace

    from .apps.pulling import CH6

    return CH6 if carry is None else replace(CH6, carry=carry)


def _reproduce(args) -> int:
    from .apps.nav_episode import table_5_1
    from .apps.pull_episode import table_6_2

    _at_least(args.seed, "--seed", 0)
    _at_least(args.workers, "--workers", 1)
    if args.table == "table-6.2":
        rows = table_6_2(args.trials, args.seed, time_limit_s=args.time_limit,
                         params=_pull_params(args.carry), workers=args.workers,
                         scheduler=args.scheduler, progress=True)
    else:
        if args.carry is not None:
            raise FDESError("--carry: applies to table-6.2 (Table 5.1 uses Chapter 5's "
                            "modulator options)")
        rows = table_5_1(args.trials, args.seed, time_limit_s=args.time_limit,
                         workers=args.workers, scheduler=args.scheduler, progress=True)
    clean = [{k: _clean(v) for k, v in row.items()} for row in rows]
    if args.json:
        doc = {"rows": clean}
        if args.table == "table-5.1":   # the control arm against the row the lab was fitted to
            from .apps.calibration import from_rows

            doc["calibration"] = _clean(from_rows(rows))
        print(json.dumps(doc))
    else:
        keys = list(clean[0])
        print("  ".join(keys))
        for row in clean:
            print("  ".join(f"{row[k]:.4g}" if isinstance(row[k], float) else str(row[k])
                            for k in keys))
    return 0


def _degrade(args) -> int:
    from .apps.faults import degradation, summarise
    from .sweep import sweep

    _at_least(args.trials, "--trials", 1)
    _at_least(args.workers, "--workers", 1)
    levels = [int(v) if args.fault == "dead" and v == int(v) else v for v in args.levels]
    trials = degradation(args.fault, levels, case=args.case, seeds=tuple(range(args.trials)),
                         time_limit_s=args.time_limit,
                         mapper=lambda f, xs: sweep(f, list(xs), workers=args.workers,
                                                    scheduler=args.scheduler, label="degrade"))
    rows = summarise(trials)
    if args.json:
        from .sweep import fingerprint, reproducibility_key  # where the study's digits hold

        print(json.dumps({"trials": trials, "rows": rows,
                          "reproducibility_key": reproducibility_key(),
                          "fingerprint": fingerprint()}))
    else:
        print("level  coordinator  reached  success_rate  collisions_mean")
        for r in rows:
            print(f"{r['level']:<6} {r['coordinator']:<12} {r['successes']}/{r['trials']:<6} "
                  f"{r['success_rate']:<13.2f} {r['collisions_mean']:.2f}")
    return 0


def _attention(args) -> int:
    from dataclasses import replace

    from .apps.attention import CH7, run_experiment
    from .apps.frames import check_frames_dir, write_frames

    _at_least(args.seed, "--seed", 0)
    if args.frames:
        check_frames_dir(args.frames, force=args.force)
    params = CH7 if args.carry is None else replace(CH7, carry=args.carry)
    run = run_experiment(args.experiment, args.seed, params=params,
                         keep_frames="all" if args.frames else ())
    if args.frames:
        write_frames(args.frames, run.frames)
    if args.json:
        print(json.dumps({"cycles": [r.as_json() for r in run.records]}))
    else:
        print("cycle  attended  object        weight  Oa     Ca     pan_deg  tilt_deg  bias")
        for r in run.records:
            att = "-" if r.attended is None else str(r.attended)
            print(f"{r.cycle:5d}  {att:>8}  {r.attended_name or '-':<12}  {r.weight:6.3f}  "
                  f"{r.Oa:5.3f}  {r.Ca:5.3f}  {r.pan_deg:7.2f}  {r.tilt_deg:8.2f}  {r.bias}")
    return 0


def _benchmarks():
    """benchmarks/suite.py of the source tree (the baseline lives there, not in the package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "suite.py"
    if not path.is_file():
        raise FDESError(f"bench: needs the source tree's benchmarks/ folder ({path} is missing)")
    spec = importlib.util.spec_from_file_location("fdes_benchmarks_suite", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _bench(args) -> int:
    doc = _benchmarks().run_all(quick=args.quick)
    return _print_doc(doc, args.json, width=28)


def _localize(args) -> int:
    from .apps import localization as loc

    _episode_options(args)
    lr = loc.run(args.mode, args.seed, time_limit_s=args.time_limit)
    doc = {k: _clean(v) for k, v in loc.summary(lr).items()}
    doc["fixes_at"] = [[round(f.true[0]), round(f.true[1])] for f in lr.fixes]
    if args.plot:
        from .plotting import plot_localization

        plot_localization(lr, loc.floor_case()).figure.savefig(args.plot, dpi=100)
    return _print_doc(doc, args.json, width=28)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "nav":
            return _nav(args)
        if args.command == "reproduce":
            return _reproduce(args)
        if args.command == "pull":
            return _pull(args)
        if args.command == "attention":
            return _attention(args)
        if args.command == "degrade":
            return _degrade(args)
        if args.command == "bench":
            return _bench(args)
        if args.command == "localize":
            return _localize(args)
        if args.command == "claims":
            return _claims(args)
        if args.command == "choices":
            return _choices(args)
        doc = step_result(load_model(args.model, exact=args.exact), exact=args.exact,
                          explain=args.explain)
    except FDESError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    print(json.dumps(doc) if args.json else _summary(doc))
    return 0
