"""Behaviours, the Arbiter and the FDES behaviour modulator (§4.2–4.4).

One decision cycle (Fig. 4.4) is the pure function :func:`decide`:

1. **Prediction** – every sensor FDES F_ij turns its reading z_ij into event
   possibilities f_ij^e(z_ij) (eq. 4.11) and steps (eq. 4.8); the outputs
   combine into the events of F_i (eq. 4.12–4.13), which predicts ṡ_i.
2. **Control** – the Arbiter (Steps 1–5) picks the winning behaviour B̂ and its
   cooperative behaviours, keeps their events (Theorem 1) and replaces the
   events of the others by deactivating ones (eq. 4.14–4.15).
3. **Action execution** – F_i steps with the chosen events; the result is
   defuzzified into β_i (eq. 4.16) and the actions are summed (eq. 4.1).

The DES coordinator (Remark 1) and pure arbitration (Remark 2) are the same
modulator with ``crisp=True`` and ``cooperate=False``: see :func:`des` and
:func:`arbitration`.

:func:`decide` has two paths with the same results. The general one
(``_decide_general``) follows the figure behaviour by behaviour and sensor by
sensor, and computes exactly with sympy input. Float input takes a batched
fast path (``_decide_float``, about ten times quicker): the Modulator stacks
its constant arrays once, and every F_ij, then every F_i, steps at once. Float
modulators whose behaviours have equally many sensors (every model of the
thesis) take the packed path of :mod:`fdes_theory.fastpath` first, another four
times quicker with numba installed; all paths give the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import sympy

from .algebra import fuzzy_or, max_product, max_product_form, unobservable
from .automaton import controllability, normalize, observability, observable_events
from .errors import (
    FDESTypeError,
    FDESValueError,
    boolean,
    fuzzy_array,
    is_sequence,
    real_array,
    real_number,
    sequence,
)
from .membership import PiecewiseLinear, _memberships
from .membership import crisp as crisp_possibilities
from .structure import _as_patterns, event_matrices

__all__ = [
    "Behavior",
    "Decision",
    "DecisionTree",
    "Modulator",
    "SensorFDES",
    "arbitrate",
    "arbitration",
    "combine_outputs",
    "deactivating_events",
    "decide",
    "defuzzify",
    "des",
    "initial_state",
    "operation_count",
    "weighted_action",
]


def _optional_matrix(m, name, n):
    if m is None:
        return None
    m = fuzzy_array(m, name, ndim=2, square=True)
    if m.shape[0] != n:
        raise FDESValueError(f"{name}: expected a {n}×{n} matrix, got shape {m.shape}")
    return m


def _state(s, name, n):
    s = fuzzy_array(s, name, ndim=1)
    if s.shape[0] != n:
        raise FDESValueError(f"{name}: expected {n} components, got {s.shape[0]}")
    return s


@dataclass(frozen=True)
class SensorFDES:
    """F_ij: the FDES of one sensor reading z_ij (§4.3.2).

    Parameters
    ----------
    structure
        A structure (networkx, see :mod:`fdes_theory.structure`) or E×N×N patterns.
    mfs
        One membership function f_ij^e per event, mapping the reading to the
        event's possibility (eq. 4.11).
    initial_state : array_like, shape (N,)
    degrees : array_like, shape (E,), optional
        Degrees of observability d_e (eq. 4.8); ``None`` means d_e = 1.
    L, W : array_like, optional
        For the observability and controllability of F_ij (used in Ch. 7).
    """

    structure: object
    mfs: tuple
    initial_state: object
    degrees: object = None
    L: object = None
    W: object = None

    def __post_init__(self):
        p = _as_patterns(self.structure, "structure")
        mfs = sequence(self.mfs, "mfs", "callables mapping a reading to [0, 1]", callable)
        if len(mfs) != p.shape[0]:
            raise FDESValueError(f"mfs: expected one membership function per event "
                                 f"({p.shape[0]}), got {len(mfs)}")
        n = p.shape[-1]
        object.__setattr__(self, "structure", p)
        object.__setattr__(self, "mfs", mfs)
        object.__setattr__(self, "initial_state", _state(self.initial_state, "initial_state", n))
        if self.degrees is not None:
            d = fuzzy_array(self.degrees, "degrees", ndim=1)
            if d.shape[0] != p.shape[0]:
                raise FDESValueError(f"degrees: expected one per event ({p.shape[0]}), "
                                     f"got {d.shape[0]}")
            object.__setattr__(self, "degrees", d)
        object.__setattr__(self, "L", _optional_matrix(self.L, "L", n))
        object.__setattr__(self, "W", _optional_matrix(self.W, "W", n))


@dataclass(frozen=True)
class Behavior:
    """B_i = (A_i, Z_i, F_i) of Definition 1; the action A_i is given at each cycle.

    Parameters
    ----------
    name
        A label such as ``"avoid-obstacle"``.
    priority
        Execution priority; a larger number wins (the thesis's M is highest).
    sensors
        The F_ij, one per sensor reading in Z_i.
    structure
        The transition structure of F_i, with E = N events (§4.3.3).
    initial_state : array_like, shape (N,)
    L, W : array_like, optional
        Inconsistency and undesired-transition matrices of F_i.
    """

    name: str
    priority: int
    sensors: tuple
    structure: object
    initial_state: object
    L: object = None
    W: object = None

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise FDESTypeError(f"name: expected a string, got {self.name!r}")
        if isinstance(self.priority, bool) or not isinstance(self.priority, int | np.integer):
            raise FDESTypeError(f"priority: expected an integer, got {self.priority!r}")
        p = _as_patterns(self.structure, "structure")
        n = p.shape[-1]
        if p.shape[0] != n:
            raise FDESValueError(f"structure: F_i has one event per state (E = N = {n}), "
                                 f"got E = {p.shape[0]}")
        sensors = sequence(self.sensors, "sensors", "one or more SensorFDES",
                           lambda s: isinstance(s, SensorFDES))
        for j, s in enumerate(sensors):
            if s.structure.shape[-1] != n:
                raise FDESValueError(f"sensors[{j}]: expected {n} states like F_i, "
                                     f"got {s.structure.shape[-1]}")
        object.__setattr__(self, "structure", p)
        object.__setattr__(self, "sensors", sensors)
        object.__setattr__(self, "initial_state", _state(self.initial_state, "initial_state", n))
        object.__setattr__(self, "L", _optional_matrix(self.L, "L", n))
        object.__setattr__(self, "W", _optional_matrix(self.W, "W", n))

    @property
    def n_states(self) -> int:
        return self.structure.shape[-1]


@dataclass(frozen=True)
class Modulator:
    """The FDES-based behaviour modulator of §4.4 (Fig. 4.4).

    Parameters
    ----------
    behaviors
        The B_i; all have the same number of states N (Assumption 2).
    delta
        Cooperation threshold δ in degrees (Step 4): a scalar, or an M×M
        matrix whose entry [i, j] applies when B_i wins and B_j is compared.
    combine
        How F_i combines its F_ij outputs (eq. 4.13): ``"mean"`` as Example 4
        and Chapter 5 compute it, or ``"max"`` as the formula is printed.
    crisp
        The DES coordinator of Remark 1: crisp memberships and crisp events.
    cooperate
        ``False`` is behaviour arbitration (Remark 2): only B̂ acts.
    normalize
        Rescale every state vector the modulator keeps to a largest component
        of 1 after each cycle (:func:`~fdes_theory.automaton.normalize`). The
        thesis is silent; without it the max-product multiplies possibilities
        below 1 at every cycle and the F_i states decay to zero within a few
        dozen cycles. β, O and the Arbiter's choice do not depend on the scale.

    Notes
    -----
    A modulator is immutable: it stacks the constant arrays of its F_ij and
    F_i once, when it is built, for the fast path of :func:`decide` (so
    arrays changed in place afterwards are not seen; build a new one).
    """

    behaviors: tuple
    delta: object = 0.0
    combine: str = "mean"
    crisp: bool = False
    cooperate: bool = True
    normalize: bool = True

    def __post_init__(self):
        bs = sequence(self.behaviors, "behaviors", "one or more Behavior",
                      lambda b: isinstance(b, Behavior))
        n = bs[0].n_states
        for i, b in enumerate(bs):
            if b.n_states != n:
                raise FDESValueError(f"behaviors[{i}]: every F_i needs the same number of states "
                                     f"(Assumption 2): {n}, got {b.n_states}")
        prios = [b.priority for b in bs]
        if len(set(prios)) != len(prios):
            raise FDESValueError(f"behaviors: priorities must be distinct, got {prios}")
        if self.combine not in ("mean", "max"):
            raise FDESValueError(f"combine: expected 'mean' or 'max', got {self.combine!r}")
        boolean(self.crisp, "crisp")
        boolean(self.cooperate, "cooperate")
        boolean(self.normalize, "normalize")
        object.__setattr__(self, "behaviors", bs)
        object.__setattr__(self, "delta", _delta(self.delta, len(bs)))
        stacked = _stack(bs)
        object.__setattr__(self, "_stacked", stacked)  # not a field: no repr, no ==
        object.__setattr__(self, "_layout", fastpath.layout(bs, stacked, self.delta))

    @property
    def priorities(self) -> np.ndarray:
        return np.array([b.priority for b in self.behaviors])


def _delta(delta, m):
    """δ of Step 4 for M = ``m`` behaviours: a scalar or an M×M matrix of angles ≥ 0."""
    d = real_array(delta, "delta", "angles ≥ 0 in degrees")
    if d.shape not in ((), (m, m)):
        raise FDESValueError(f"delta: expected a scalar or a {m}×{m} matrix, "
                             f"got shape {d.shape}")
    if (d < 0).any():
        raise FDESValueError(f"delta: expected angles ≥ 0 in degrees, got {d[d < 0][0]}")
    return d


def _angles(angles, m):
    """The action angles ∠A_i of M = ``m`` behaviours, in degrees."""
    if _finite_floats(angles, m):  # the common case, checked without the general helpers
        return np.array(angles, dtype=float)
    what = f"{m} finite angles in degrees"
    a = real_array(angles, "angles", what)
    if a.shape != (m,):
        raise FDESValueError(f"angles: expected {what}, got shape {a.shape}")
    return a


def _check_modulator(modulator):
    if not isinstance(modulator, Modulator):
        raise FDESTypeError(f"modulator: expected a Modulator, got {type(modulator).__name__}")


def des(modulator: Modulator) -> Modulator:
    """The DES coordinator of Remark 1: the same modulator with crisp events.

    Start it from :func:`initial_state`, which makes every initial state crisp.
    """
    _check_modulator(modulator)
    return replace(modulator, crisp=True)


def arbitration(modulator: Modulator) -> Modulator:
    """Behaviour arbitration of Remark 2: the DES coordinator where only B̂ acts."""
    _check_modulator(modulator)
    return replace(modulator, crisp=True, cooperate=False)


@dataclass(frozen=True)
class ModulatorState:
    """The memory of a modulator: the state vectors of every F_ij and F_i."""

    sensors: tuple
    """sensors[i] has shape (J_i, N): the states of F_i1 … F_iJ."""
    behaviors: np.ndarray
    """Shape (M, N): the states of F_1 … F_M."""


def initial_state(modulator: Modulator) -> ModulatorState:
    """The initial states of a modulator; crisp (one-hot at the argmax) for DES.

    Examples
    --------
    >>> from fdes_theory.textbook import example_modulator
    >>> initial_state(des(example_modulator())).behaviors[0].tolist()
    [0.0, 1.0, 0.0]
    """
    _check_modulator(modulator)
    conv = crisp_possibilities if modulator.crisp else (lambda s: s)
    sensors = tuple(np.stack([conv(s.initial_state) for s in b.sensors])
                    for b in modulator.behaviors)
    behaviors = np.stack([conv(b.initial_state) for b in modulator.behaviors])
    return ModulatorState(sensors, behaviors)


def combine_outputs(outputs, how: str = "mean"):
    """γ_i from the F_ij outputs (eq. 4.13): element-wise mean (default) or max over j.

    Examples
    --------
    Example 4 (§4.3.3):

    >>> combine_outputs(np.array([[0.09, 0.3, 0.42], [0.08, 0.72, 0.1]])).round(6)
    array([0.085, 0.51 , 0.26 ])
    """
    return outputs.max(axis=-2) if how == "max" else outputs.sum(axis=-2) / outputs.shape[-2]


def deactivating_events(structure, predicted):
    """Events that drive a non-cooperative F_i towards state 1 (eq. 4.14–4.15).

    Event 1 gets the largest component of the predicted state, every other
    event the smallest.

    Examples
    --------
    Example 5, B₁ with ṡ₁ = [0.12, 0.35, 0.42]:

    >>> from fdes_theory.structure import reach_structure
    >>> ev = deactivating_events(reach_structure(3), np.array([0.12, 0.35, 0.42]))
    >>> ev.max(axis=(1, 2)).tolist()
    [0.42, 0.12, 0.12]
    """
    p = _as_patterns(structure, "structure")
    predicted = fuzzy_array(predicted, "predicted", ndim=1)
    poss = np.full(p.shape[0], predicted.min(), dtype=predicted.dtype)
    poss[0] = predicted.max()
    return event_matrices(p, poss)


def arbitrate(predicted, priorities, angles, delta=0.0, *, cooperate=True):
    """Steps 1–4 of the Arbiter: the winner B̂ and the mask of its cooperative behaviours.

    Step 1 puts each behaviour in the state where its predicted vector is
    largest (ties: the lower state). Step 2 takes the highest such state,
    Step 3 the highest-priority behaviour in it, Step 4 every behaviour whose
    action angle lies within δ of the winner's (angles compared on the circle,
    so 359° and 1° are 2° apart).

    Examples
    --------
    Example 5 (§4.4):

    >>> s = np.array([[0.12, 0.35, 0.42], [0.1, 0.2, 0.6], [0.25, 0.72, 0.1]])
    >>> win, coop = arbitrate(s, [1, 2, 3], [25, 65, 60], 5)
    >>> int(win), coop.tolist()
    (1, [False, True, True])
    """
    predicted = fuzzy_array(predicted, "predicted", ndim=2)
    m = predicted.shape[0]
    what = f"{m} distinct priorities"
    prios = real_array(priorities, "priorities", what)
    if prios.shape != (m,) or len(set(prios.tolist())) != m:
        raise FDESValueError(f"priorities: expected {what}, got {np.asarray(priorities).tolist()}")
    return _arbitrate(predicted, prios, _angles(angles, m), _delta(delta, m),
                      boolean(cooperate, "cooperate"))


def _arbitrate(predicted, prios, angles, delta, cooperate):  # arbitrate() on checked input
    # A handful of behaviours: plain Python on short lists, with numpy's float arithmetic.
    level = predicted.argmax(axis=-1).tolist()                         # Step 1
    top = max(level)                                                   # Step 2
    prio = prios.tolist()
    winner = max((i for i, k in enumerate(level) if k == top), key=prio.__getitem__)  # Step 3
    m = len(level)
    if not cooperate:
        return np.intp(winner), np.arange(m) == winner
    limits = delta[winner].tolist() if delta.ndim == 2 else [float(delta)] * m    # Step 4
    a = angles.tolist()
    coop = [i == winner or abs((a[i] - a[winner] + 180.0) % 360.0 - 180.0) <= limits[i] + 1e-9
            for i in range(m)]
    return np.intp(winner), np.array(coop)


def defuzzify(state):
    """The modulating factor β (eq. 4.16): the centroid of the state on the levels 0…1.

    ``β = Σ_n μ_n (n − 1)/(N − 1) / Σ_n μ_n``. An all-zero state gives β = 0
    (no activity); with N = 1 the single state counts as full activity, so a
    non-zero state gives β = 1.

    Examples
    --------
    Example 5: β₁ for ṡ̃₁ = [0.44, 0.35, 0.12].

    >>> round(float(defuzzify(np.array([0.44, 0.35, 0.12]))), 6)
    0.324176
    >>> defuzzify([1.5, 0, 0])
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: state: expected values in [0, 1], got 1.5 at index (0,)
    """
    state = fuzzy_array(state, "state")
    n = state.shape[-1]
    total = state.sum(axis=-1)
    levels = np.ones(1) if n == 1 else np.arange(n) / (n - 1)
    if state.dtype == object:
        levels = np.array([_exact_level(k, n) for k in range(n)], dtype=object)
    weighted = (state * levels).sum(axis=-1)
    if np.ndim(total) == 0:
        return weighted / total if total != 0 else 0 * total
    out = np.zeros_like(total)
    nz = total != 0
    out[nz] = weighted[nz] / total[nz]
    return out


def _exact_level(k, n):
    import sympy

    return sympy.Integer(1) if n == 1 else sympy.Rational(k, n - 1)


def weighted_action(beta, magnitudes, angles_deg):
    """A = Σ βᵢ Aᵢ (eq. 4.1) for vector actions |Aᵢ|∠θᵢ; returns (|A|, ∠A in degrees).

    Examples
    --------
    Example 5 (§4.4), with the printed β (the thesis prints 1.6∠55.665°):

    >>> mag, ang = weighted_action([0.324, 0.746, 0.588], [1, 1, 1], [25, 65, 60])
    >>> round(mag, 4), round(ang, 3)
    (1.6011, 55.672)
    """
    beta = fuzzy_array(beta, "beta", ndim=1, exact=False)
    m = len(beta)
    args = {}
    for name, value in (("magnitudes", magnitudes), ("angles_deg", angles_deg)):
        arr = real_array(value, name)
        if arr.shape != (m,):
            raise FDESValueError(f"{name}: expected {m} numbers, one per β, got shape {arr.shape}")
        args[name] = arr
    th = np.radians(args["angles_deg"])
    z = (beta * args["magnitudes"] * np.exp(1j * th)).sum()
    return float(np.abs(z)), float(np.degrees(np.angle(z)))


@dataclass(frozen=True)
class Decision:
    """Everything one decision cycle produced, for plotting and explanation."""

    state: ModulatorState
    """The memory after the cycle (feed it to the next :func:`decide`)."""
    sensor_outputs: tuple
    """ṡ_ij for each behaviour, shape (J_i, N)."""
    gamma: np.ndarray
    """γ_i^e, shape (M, N) (eq. 4.13)."""
    predicted: np.ndarray
    """ṡ_i of the Prediction stage, shape (M, N)."""
    winner: int
    """Index of B̂ in ``modulator.behaviors``."""
    cooperative: np.ndarray
    """Mask of [B̂], shape (M,)."""
    executed: np.ndarray
    """ṡ̃_i of the Action-execution stage, shape (M, N)."""
    beta: np.ndarray
    """Modulating factors β_i (eq. 4.16; zero outside [B̂] under arbitration)."""
    observability: np.ndarray | None = None
    """O_i of each F_i on its executed step (None without L)."""
    controllability: np.ndarray | None = None
    """C_i of each F_i on its executed step (None without W)."""
    sensor_observability: tuple | None = field(default=None)
    sensor_controllability: tuple | None = field(default=None)


def _check_inputs(modulator, state, readings) -> bool:
    """decide()'s modulator, state and readings (short lists: checked one by one).

    Returns whether every reading is a float (the common case, checked quickly).
    """
    _check_modulator(modulator)
    bs = modulator.behaviors
    m, n = len(bs), bs[0].n_states
    if not isinstance(state, ModulatorState):
        raise FDESTypeError(f"state: expected a ModulatorState (from initial_state or the "
                            f"previous Decision), got {type(state).__name__}")
    want = [(len(b.sensors), n) for b in bs]
    got = [np.shape(s) for s in state.sensors]
    if got != want or np.shape(state.behaviors) != (m, n):
        raise FDESValueError(f"state: expected the state of this modulator (sensor states of "
                             f"shapes {want}, behaviour states {(m, n)}), got {got} and "
                             f"{np.shape(state.behaviors)}")
    if not (isinstance(readings, list | tuple) or is_sequence(readings)):
        raise FDESTypeError(f"readings: expected one list per behaviour ({m}), "
                            f"got {type(readings).__name__}")
    if len(readings) != m:
        raise FDESValueError(f"readings: expected one list per behaviour ({m}), "
                             f"got {len(readings)}")
    floats = True
    for i, (b, z) in enumerate(zip(bs, readings, strict=True)):
        if _finite_floats(z, len(b.sensors)):
            continue  # the common case, checked without the general helpers
        floats = False
        if not is_sequence(z) or len(z) != len(b.sensors) or any(map(is_sequence, z)):
            raise FDESValueError(f"readings[{i}]: expected {len(b.sensors)} readings for "
                                 f"{b.name!r}, got {z!r}")
        for j, v in enumerate(z):
            real_number(v, f"readings[{i}][{j}]", "a finite reading")
    return floats


def _finite_floats(z, k):
    """True if ``z`` is a list or tuple of ``k`` finite floats (numpy floats included)."""
    return (isinstance(z, list | tuple) and len(z) == k
            and all(isinstance(v, float) and math.isfinite(v) for v in z))


def _sensor_step(sensor: SensorFDES, state, z, crisp: bool):
    poss = _memberships(sensor.mfs, z)
    if crisp:
        poss = crisp_possibilities(poss)
    events = event_matrices(sensor.structure, poss)
    if sensor.degrees is not None:
        events = observable_events(events, sensor.degrees)
    per_event = max_product(state[None, :], events)
    return per_event, per_event.max(axis=0)


def _behavior_events(b: Behavior, gamma, crisp: bool):
    if crisp:  # eq. 4.17: only the most possible event fires, with possibility 1
        gamma = crisp_possibilities(gamma)
    return event_matrices(b.structure, gamma)


def decide(modulator: Modulator, state: ModulatorState, readings, angles) -> Decision:
    """One decision cycle of the modulator (§4.4, Fig. 4.4).

    Parameters
    ----------
    modulator : Modulator
    state : ModulatorState
        From :func:`initial_state` or the previous :class:`Decision`.
    readings
        ``readings[i][j]`` is z_ij, the reading of sensor FDES F_ij.
    angles
        The heading ∠A_i of each behaviour's action, in degrees (Step 4);
        combine the actions with :func:`weighted_action` and ``Decision.beta``.

    Float models, states and readings take a batched fast path; exact (sympy)
    input, and anything the fast path does not cover, the general one. Both
    give the same numbers.

    Examples
    --------
    >>> from fdes_theory.textbook import example_modulator
    >>> mod = example_modulator()
    >>> d = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    >>> d.winner, d.beta.round(3).tolist()
    (2, [0.489, 0.489, 0.502])
    """
    if isinstance(modulator, Modulator):
        fast = fastpath.decide(modulator, state, readings, angles)
        if fast is not None:
            return fast
    return _decide_checked(modulator, state, readings, angles)


def _decide_checked(modulator, state, readings, angles) -> Decision:
    """:func:`decide` without the packed path: the full checks, then the batched path
    (:func:`_decide_float`) or the general one. The benchmarks time it as the previous
    fast path."""
    floats = _check_inputs(modulator, state, readings)
    angles = _angles(angles, len(modulator.behaviors))
    states = _float_states(modulator, state, readings, floats)
    if states is not None:
        return _decide_float(modulator, states, readings, angles)
    return _decide_general(modulator, state, readings, angles)


def _decide_general(modulator, state, readings, angles) -> Decision:
    """:func:`decide` on checked input, behaviour by behaviour and sensor by sensor.

    Works for every input, exact (sympy) as well as float; it is the
    definition that :func:`_decide_float` batches.
    """
    new_sensors, outputs, gammas, predicted, per_event_f = [], [], [], [], []
    sens_obs, sens_ctl = [], []
    for b, s_ij, z in zip(modulator.behaviors, state.sensors, readings, strict=True):
        steps = [_sensor_step(f, s, zj, modulator.crisp)
                 for f, s, zj in zip(b.sensors, s_ij, z, strict=True)]
        out = np.stack([nxt for _, nxt in steps])
        if modulator.normalize:
            out = normalize(out)
        new_sensors.append(out)
        outputs.append(out)
        sens_obs.append([None if f.L is None else observability(pe, f.L)
                         for f, (pe, _) in zip(b.sensors, steps, strict=True)])
        sens_ctl.append([None if f.W is None else controllability(s, nxt, f.W)
                         for f, s, (_, nxt) in zip(b.sensors, s_ij, steps, strict=True)])
        gammas.append(combine_outputs(out, modulator.combine))
    gamma = np.stack(gammas)
    for b, s_i, g in zip(modulator.behaviors, state.behaviors, gamma, strict=True):
        predicted.append(max_product(s_i, _behavior_events(b, g, modulator.crisp)).max(axis=0))
    predicted = np.stack(predicted)
    winner, coop = _arbitrate(predicted, modulator.priorities, angles, modulator.delta,
                              modulator.cooperate)
    executed = []
    for i, (b, s_i, g) in enumerate(zip(modulator.behaviors, state.behaviors, gamma,
                                        strict=True)):
        ev = (_behavior_events(b, g, modulator.crisp) if coop[i]
              else deactivating_events(b.structure, predicted[i]))
        pe = max_product(s_i[None, :], ev)
        per_event_f.append(pe)
        executed.append(pe.max(axis=0))
    executed = np.stack(executed)
    kept = normalize(executed) if modulator.normalize else executed
    beta = defuzzify(executed)
    if not modulator.cooperate:
        beta = np.where(np.arange(len(beta)) == winner, beta, 0 * beta)
    bs = modulator.behaviors
    obs = (None if any(b.L is None for b in bs) else
           np.stack([observability(pe, b.L) for pe, b in zip(per_event_f, bs, strict=True)]))
    ctl = (None if any(b.W is None for b in bs) else
           np.stack([controllability(s, x, b.W)
                     for s, x, b in zip(state.behaviors, kept, bs, strict=True)]))
    return Decision(ModulatorState(tuple(new_sensors), kept), tuple(outputs), gamma,
                    predicted, int(winner), coop, executed, beta, obs, ctl,
                    tuple(sens_obs), tuple(sens_ctl))


# --- The float fast path of decide() -------------------------------------------------------
#
# _decide_float() computes what _decide_general() computes, in a few dozen numpy calls
# instead of several hundred: all F_ij of all behaviours step at once, as one stack of
# J = Σ J_i automata, then all F_i at once, as a stack of M. What does not change between
# cycles (patterns, d_e, L, W, the breakpoints of the membership functions) is stacked
# once, when the Modulator is built (_stack). The results are the same numbers, not
# merely close ones (up to the sign of a zero): the fast path does the same float
# operations, and where it rearranges a formula (marked "exactly"), the rearranged form
# rounds to the same value, for states and possibilities in [0, 1].


@dataclass(frozen=True)
class _PiecewiseTable:
    """Every membership function f_ij^e (all PiecewiseLinear) as a table of segments.

    Arrays of shape (J, E, K + 1), K = the most breakpoints of any function. A
    function with breakpoints x_0 … x_{k−1} has k + 1 segments: segment 0 before
    x_0 and segment k after x_{k−1} are flat; segment s in between starts at
    x_{s−1}. Unused segments start at +inf, so no reading falls in them.
    """

    edges: np.ndarray
    """Where each segment starts: −inf, then x_0 … x_{k−1}."""
    starts: np.ndarray
    """The x each segment's line is measured from: x_0, then x_0 … x_{k−1}."""
    heights: np.ndarray
    """The value there: y_0, then y_0 … y_{k−1}."""
    slopes: np.ndarray
    """(y_s − y_{s−1}) / (x_s − x_{s−1}) in segment s (as np.interp computes it), 0 if flat."""
    before: np.ndarray
    """(J, E): the flat index of row (j, e)'s segment 0, minus 1, for take()."""


@dataclass(frozen=True)
class _Stacked:
    """A float modulator's constant arrays, stacked for :func:`_decide_float`.

    The J axis runs over every F_ij of every behaviour in order (F_11 … F_1J₁,
    F_21 …); behaviour i's sensors are ``sensors[slices[i]]``. Every F_ij has
    E = N events, like every F_i, so L and W stack all J + M automata: the
    F_ij first, then the F_i. Patterns are stored as 0/1 floats.
    """

    sensors: tuple
    """The F_ij, flat, in J order."""
    slices: tuple
    per_behavior: int | None
    """J_i when every behaviour has as many sensors, else None."""
    observed: np.ndarray
    """(J, N, N, N): d_e·P_e, the structure P of each F_ij event times its degree of
    observability d_e (1 where not given)."""
    unobserved: np.ndarray | None
    """(J, N, N, N): (1 − d_e)·I; None (and the next) when no F_ij has degrees."""
    unobserved_paths: np.ndarray | None
    """(J, N, N, N): (1 − d_e)·R_e, R_e where P_e's paths lead (unobservable(P_e) > 0)."""
    memberships: _PiecewiseTable | None
    """All f_ij^e, or None: then they are called one by one."""
    behavior_patterns: np.ndarray
    """(M, N, N, N): the structure of each F_i."""
    L: np.ndarray | None
    """(J + M, E, N, N): every L (once per event), zero where an automaton has none;
    None if none has."""
    W: np.ndarray | None
    """(J + M, N, N): every W, zero where an automaton has none; None if none has."""
    sensor_has_L: tuple
    """J bools: which F_ij have an L (the observability of the others is None)."""
    sensor_has_W: tuple
    behaviors_have_L: bool
    """Whether every F_i has an L (else Decision.observability is None)."""
    behaviors_have_W: bool
    priorities: np.ndarray
    first_event: np.ndarray
    """(N,) bool, True for event 1 only: the deactivating events (eq. 4.14–4.15)."""
    levels: np.ndarray
    """(N,): the activity level of each state, for β (eq. 4.16)."""


def _stack(behaviors) -> _Stacked | None:
    """The constant arrays of a modulator, or None when :func:`_decide_float` does not apply.

    It does not apply to exact models (sympy d_e, L or W) nor to models with
    an F_ij whose number of events E differs from N (every model of the thesis
    has E = N); both take :func:`_decide_general`.
    """
    sensors = tuple(f for b in behaviors for f in b.sensors)
    automata = [*sensors, *behaviors]
    if any(x is not None and x.dtype == object
           for x in [*(f.degrees for f in sensors), *(g.L for g in automata),
                     *(g.W for g in automata)]):
        return None
    n = behaviors[0].n_states
    if any(f.structure.shape[0] != n for f in sensors):
        return None
    counts = [len(b.sensors) for b in behaviors]
    ends = np.cumsum(counts).tolist()
    patterns = np.stack([f.structure for f in sensors]).astype(float)
    paths = (unobservable(patterns) > 0).astype(float)
    degrees = np.stack([np.ones(n) if f.degrees is None else f.degrees for f in sensors])
    d = degrees[..., None, None]
    weighted = any(f.degrees is not None for f in sensors)
    L = _stack_optional([g.L for g in automata])
    return _Stacked(
        sensors=sensors,
        slices=tuple(slice(a, b) for a, b in zip([0, *ends], ends, strict=False)),
        per_behavior=counts[0] if len(set(counts)) == 1 else None,
        observed=d * patterns,
        unobserved=(1 - d) * np.eye(n) if weighted else None,
        unobserved_paths=(1 - d) * paths if weighted else None,
        memberships=_piecewise_table(sensors),
        behavior_patterns=np.stack([b.structure for b in behaviors]).astype(float),
        L=None if L is None else np.repeat(L[:, None], n, axis=1),  # the same for every event
        W=_stack_optional([g.W for g in automata]),
        sensor_has_L=tuple(f.L is not None for f in sensors),
        sensor_has_W=tuple(f.W is not None for f in sensors),
        behaviors_have_L=all(b.L is not None for b in behaviors),
        behaviors_have_W=all(b.W is not None for b in behaviors),
        priorities=np.array([b.priority for b in behaviors]),
        first_event=np.arange(n) == 0,
        levels=np.ones(1) if n == 1 else np.arange(n) / (n - 1),  # as defuzzify()
    )


def _stack_optional(matrices):
    """Stack N×N matrices, zeros for the missing (None) ones; None if all are missing."""
    present = [m for m in matrices if m is not None]
    if not present:
        return None
    zero = np.zeros_like(present[0])
    return np.stack([zero if m is None else m for m in matrices])


def _piecewise_table(sensors) -> _PiecewiseTable | None:
    """The membership functions of all F_ij as one table, or None.

    None unless every function is a PiecewiseLinear whose segments have finite
    slopes (breakpoints less than ~1e-308 apart do not): the functions are then
    called one by one.
    """
    mfs = [f.mfs for f in sensors]
    if not all(type(mf) is PiecewiseLinear for row in mfs for mf in row):
        return None
    # the breakpoints as PiecewiseLinear.__call__ converts them for np.interp
    points = [[(np.asarray(mf.xs, float), np.asarray(mf.ys, float)) for mf in row]
              for row in mfs]
    shape = (len(mfs), len(mfs[0]), 1 + max(len(x) for row in points for x, _ in row))
    edges, starts = np.full(shape, np.inf), np.zeros(shape)
    heights, slopes = np.zeros(shape), np.zeros(shape)
    with np.errstate(over="ignore"):
        for j, row in enumerate(points):
            for e, (x, y) in enumerate(row):
                k = len(x)
                edges[j, e, :k + 1] = -np.inf, *x
                starts[j, e, :k + 1] = x[0], *x
                heights[j, e, :k + 1] = y[0], *y
                slopes[j, e, 1:k] = (y[1:] - y[:-1]) / (x[1:] - x[:-1])
    if not np.isfinite(slopes).all():
        return None
    before = np.arange(shape[0] * shape[1]).reshape(shape[:2]) * shape[2] - 1
    return _PiecewiseTable(edges, starts, heights, slopes, before)


def _interp(table: _PiecewiseTable, z):
    """f_ij^e(z_j) for every sensor j and event e: ``np.interp`` on each row of ``table``.

    In segment s a reading takes ``slopes[s] · (z − starts[s]) + heights[s]``,
    np.interp's arithmetic: the line between two breakpoints, their value on
    a breakpoint, and the end value beyond the ends (where the slope is 0; a
    reading so far out that z − x overflows gives NaN, see the caller).
    """
    z = z[:, None]                                                     # (J, 1)
    at = table.before + (table.edges <= z[..., None]).sum(axis=-1)     # (J, E): the segments
    slope, start, height = (table.slopes.take(at), table.starts.take(at),
                            table.heights.take(at))
    return slope * (z - start) + height


def _float_states(modulator, state, readings, floats=False):
    """The states of all F_ij and F_i, stacked (J + M, N), if :func:`_decide_float` applies.

    It applies to a float model (see :func:`_stack`), float states in [0, 1]
    (as :func:`initial_state` and :func:`decide` make them) and readings that
    are not sympy numbers (``floats``: all are known to be floats). Otherwise
    this returns None and :func:`_decide_general` runs, which also handles
    states out of range as it always did.
    """
    if (getattr(modulator, "_stacked", None) is None
            or not (_is_float(state.behaviors) and all(map(_is_float, state.sensors)))
            or (not floats and any(isinstance(v, sympy.Basic) for z in readings for v in z))):
        return None
    states = np.concatenate([*state.sensors, state.behaviors])
    return states if 0 <= states.min() and states.max() <= 1 else None  # NaN fails too


def _is_float(a):
    return isinstance(a, np.ndarray) and a.dtype == np.float64


def _sensor_possibilities(stacked: _Stacked, readings):
    """(J, E): f_ij^e(z_ij) of eq. 4.11 for every F_ij, checked as event_matrices() does."""
    z = [v for zi in readings for v in zi]
    if stacked.memberships is not None:
        poss = _interp(stacked.memberships, np.array(z, dtype=float))
        if 0 <= poss.min() and poss.max() <= 1:  # NaN fails, as may rounding by a hair
            return poss
    # one by one, as _decide_general() does: this also reports values out of [0, 1]
    return np.stack([fuzzy_array(_memberships(f.mfs, zj), "possibilities", ndim=1)
                     for f, zj in zip(stacked.sensors, z, strict=True)])


def _ratio(num, den):
    """num / den (broadcast), 0 where den = 0, for den ≥ 0: the zero-safe divisions of
    normalize(), defuzzify() and observability(), with the same numbers."""
    if den.all():
        return num / den
    return np.divide(num, den, out=np.zeros_like(num), where=den != 0)


def _normalize(states):
    """:func:`~fdes_theory.automaton.normalize` of float states ≥ 0: the same numbers."""
    return _ratio(states, states.max(axis=-1, keepdims=True))


def _sensor_events(stacked: _Stacked, poss):
    """(J, E, N, N): the events of every F_ij (eq. 4.11–4.12), observability-weighted (eq. 4.8).

    An event with possibility c and pattern P is α = c·P. Its max-min powers
    only ever pick c or 0, so its unobservable form (eq. 4.6) is ᾱ = I ∪ c·R,
    with R where P's paths lead, and eq. 4.8's d·α ∪ (1 − d)·ᾱ is
    c·(d·P) ∪ (1 − d)·I ∪ c·((1 − d)·R): observable_events() with ᾱ in closed
    form and the constant factors multiplied once, exactly (P and R are 0 or 1).
    """
    c = poss[..., None, None]
    if stacked.unobserved is None:
        return c * stacked.observed
    return fuzzy_or(c * stacked.observed, stacked.unobserved, c * stacked.unobserved_paths)


def _decide_float(modulator: Modulator, states, readings, angles) -> Decision:
    """:func:`decide` on checked float input: :func:`_decide_general` batched.

    ``states`` stacks the states of all F_ij and then all F_i (from
    :func:`_float_states`). Shapes: J sensor FDESs F_ij in all (behaviour by
    behaviour), M behaviours F_i, N states and N events each.
    """
    c: _Stacked = modulator._stacked
    crisp = crisp_possibilities if modulator.crisp else (lambda p: p)
    j, m, n = len(c.sensors), len(c.slices), states.shape[1]

    # 1. Prediction. Every F_ij steps on the events of its reading (eq. 4.11, 4.8, 4.4);
    # the same max-product takes every F_i through its patterns P: its events are
    # possibilities times P, and s ∘ (c·P) = c·(s ∘ P) exactly, so s_i ∘ P serves both
    # its prediction and its execution.
    events = _sensor_events(c, crisp(_sensor_possibilities(c, readings)))  # (J, N, N, N)
    steps = max_product(states[:, None, :], np.concatenate([events, c.behavior_patterns]))
    per_event_ij, reach_i = steps[:j], steps[j:]                       # (J, N, N), (M, N, N)
    next_ij = per_event_ij.max(axis=1)                                 # (J, N), eq. 4.5
    outputs = _normalize(next_ij) if modulator.normalize else next_ij
    # ... their outputs combine into the events of F_i (eq. 4.13; the same sums either way) ...
    if c.per_behavior is not None:
        gamma = combine_outputs(outputs.reshape(m, c.per_behavior, n), modulator.combine)
    else:
        gamma = np.stack([combine_outputs(outputs[sl], modulator.combine) for sl in c.slices])
    # ... and every F_i predicts its next state.
    own = crisp(gamma)                                                 # (M, N), eq. 4.17
    predicted = (own[:, :, None] * reach_i).max(axis=1)                # (M, N)

    # 2. Control: the Arbiter; the F_i outside [B̂] get deactivating events (eq. 4.14–4.15).
    winner, coop = _arbitrate(predicted, c.priorities, angles, modulator.delta,
                              modulator.cooperate)
    deactivating = np.where(c.first_event, predicted.max(axis=1, keepdims=True),
                            predicted.min(axis=1, keepdims=True))
    chosen = np.where(coop[:, None], own, deactivating)                # (M, N)

    # 3. Action execution.
    per_event_i = chosen[:, :, None] * reach_i                         # (M, N, N)
    executed = per_event_i.max(axis=1)                                 # (M, N)
    kept = _normalize(executed) if modulator.normalize else executed
    beta = _ratio((executed * c.levels).sum(axis=-1), executed.sum(axis=-1))  # eq. 4.16
    if not modulator.cooperate:
        beta = np.where(np.arange(m) == winner, beta, 0 * beta)

    # Observability and controllability (eq. 4.9, 4.10) of all J + M automata at once:
    # every F_ij on its step, every F_i on its executed step.
    obs_ij, ctl_ij, obs, ctl = [None] * j, [None] * j, None, None
    if c.L is not None:
        x = np.concatenate([per_event_ij, per_event_i])                # (J + M, N, N)
        num = max_product_form(x, c.L, x).sum(axis=-1)                 # Σ_e x∘L∘xᵀ
        den = np.square(x.max(axis=-1)).sum(axis=-1)                   # Σ_e x∘1∘xᵀ, exactly
        o = 1 - _ratio(num, den)                                       # O = 1 where den = 0
        obs_ij = [v if has else None for v, has in zip(o[:j], c.sensor_has_L, strict=True)]
        obs = o[j:] if c.behaviors_have_L else None
    if c.W is not None:
        x = 1 - max_product_form(states, c.W, np.concatenate([next_ij, kept]))
        ctl_ij = [v if has else None for v, has in zip(x[:j], c.sensor_has_W, strict=True)]
        ctl = x[j:] if c.behaviors_have_W else None

    sensors = tuple(outputs[sl] for sl in c.slices)
    return Decision(ModulatorState(sensors, kept), sensors, gamma, predicted, int(winner),
                    coop, executed, beta, obs, ctl,
                    tuple(obs_ij[sl] for sl in c.slices), tuple(ctl_ij[sl] for sl in c.slices))


def operation_count(modulator: Modulator, *, formula: bool = False) -> int:
    """Elementary operations of one decision cycle (§4.4.1).

    Counts E·N² multiply-and-compare operations per FDES step, for every F_ij
    once and every F_i twice (prediction and action execution), as the thesis
    does; with equal E = N this is exactly (2M + J)·N³. ``formula=True``
    returns the thesis's closed form instead.

    Examples
    --------
    >>> from fdes_theory.textbook import example_modulator
    >>> operation_count(example_modulator()), operation_count(example_modulator(), formula=True)
    (324, 324)
    """
    _check_modulator(modulator)
    bs = modulator.behaviors
    n = bs[0].n_states
    if formula:
        m, j = len(bs), sum(len(b.sensors) for b in bs)
        return (2 * m + j) * n**3
    per_step = [f.structure.shape[0] * n**2 for b in bs for f in b.sensors]
    return sum(per_step) + sum(2 * b.structure.shape[0] * n**2 for b in bs)


@dataclass(frozen=True)
class DecisionTree:
    """Multilevel behavioural decomposition (§4.4.2, Example 6, Fig. 4.5).

    A task is a sequence of children executed in order; each child is either a
    modulator (a group of primitive behaviours) or another ``DecisionTree``.
    A child is finished once its discrete event (``done[k]``, such as
    ``"object-anchored"``) has occurred. :meth:`active` returns the path to
    the one modulator that runs in this decision cycle.

    Examples
    --------
    >>> tree = DecisionTree("navigation-and-pulling", ("anchoring", "navigate-to-goal"),
    ...                     ("A", "B"), ("object-anchored", "at-goal"))
    >>> tree.active(set())
    (('navigation-and-pulling', 'anchoring'), 'A')
    >>> tree.active({"object-anchored"})
    (('navigation-and-pulling', 'navigate-to-goal'), 'B')
    >>> tree.active({"object-anchored", "at-goal"}) is None
    True
    """

    name: str
    labels: tuple
    children: tuple
    done: tuple

    def __post_init__(self):
        if not (len(self.labels) == len(self.children) == len(self.done)) or not self.labels:
            raise FDESValueError("labels, children, done: expected the same number (≥ 1) of "
                                 f"each, got {len(self.labels)}, {len(self.children)}, "
                                 f"{len(self.done)}")

    def active(self, occurred):
        """``((task, …, behaviour), modulator)`` for the first unfinished child, or None."""
        occurred = set(occurred)
        for label, child, event in zip(self.labels, self.children, self.done, strict=True):
            if event in occurred:
                continue
            if isinstance(child, DecisionTree):
                sub = child.active(occurred)
                if sub is None:
                    continue
                return (self.name, *sub[0]), sub[1]
            return (self.name, label), child
        return None


from . import fastpath  # noqa: E402  (it builds on the classes above)
