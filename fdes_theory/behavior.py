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
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .algebra import max_product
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
from .membership import _memberships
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


def _wrap(angle):
    return (angle + 180.0) % 360.0 - 180.0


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
    level = np.argmax(predicted, axis=-1)
    top = level.max()
    candidates = np.flatnonzero(level == top)
    winner = candidates[np.argmax(prios[candidates])]
    m = predicted.shape[0]
    if not cooperate:
        return winner, np.arange(m) == winner
    limit = delta[winner] if delta.ndim == 2 else np.full(m, float(delta))
    coop = np.abs(_wrap(angles - angles[winner])) <= limit + 1e-9
    coop[winner] = True
    return winner, coop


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
    """
    state = np.asarray(state)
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
    beta = np.asarray(beta, dtype=float)
    th = np.radians(np.asarray(angles_deg, dtype=float))
    z = (beta * np.asarray(magnitudes, dtype=float) * np.exp(1j * th)).sum(axis=-1)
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


def _check_inputs(modulator, state, readings):
    """decide()'s modulator, state and readings (short lists: checked one by one)."""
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
    if not is_sequence(readings):
        raise FDESTypeError(f"readings: expected one list per behaviour ({m}), "
                            f"got {type(readings).__name__}")
    if len(readings) != m:
        raise FDESValueError(f"readings: expected one list per behaviour ({m}), "
                             f"got {len(readings)}")
    for i, (b, z) in enumerate(zip(bs, readings, strict=True)):
        if not is_sequence(z) or len(z) != len(b.sensors) or any(map(is_sequence, z)):
            raise FDESValueError(f"readings[{i}]: expected {len(b.sensors)} readings for "
                                 f"{b.name!r}, got {z!r}")
        for j, v in enumerate(z):
            real_number(v, f"readings[{i}][{j}]", "a finite reading")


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

    Examples
    --------
    >>> from fdes_theory.textbook import example_modulator
    >>> mod = example_modulator()
    >>> d = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    >>> d.winner, d.beta.round(3).tolist()
    (2, [0.489, 0.489, 0.502])
    """
    _check_inputs(modulator, state, readings)
    angles = _angles(angles, len(modulator.behaviors))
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
