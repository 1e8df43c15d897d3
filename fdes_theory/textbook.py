"""The thesis's worked examples of Chapter 4 as data, and the numbers it prints.

Inputs load as floats or, with ``exact=True``, as the exact decimals the
thesis prints (sympy Rationals: 0.35 becomes 7/20). ``PRINTED`` holds every number the examples
print, keyed by example and quantity; the tests and the errata page compare
them with what the equations give.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import fuzzy_array
from .structure import event_matrices, reach_structure

__all__ = ["EXAMPLE1", "EXAMPLE4", "EXAMPLE5", "EXAMPLE8", "PRINTED", "example1",
           "example_modulator"]


def _arr(x, exact):
    return fuzzy_array(x, "x", exact=exact)


@dataclass(frozen=True)
class Example1:
    """Examples 1–3 (§4.3.1, Fig. 4.2): N = E = 3, the reach structure of Fig. 5.3."""

    state: np.ndarray
    possibilities: np.ndarray
    events: np.ndarray
    degrees: np.ndarray
    L: np.ndarray
    W: np.ndarray


def example1(exact: bool = False) -> Example1:
    """Examples 1–3's data, as floats or (``exact=True``) as sympy Rationals."""
    a = lambda x: _arr(x, exact)  # noqa: E731
    poss = a([0.9, 0.3, 0.1])
    return Example1(
        state=a([0.4, 0.7, 0.2]),
        possibilities=poss,
        events=event_matrices(reach_structure(3), poss),
        degrees=a([0.8, 0.8, 0.8]),
        L=a([[0, 0.35, 0.85], [0.35, 0, 0.35], [0.85, 0.35, 0]]),
        W=a([[0, 0, 1], [0, 0, 0], [1, 0, 0]]),
    )


EXAMPLE1 = example1()

#: Example 4 (§4.3.3, Fig. 4.3): f_i1^e(z_i1) and f_i2^e(z_i2) as printed. The
#: structures and initial states of Fig. 4.3 are lost: the initial states here
#: are chosen so that the reach structure of Fig. 5.3 reproduces the printed
#: outputs of F_i1 and F_i2 exactly (see the errata page for F_i).
EXAMPLE4 = {
    "possibilities": np.array([[0.3, 0.5, 0.7], [0.1, 0.9, 0.2]]),
    "sensor_states": np.array([[0.3, 0.3, 0.6], [0.8, 0.5, 0.5]]),
    "behavior_state": np.array([0.3, 0.3, 0.3]),
}

#: Example 5 (§4.4): predicted states ṡ_i, actions 1∠θ_i, δ = 5°, priority 1 < 2 < 3.
EXAMPLE5 = {
    "predicted": np.array([[0.12, 0.35, 0.42], [0.1, 0.2, 0.6], [0.25, 0.72, 0.1]]),
    "angles": np.array([25.0, 65.0, 60.0]),
    "magnitudes": np.ones(3),
    "priorities": np.array([1, 2, 3]),
    "delta": 5.0,
}

#: Example 8 (§4.5.4, Fig. 4.7): adjacent overlaps λ₂₁ = λ₃₂ = 0.5.
EXAMPLE8 = {"overlaps": np.array([0.5, 0.5])}

#: Every number Chapter 4's examples print, as printed.
PRINTED = {
    "ex1.event_next_states": [[0.63, 0.18, 0], [0, 0.21, 0], [0, 0.04, 0.07]],
    "ex1.next_state": [0.63, 0.21, 0.07],
    "ex2.unobservable": [
        [[1, 0, 0], [0.9, 1, 0], [0.9, 0.9, 1]],
        [[1, 0.3, 0], [0, 1, 0], [0, 0.3, 1]],
        [[1, 0.1, 0.1], [0, 1, 0.1], [0, 0, 1]],
    ],
    "ex2.event_next_states": [[0.504, 0.144, 0.04], [0.08, 0.168, 0.12], [0.08, 0.14, 0.056]],
    "ex2.next_state": [0.504, 0.168, 0.12],
    "ex2.observability_numerator_terms": [0.0254016, 0.00816, 0.00392],
    "ex2.observability_denominator_terms": [0.254, 0.0282, 0.0196],
    "ex2.observability": 0.8758,
    "ex3.controllability": 0.8992,
    "ex4.sensor_outputs": [[0.09, 0.3, 0.42], [0.08, 0.72, 0.1]],
    "ex4.gamma": [0.085, 0.51, 0.26],
    "ex4.next_state": [0.0255, 0.1960, 0.0780],
    "ex5.groups": {1: [], 2: [3], 3: [1, 2]},  # 1-based, as printed
    "ex5.winner": 2,
    "ex5.cooperative": [2, 3],
    "ex5.deactivating": [0.42, 0.12],
    "ex5.executed": [[0.44, 0.35, 0.12], [0.2, 0.32, 0.9], [0.02, 0.76, 0.19]],
    "ex5.beta": [0.324, 0.746, 0.588],
    "ex5.action": (1.6, 55.665),
    "ex7.operations": (810, 405),
    "ex8.L": [[0, 0.25, 0.75], [0.25, 0, 0.25], [0.75, 0.25, 0]],
    "ex8.W": [[0, 0, 1], [0, 0, 0], [1, 0, 0]],
}


def example_modulator(n_sensors: int = 2, n_behaviors: int = 3):
    """A small modulator for examples and tests: reach structures, partition MFs on [0, 1].

    Behaviour i has priority i + 1, every F_ij uses the three triangles of
    :func:`~fdes_theory.membership.partition` on [0, 1] with d_e = 0.8, and
    every FDES starts in [0.1, 0.9, 0.1] with the L and W of §5.3.
    """
    from .behavior import Behavior, Modulator, SensorFDES
    from .membership import partition
    from .structure import undesired_transitions

    g = reach_structure(3)
    L = [[0, 0.4, 0.8], [0.4, 0, 0.4], [0.8, 0.4, 0]]
    W = undesired_transitions(g)
    s0 = [0.1, 0.9, 0.1]
    sensor = SensorFDES(g, partition(0.0, 1.0, 3), s0, degrees=[0.8] * 3, L=L, W=W)
    behaviors = tuple(Behavior(f"B{i + 1}", i + 1, (sensor,) * n_sensors, g, s0, L=L, W=W)
                      for i in range(n_behaviors))
    return Modulator(behaviors, delta=15.0)
