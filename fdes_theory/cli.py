"""The ``python -m fdes_theory`` commands.

``step MODEL.json [--json] [--exact]`` applies one transition to a model file
(see :mod:`fdes_theory.model`) and prints the next state, the next state per
event, and the observability and controllability when L and W are given.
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


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        doc = step_result(load_model(args.model, exact=args.exact), exact=args.exact)
    except FDESError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    print(json.dumps(doc) if args.json else _summary(doc))
    return 0
