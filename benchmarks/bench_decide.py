"""Time one decision cycle of the Chapter 5 modulator (§5.3, M = 3, J = 9, N = 3).

    .venv/bin/python benchmarks/bench_decide.py [--repeat 50] [--number 200]

Prints one JSON object: the median time per call, in µs, over ``repeat`` runs of
``number`` calls each, of

- ``decide``: :func:`fdes_theory.behavior.decide` (float input: the batched fast path);
- ``general``: the behaviour-by-behaviour path that exact (sympy) input takes;
- ``reference``: the loop-by-loop model of ``tests/reference.py``, the oracle of the
  property tests (plain Python, no numpy).

Every variant gets the same modulator, initial state, readings and angles. This is a
harness to run by hand: the test suite makes no timed assertions.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import reference  # noqa: E402  (tests/reference.py)

from fdes_theory.apps.navigation import modulator  # noqa: E402
from fdes_theory.behavior import _angles, _decide_general, decide, initial_state  # noqa: E402

READINGS = ((500.0, 300.0, 40.0), (500.0, 300.0, 60.0), (500.0, 40.0, 60.0))
ANGLES = [10.0, 20.0, 100.0]


def median_us(call, repeat: int, number: int) -> float:
    """The median over ``repeat`` runs of the mean time of ``number`` calls, in µs."""
    call()  # warm up
    runs = timeit.Timer(call).repeat(repeat=repeat, number=number)
    return round(statistics.median(runs) / number * 1e6, 2)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50, help="timed runs (default 50)")
    parser.add_argument("--number", type=int, default=200, help="calls per run (default 200)")
    args = parser.parse_args(argv)

    mod = modulator()
    state = initial_state(mod)
    angles = _angles(ANGLES, len(mod.behaviors))
    fast = decide(mod, state, READINGS, ANGLES)
    loops = reference.decide(mod, state, READINGS, ANGLES)
    assert fast.winner == loops["winner"] and np.allclose(fast.beta, loops["beta"])

    result = {
        "decide_us": median_us(lambda: decide(mod, state, READINGS, ANGLES),
                               args.repeat, args.number),
        "general_us": median_us(lambda: _decide_general(mod, state, READINGS, angles),
                                args.repeat, max(1, args.number // 10)),
        "reference_us": median_us(lambda: reference.decide(mod, state, READINGS, ANGLES),
                                  args.repeat, max(1, args.number // 10)),
    }
    result["speedup_vs_general"] = round(result["general_us"] / result["decide_us"], 1)
    result["speedup_vs_reference"] = round(result["reference_us"] / result["decide_us"], 1)
    result.update(repeat=args.repeat, number=args.number, python=platform.python_version(),
                  numpy=np.__version__)
    print(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
