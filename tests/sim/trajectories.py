"""Seeded episodes of every chapter and the sha256 of what they logged, to the last bit.

    python tests/sim/trajectories.py            # print the digests as JSON
    python tests/sim/trajectories.py --write    # store them in trajectory_digests.json

The stored digests are the toolkit's reproducibility promise made checkable: the same
seed gives the same trajectory, bit for bit, on any x86-64 CPU with AVX2 and FMA
(x86-64-v3, AVX-512 or not), with the locked numpy, scipy and pymunk.
``test_cpu_independence.py`` compares them here, with numpy's SIMD code switched off
(``NPY_DISABLE_CPU_FEATURES``), and CI's AVX-512 machine compares them there. Regenerate
them only when a change is meant to alter trajectories, and say which and why in the
commit.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

STORE = Path(__file__).with_name("trajectory_digests.json")


def canonical(x):
    """A JSON-able form of a log in which every float is its exact hex form."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: canonical(getattr(x, f.name)) for f in dataclasses.fields(x)
                if f.name not in ("trace", "frames", "experiment")}
    if isinstance(x, dict):
        return {str(k): canonical(v) for k, v in sorted(x.items(), key=lambda kv: str(kv[0]))}
    if isinstance(x, np.ndarray):
        return canonical(x.tolist())
    if isinstance(x, list | tuple):
        return [canonical(v) for v in x]
    if isinstance(x, bool | np.bool_) or x is None or isinstance(x, str):
        return x if not isinstance(x, np.bool_) else bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        return float(x).hex()
    return repr(x)


def digest(log) -> str:
    return hashlib.sha256(json.dumps(canonical(log), sort_keys=True).encode()).hexdigest()


def episodes() -> dict:
    """{name: a zero-argument function running one short seeded episode}."""
    from fdes_theory.apps import attention, localization, pull_episode
    from fdes_theory.apps.cases import case
    from fdes_theory.apps.faults import faulty_robot
    from fdes_theory.apps.nav_episode import controller, run, run_episode

    return {
        "ch5-case1-fdes-seed0": lambda: run(5, 1, "fdes", 0, time_limit_s=20.0),
        "ch5-case4-moving-des-seed1": lambda: run(5, 4, "des", 1, time_limit_s=15.0),
        "ch3-case2-fuzzy-seed0": lambda: run(3, 2, "fuzzy", 0, time_limit_s=10.0),
        "ch5-faults-spurious-arbitration-seed2": lambda: run_episode(
            case(5, 1), controller(5, "arbitration"), 2, time_limit_s=15.0,
            robot=faulty_robot("spurious", 0.25)),
        "ch5-faults-dead-slip-fdes-seed3": lambda: run_episode(
            case(5, 2), controller(5, "fdes"), 3, time_limit_s=15.0,
            robot=faulty_robot("slip", 0.1, faulty_robot("dead", 2))),
        "ch6-case3-fdes-seed0": lambda: pull_episode.run_pull(
            pull_episode.pull_case(3), "fdes", 0, time_limit_s=30.0),
        "ch6-case2-sequencing-seed1": lambda: pull_episode.run_pull(
            pull_episode.pull_case(2), "sequencing", 1, time_limit_s=20.0),
        "ch7-experiment1-seed0": lambda: attention.run_experiment(1, 0, cycles=15),
        "ch7-experiment3-seed1": lambda: attention.run_experiment(3, 1, cycles=15),
        "sec5.8-localized-seed0": lambda: localization.run("localized", 0, time_limit_s=25.0),
    }


def digests(names=None) -> dict:
    eps = episodes()
    return {name: digest(eps[name]()) for name in (names or eps)}


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    got = digests()
    if "--write" in sys.argv[1:]:
        STORE.write_text(json.dumps(got, indent=1) + "\n")
    print(json.dumps(got, indent=1))
