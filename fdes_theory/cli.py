"""The ``python -m fdes_theory`` commands.

``step MODEL.json [--json] [--exact]`` applies one transition to a model file
(see :mod:`fdes_theory.model`) and prints the next state, the next state per
event, and the observability and controllability when L and W are given.

``nav --chapter {3,5} --case N --coordinator NAME --seed S [--json] [--plot FILE]``
runs one simulated navigation episode and prints its metrics (§5.5).

``reproduce table-5.1 --trials T --seed S [--json]`` runs every case and
coordinator of Table 5.1 over T seeded trials.

``pull --case N --method {fdes,sequencing} --seed S [--json] [--plot FILE]`` runs
one box-pulling episode of Chapter 6; ``reproduce table-6.2 --trials T --seed S
[--json]`` runs Table 6.2 (Case III) over T seeded trials per method.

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
    n = sub.add_parser("nav", help="one simulated navigation episode (Chapters 3 and 5)")
    n.add_argument("--chapter", type=int, choices=(3, 5), required=True)
    n.add_argument("--case", type=int, required=True, help="3: 1-4; 5: 1-3, 4 = moving obstacle")
    n.add_argument("--coordinator", required=True,
                   help="chapter 3: schema, unmodulated, fuzzy; "
                        "chapter 5: unmodulated, des, arbitration, fdes")
    n.add_argument("--seed", type=int, default=0)
    n.add_argument("--time-limit", type=float, default=None, help="robot seconds (default 300)")
    n.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    n.add_argument("--plot", metavar="FILE", help="save the trajectory and weights as an image")
    n.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    r = sub.add_parser("reproduce", help="reproduce a table of the thesis over seeded trials")
    r.add_argument("table", choices=("table-5.1", "table-6.2"))
    r.add_argument("--trials", type=int, default=3)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--time-limit", type=float, default=None, help="robot seconds (default 300)")
    r.add_argument("--json", action="store_true", help="print {\"rows\": [...]} as JSON")
    b = sub.add_parser("pull", help="one simulated box-pulling episode (Chapter 6)")
    b.add_argument("--case", type=int, choices=(1, 2, 3), required=True)
    b.add_argument("--method", choices=("fdes", "sequencing"), required=True)
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--time-limit", type=float, default=None, help="robot seconds (default 180)")
    b.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    b.add_argument("--plot", metavar="FILE", help="save the trajectory and weights as an image")
    b.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    return p


def _plain(x, exact):
    if x is None:
        return None
    if hasattr(x, "tolist"):
        x = x.tolist()
    if isinstance(x, list):
        return [_plain(v, exact) for v in x]
    return str(x) if exact else float(x)


def step_result(model, *, exact=False) -> dict:
    """The ``step`` command's JSON document for a loaded model."""
    r = model.step()
    return {
        "next_state": _plain(r.next_state, exact),
        "event_next_states": _plain(r.event_next_states, exact),
        "observability": _plain(r.observability, exact),
        "controllability": _plain(r.controllability, exact),
    }


def _summary(doc) -> str:
    fmt = lambda v: v if isinstance(v, str) else f"{v:.6g}"  # noqa: E731
    vec = lambda xs: "[" + ", ".join(fmt(v) for v in xs) + "]"  # noqa: E731
    lines = [f"next state       {vec(doc['next_state'])}"]
    for e, s in enumerate(doc["event_next_states"]):
        lines.append(f"  after event {e}  {vec(s)}")
    for key, matrix in (("observability", "L"), ("controllability", "W")):
        v = doc[key]
        lines.append(f"{key:<17}" + (f"- (no {matrix} given)" if v is None else fmt(v)))
    return "\n".join(lines)


def _nav(args) -> int:
    from pathlib import Path

    from .apps.cases import case
    from .apps.nav_episode import controller, run_episode

    if args.plot and Path(args.plot).exists() and not args.force:
        raise FDESError(f"--plot: {args.plot} exists; add --force to overwrite it")
    if args.seed < 0:
        raise FDESError(f"--seed: expected a whole number >= 0, got {args.seed}")
    scenario = case(args.chapter, args.case)
    ep = run_episode(scenario, controller(args.chapter, args.coordinator), args.seed,
                     time_limit_s=args.time_limit)
    doc = {"chapter": args.chapter, "case": args.case, "coordinator": args.coordinator,
           "seed": args.seed, **{k: (None if isinstance(v, float) and v != v else v)
                                 for k, v in ep.metrics.items()}}
    if args.plot:
        from .plotting import plot_episode

        fig = plot_episode(ep, scenario)
        fig.savefig(args.plot, dpi=100)
    if args.json:
        print(json.dumps(doc))
    else:
        print("\n".join(f"{k:<12} {v}" for k, v in doc.items()))
    return 0


def _clean(v):
    if isinstance(v, float) and v != v:
        return None
    return list(v) if isinstance(v, tuple) else v


def _pull(args) -> int:
    from pathlib import Path

    from .apps.pull_cases import pull_case
    from .apps.pull_episode import run_pull

    if args.plot and Path(args.plot).exists() and not args.force:
        raise FDESError(f"--plot: {args.plot} exists; add --force to overwrite it")
    if args.seed < 0:
        raise FDESError(f"--seed: expected a whole number >= 0, got {args.seed}")
    if args.time_limit is not None and not args.time_limit > 0:
        raise FDESError(f"--time-limit: expected a number of seconds > 0, got {args.time_limit}")
    scenario = pull_case(args.case)
    ep = run_pull(scenario, args.method, args.seed, time_limit_s=args.time_limit)
    doc = {k: _clean(v) for k, v in ep.metrics.items()}
    if args.plot:
        from .plotting import plot_pull_episode

        plot_pull_episode(ep, scenario).savefig(args.plot, dpi=100)
    if args.json:
        print(json.dumps(doc))
    else:
        print("\n".join(f"{k:<20} {v}" for k, v in doc.items()))
    return 0


def _reproduce(args) -> int:
    from .apps.nav_episode import table_5_1
    from .apps.pull_episode import table_6_2

    if args.seed < 0:
        raise FDESError(f"--seed: expected a whole number >= 0, got {args.seed}")
    table = table_6_2 if args.table == "table-6.2" else table_5_1
    rows = table(args.trials, args.seed, time_limit_s=args.time_limit)
    clean = [{k: _clean(v) for k, v in row.items()} for row in rows]
    if args.json:
        print(json.dumps({"rows": clean}))
    else:
        keys = list(clean[0])
        print("  ".join(keys))
        for row in clean:
            print("  ".join(f"{row[k]:.4g}" if isinstance(row[k], float) else str(row[k])
                            for k in keys))
    return 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "nav":
            return _nav(args)
        if args.command == "reproduce":
            return _reproduce(args)
        if args.command == "pull":
            return _pull(args)
        doc = step_result(load_model(args.model, exact=args.exact), exact=args.exact)
    except FDESError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    print(json.dumps(doc) if args.json else _summary(doc))
    return 0
