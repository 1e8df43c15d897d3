"""Behaviours, the Arbiter and the FDES behaviour modulator (§4.2–4.4).

One decision cycle (Fig. 4.4) is the pure function :func:`decide`. It is
*defined* by this module's reference cycle, written as §4.4 reads, behaviour
by behaviour and sensor by sensor, for exact (sympy) and float input alike:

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
:func:`arbitration`. The readings the thesis leaves open are options of
:class:`Modulator`: ``combine`` (eq. 4.13), ``carry`` (which F_i vector the
next cycle starts from), ``rescale`` (how the kept states are rescaled) and
``step1_ties`` (exact ties in Step 1).

Two forms compute the cycle, with the same numbers to the last bit:

- the **reference** (``decide(..., form="reference")``), in this module: every
  input, exact or float; it defines the cycle;
- the **packed** fast form of :mod:`fdes_theory.packed` for float models: all
  J + M automata of a modulator stepped at once on one packed layout, compiled
  by numba (:mod:`fdes_theory._packed_kernel`) where it is installed and
  ``FDES_NUMBA`` is not ``0``, in numpy calls otherwise. It covers every model
  shape (it pads unequal sensor counts and event counts, and calls membership
  functions other than PiecewiseLinear one by one); :func:`decide` takes it
  for float input and runs the reference for anything else.

The tests check the packed form against the reference bit for bit.
"""

from __future__ import annotations

import functools
import inspect
import math
import warnings
from dataclasses import KW_ONLY, dataclass, field, fields, replace

import numpy as np

from . import packed
from .algebra import max_product, max_product_form
from .automaton import _one_minus_ratio, controllability, normalize, observable_events
from .errors import (
    FDESTypeError,
    FDESUnderflowError,
    FDESValueError,
    boolean,
    choice,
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
    "ModulatorState",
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

CARRY = ("executed", "predicted")
RESCALE = ("per_sensor", "per_behavior", "none")
STEP1_TIES = ("lower", "higher")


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
    carry : {"executed", "predicted"}, keyword-only
        Which F_i vector the next cycle starts from. ``"predicted"`` (the
        default): the Prediction-stage ṡ_i. The notation list indexes ṡ_i(k)
        and ṡ_ij(k) by decision cycle and defines s̃̇_i only as the vector
        produced by Σ̃_i; §4.4 and §7.3 say the recalculated s̃̇_i are used to
        generate the modulating factors β_i; §7.3's lookup table stores the
        output states ṡ_i(k − 1) and ṡ_ij(k − 1) to start the next frame.
        ``"executed"``: the Action-execution state ṡ̃_i, after the Arbiter's
        events (the supervisory-control reading: the events that occur are
        Σ̃_i). The F_ij always carry their outputs ṡ_ij. O and C describe the
        Action-execution step either way.
    rescale : {"per_sensor", "per_behavior", "none"}, keyword-only
        How the state vectors are rescaled after each cycle; the thesis is
        silent. Without rescaling the max-product multiplies possibilities
        below 1 at every cycle, and F_i's events take their possibilities from
        the already shrinking F_ij states, so the states decay and, within a
        few dozen to a few hundred cycles, underflow.

        - ``"per_sensor"``: every F_ij output ṡ_ij is
          divided by its own largest component before eq. 4.13 combines them,
          and every kept F_i state by its own (an all-zero vector stays zero).
        - ``"per_behavior"`` (the default): all F_ij outputs of one behaviour
          are divided by one common factor, their joint maximum, so that
          eq. 4.13 sees the outputs in the same relative scales as the
          unrescaled algebra; the kept F_i state by its own maximum. This is
          the thesis's algebra wherever its quantities do not depend on scale.
        - ``"none"``: the thesis's algebra literally. When a vector of a
          behaviour (an output ṡ_ij, ṡ_i or ṡ̃_i) is non-zero but its largest
          component falls below 2⁻⁵¹¹ (≈ 1.5·10⁻¹⁵⁴, where its squares in
          eq. 4.9 and its products with another such number leave the normal
          range of floats), :func:`decide` raises
          :class:`~fdes_theory.errors.FDESUnderflowError` naming the
          behaviour, rather than let it become zero silently. Use
          ``"per_behavior"``, which equals ``"none"`` up to a positive factor
          per automaton (exactly so in exact arithmetic, up to rounding in
          floats), or exact (sympy) input, which never underflows. (A vector
          could still jump to exactly zero in one cycle only if every term of
          its max-product had a factor below 2⁻⁵¹¹: a possibility, a degree
          of observability, or a component far below its vector's maximum.)

        What does and does not depend on the scale: β (eq. 4.16), Step 1's
        argmax and O (eq. 4.9) of an automaton are invariant to a positive
        factor on that automaton's states, and so are the crisp events of
        Remark 1. But the eq. 4.13 mean adds the F_ij outputs of one behaviour,
        so rescaling each F_ij by its own factor (``"per_sensor"``) changes the
        relative weights in γ_i, hence ṡ_i, the Arbiter's choice, ṡ̃_i and β;
        ``"per_behavior"`` and ``"none"`` give the same γ_i up to one factor,
        and the same choices. ``combine="max"`` is affected in the same way.
        C (eq. 4.10) is not scale-invariant at all: it is computed on the
        kept, rescaled state vectors (for F_i: ṡ̃_i rescaled as it would be
        kept; for F_ij: the output before rescaling).
    step1_ties : {"lower", "higher"}, keyword-only
        Step 1 groups each behaviour by the state where its predicted vector
        is largest; on an exact tie between states, ``"lower"`` (the default)
        takes the lower state, ``"higher"`` the higher one.
    normalize : bool, keyword-only, deprecated
        The former flag: ``True`` is ``rescale="per_sensor"``, ``False`` is
        ``rescale="none"`` (which now raises on underflow instead of letting
        the states decay to zero silently); given, it decides ``rescale``. It
        warns, and is not a field:
        ``Modulator.normalize`` reads ``rescale != "none"``, also warning.

    Notes
    -----
    A modulator is immutable: it packs the constant arrays of its F_ij and
    F_i once, when it is built, for the packed form of :func:`decide` (so
    arrays changed in place afterwards are not seen; build a new one).

    Examples
    --------
    >>> from dataclasses import replace
    >>> from fdes_theory.textbook import example_modulator
    >>> mod = replace(example_modulator(), carry="predicted", rescale="per_behavior")
    >>> mod.carry, mod.rescale, mod.step1_ties
    ('predicted', 'per_behavior', 'lower')
    >>> replace(mod, carry="kept")
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: carry: expected 'executed' or 'predicted', got 'kept'
    """

    behaviors: tuple
    delta: object = 0.0
    combine: str = "mean"
    crisp: bool = False
    cooperate: bool = True
    _: KW_ONLY
    carry: str = "predicted"
    rescale: str = "per_behavior"
    step1_ties: str = "lower"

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
        choice(self.combine, "combine", ("mean", "max"))
        boolean(self.crisp, "crisp")
        boolean(self.cooperate, "cooperate")
        choice(self.carry, "carry", CARRY)
        choice(self.rescale, "rescale", RESCALE)
        choice(self.step1_ties, "step1_ties", STEP1_TIES)
        object.__setattr__(self, "behaviors", bs)
        object.__setattr__(self, "delta", _delta(self.delta, len(bs)))
        object.__setattr__(self, "_layout", packed.layout(  # not a field: no repr, no ==
            bs, self.delta, crisp=self.crisp, combine=self.combine, cooperate=self.cooperate,
            carry=self.carry, rescale=self.rescale, step1_ties=self.step1_ties))

    @property
    def priorities(self) -> np.ndarray:
        return np.array([b.priority for b in self.behaviors])


def _with_normalize(init):
    """The dataclass's ``__init__``, also taking the deprecated ``normalize`` keyword (not a
    field, so that ``dataclasses.replace`` never passes it back)."""

    @functools.wraps(init)
    def __init__(self, *args, normalize=None, **kwargs):
        if normalize is not None:   # it decides rescale (dataclasses.replace passes both)
            boolean(normalize, "normalize")
            mapped = "per_sensor" if normalize else "none"
            warnings.warn(f"Modulator(normalize={normalize!r}) is deprecated: use "
                          f"rescale={mapped!r}", DeprecationWarning, stacklevel=2)
            kwargs["rescale"] = mapped
        init(self, *args, **kwargs)

    # pragma: no mutate start (these lines run once, at import, when mutmut has selected no
    # mutant, so their mutants cannot be told apart by any test run; test_modulator checks the
    # signature they make)
    sig = inspect.signature(init)
    __init__.__signature__ = sig.replace(parameters=[
        *sig.parameters.values(),
        inspect.Parameter("normalize", inspect.Parameter.KEYWORD_ONLY, default=None)])
    # pragma: no mutate end
    return __init__


def _normalize_flag(self) -> bool:
    """Deprecated: ``rescale != "none"`` (see :class:`Modulator`)."""
    warnings.warn("Modulator.normalize is deprecated: read Modulator.rescale",
                  DeprecationWarning, stacklevel=2)
    return self.rescale != "none"


Modulator.__init__ = _with_normalize(Modulator.__init__)
Modulator.normalize = property(_normalize_flag)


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


def _in_order_sum(x, axis: int = -1):
    """The sum along ``axis`` in index order, ((x₀ + x₁) + x₂) + …: numpy's own order for
    up to seven terms, and the packed form's for any number (numpy adds eight or more
    pairwise along a contiguous axis)."""
    k = x.shape[axis]
    if k <= 7:
        return x.sum(axis=axis)
    parts = np.moveaxis(x, axis, 0)
    total = parts[0] + parts[1]
    for part in parts[2:]:
        total = total + part
    return total


def combine_outputs(outputs, how: str = "mean"):
    """γ_i from the F_ij outputs (eq. 4.13): element-wise mean (default) or max over j.

    The mean adds the outputs in the order of j, then divides by J_i.

    Examples
    --------
    Example 4 (§4.3.3):

    >>> combine_outputs(np.array([[0.09, 0.3, 0.42], [0.08, 0.72, 0.1]])).round(6)
    array([0.085, 0.51 , 0.26 ])
    """
    return outputs.max(axis=-2) if how == "max" else _in_order_sum(outputs, -2) / outputs.shape[-2]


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


def arbitrate(predicted, priorities, angles, delta=0.0, *, cooperate=True, step1_ties="lower"):
    """Steps 1–4 of the Arbiter: the winner B̂ and the mask of its cooperative behaviours.

    Step 1 puts each behaviour in the state where its predicted vector is
    largest (an exact tie: the lower state, or with ``step1_ties="higher"``
    the higher one). Step 2 takes the highest such state, Step 3 the
    highest-priority behaviour in it, Step 4 every behaviour whose action angle
    lies within δ of the winner's (angles compared on the circle, so 359° and
    1° are 2° apart).

    Examples
    --------
    Example 5 (§4.4):

    >>> s = np.array([[0.12, 0.35, 0.42], [0.1, 0.2, 0.6], [0.25, 0.72, 0.1]])
    >>> win, coop = arbitrate(s, [1, 2, 3], [25, 65, 60], 5)
    >>> int(win), coop.tolist()
    (1, [False, True, True])

    A tie in Step 1: B₃'s prediction is as large in states 2 and 3.

    >>> s[2] = [0.1, 0.72, 0.72]
    >>> int(arbitrate(s, [1, 2, 3], [25, 65, 60], 5)[0])
    1
    >>> int(arbitrate(s, [1, 2, 3], [25, 65, 60], 5, step1_ties="higher")[0])
    2
    """
    predicted = fuzzy_array(predicted, "predicted", ndim=2)
    m = predicted.shape[0]
    what = f"{m} distinct priorities"
    prios = real_array(priorities, "priorities", what)
    if prios.shape != (m,) or len(set(prios.tolist())) != m:
        raise FDESValueError(f"priorities: expected {what}, got {np.asarray(priorities).tolist()}")
    return _arbitrate(predicted, prios, _angles(angles, m), _delta(delta, m),
                      boolean(cooperate, "cooperate"),
                      choice(step1_ties, "step1_ties", STEP1_TIES) == "higher")


def _levels(predicted, higher: bool) -> list:
    """Step 1: the state where each row of ``predicted`` is largest (ties: the lower
    state, or the higher one)."""
    if higher:
        n = predicted.shape[-1]
        return (n - 1 - predicted[..., ::-1].argmax(axis=-1)).tolist()
    return predicted.argmax(axis=-1).tolist()


def _arbitrate(predicted, prios, angles, delta, cooperate, higher=False):
    """arbitrate() on checked input."""
    # A handful of behaviours: plain Python on short lists, with numpy's float arithmetic.
    level = _levels(predicted, higher)                                 # Step 1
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

    ``β = Σ_n μ_n (n − 1)/(N − 1) / Σ_n μ_n``, both sums taken in the order of
    n. An all-zero state gives β = 0 (no activity); with N = 1 the single
    state counts as full activity, so a non-zero state gives β = 1.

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
    total = _in_order_sum(state)
    levels = np.ones(1) if n == 1 else np.arange(n) / (n - 1)
    if state.dtype == object:
        levels = np.array([_exact_level(k, n) for k in range(n)], dtype=object)
    weighted = _in_order_sum(state * levels)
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
    """The memory after the cycle (feed it to the next :func:`decide`): the F_ij outputs
    and, per ``Modulator.carry``, ṡ̃_i or ṡ_i, rescaled per ``Modulator.rescale``."""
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
    """C_i of each F_i on its executed step, ṡ̃_i rescaled as it would be kept (None
    without W)."""
    sensor_observability: tuple | None = field(default=None)
    sensor_controllability: tuple | None = field(default=None)


def _check_inputs(modulator, state, readings) -> ModulatorState:
    """decide()'s modulator, state and readings (short lists: checked one by one); the
    state with its vectors as arrays (nested lists are taken as the arrays they spell)."""
    _check_modulator(modulator)
    bs = modulator.behaviors
    m, n = len(bs), bs[0].n_states
    if not isinstance(state, ModulatorState):
        raise FDESTypeError(f"state: expected a ModulatorState (from initial_state or the "
                            f"previous Decision), got {type(state).__name__}")
    want = [(len(b.sensors), n) for b in bs]
    got = [np.shape(s) for s in state.sensors] if is_sequence(state.sensors) else None
    if got != want or np.shape(state.behaviors) != (m, n):
        raise FDESValueError(f"state: expected the state of this modulator (sensor states of "
                             f"shapes {want}, behaviour states {(m, n)}), got {got} and "
                             f"{np.shape(state.behaviors)}")
    checked = ModulatorState(tuple(fuzzy_array(s, f"state.sensors[{i}]")
                                   for i, s in enumerate(state.sensors)),
                             fuzzy_array(state.behaviors, "state.behaviors"))
    if not (isinstance(readings, list | tuple) or is_sequence(readings)):
        raise FDESTypeError(f"readings: expected one list per behaviour ({m}), "
                            f"got {type(readings).__name__}")
    if len(readings) != m:
        raise FDESValueError(f"readings: expected one list per behaviour ({m}), "
                             f"got {len(readings)}")
    for i, (b, z) in enumerate(zip(bs, readings, strict=True)):
        if _finite_floats(z, len(b.sensors)):
            continue  # the common case, checked without the general helpers
        if not is_sequence(z) or len(z) != len(b.sensors) or any(map(is_sequence, z)):
            raise FDESValueError(f"readings[{i}]: expected {len(b.sensors)} readings for "
                                 f"{b.name!r}, got {z!r}")
        for j, v in enumerate(z):
            real_number(v, f"readings[{i}][{j}]", "a finite reading")
    return checked


def _finite_floats(z, k):
    """True if ``z`` is a list or tuple of ``k`` finite floats (numpy floats included)."""
    return (isinstance(z, list | tuple) and len(z) == k
            and all(isinstance(v, float) and math.isfinite(v) for v in z))


def decide(modulator: Modulator, state: ModulatorState, readings, angles, *,
           form: str = "auto") -> Decision:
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
    form : {"auto", "reference"}, keyword-only
        ``"auto"`` runs float models, states and readings in the packed form
        of :mod:`fdes_theory.packed` and everything else (exact input, input
        that needs checking) in the reference cycle; ``"reference"`` always
        runs the reference. Both give the same numbers.

    Raises
    ------
    FDESUnderflowError
        With ``rescale="none"``, when a vector of a behaviour nears underflow
        (see :class:`Modulator`).

    Examples
    --------
    >>> from fdes_theory.textbook import example_modulator
    >>> mod = example_modulator()
    >>> d = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    >>> d.winner, d.beta.round(3).tolist()
    (2, [0.452, 0.452, 0.547])
    >>> r = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90], form="reference")
    >>> bool((r.beta == d.beta).all())
    True
    """
    if form == "auto":
        s = _packed_memory(modulator, state)
        raw = None if s is None else packed.cycle(modulator._layout, s, readings, angles)
        if raw is not None:
            return _packed_decision(modulator._layout, raw)
    elif form != "reference":
        choice(form, "form", ("auto", "reference"))
    state = _check_inputs(modulator, state, readings)
    return _reference_cycle(modulator, state, readings,
                            _angles(angles, len(modulator.behaviors)))


_pack = packed.pack


def _packed_memory(modulator, state):
    """``state`` as the packed (N, A) array of ``modulator``'s fast form (no copy if it is
    a packed cycle's memory), or None: an exact model, or not plainly a float state of
    this modulator (the range [0, 1] is left to :func:`~fdes_theory.packed.cycle`)."""
    lay = modulator.__dict__.get("_layout") if type(modulator) is Modulator else None
    if lay is None or type(state) is not ModulatorState:
        return None
    return _pack(state.sensors, state.behaviors, lay, state.__dict__.get("_packed"), check=False)


# --- The reference cycle ------------------------------------------------------------------


def _sensor_step(sensor: SensorFDES, state, z, crisp: bool):
    """F_ij on its reading: the per-event next states ṡ^e (E, N) and ṡ_ij (N,).

    f_ij^e(z_ij) (eq. 4.11; crisp under Remark 1), the events α_ij^e, weighted by
    d_e when given (eq. 4.6–4.8), and the max-product step (eq. 4.4–4.5).
    """
    poss = _memberships(sensor.mfs, z)
    if crisp:
        poss = crisp_possibilities(poss)
    events = event_matrices(sensor.structure, poss)
    if sensor.degrees is not None:
        events = observable_events(events, sensor.degrees)
    per_event = max_product(state[None, :], events)
    return per_event, per_event.max(axis=0)


def _behavior_events(b: Behavior, gamma, crisp: bool):
    """The events α_i^e of F_i from γ_i (eq. 4.12); under Remark 1 only the most possible
    event fires, with possibility 1 (eq. 4.17)."""
    if crisp:
        gamma = crisp_possibilities(gamma)
    return event_matrices(b.structure, gamma)


def _rescale_outputs(outputs, how: str):
    """The F_ij outputs ṡ_ij (J_i, N) of one behaviour as F_i receives and keeps them
    (``Modulator.rescale``): each by its own largest component, all by their joint
    largest component, or as they are. Zero stays zero; exact stays exact."""
    if how == "per_sensor":
        return normalize(outputs)
    if how == "per_behavior":
        return normalize(outputs.reshape(1, -1)).reshape(outputs.shape)
    return outputs


def _observability(per_event, L):
    """O of eq. 4.9 from the per-event next states (E, N), the sums taken in the order of
    the events (as :func:`~fdes_theory.automaton.observability`, which lets numpy add)."""
    num = _in_order_sum(max_product_form(per_event, L, per_event))
    den = _in_order_sum(max_product_form(per_event, np.ones_like(L), per_event))
    return _one_minus_ratio(num, den)


def _check_underflow(modulator, outputs, predicted, executed):
    """``rescale="none"``: raise if a vector of a behaviour is non-zero but below
    :data:`fdes_theory.packed.UNDERFLOW` (exact input never underflows)."""
    for i, b in enumerate(modulator.behaviors):
        for what, x in (("an output ṡ_ij of its sensors", outputs[i]),
                        ("its prediction ṡ_i", predicted[i]),
                        ("its executed state ṡ̃_i", executed[i])):
            if x.dtype == object:
                continue
            top = x.max(axis=-1)
            if ((top > 0) & (top < packed.UNDERFLOW)).any():
                raise FDESUnderflowError(
                    f"rescale='none': behaviour {b.name!r} (behaviors[{i}]) has decayed to "
                    f"{float(top[top > 0].min()):.3g} in {what}, below 2**-511, where the "
                    f"thesis's unrescaled algebra underflows in floating point; use "
                    f"rescale='per_behavior', which equals 'none' up to a positive factor per "
                    f"automaton (the same beta, O and Arbiter's choices), or exact input")


def _reference_cycle(modulator: Modulator, state, readings, angles) -> Decision:
    """One decision cycle as §4.4 describes it, behaviour by behaviour, on checked input.

    Works for every input, exact (sympy) as well as float; it defines :func:`decide`,
    whose packed form (:mod:`fdes_theory.packed`) gives the same numbers.
    """
    mod, bs = modulator, modulator.behaviors

    # 1. Prediction: the desired models of the FDESs estimate ṡ_i from Z_i (Fig. 4.4).
    sensor_steps, outputs, gamma, own, predicted = [], [], [], [], []
    for b, s_ij, z_i, s_i in zip(bs, state.sensors, readings, state.behaviors, strict=True):
        steps = [_sensor_step(f, s, z, mod.crisp)                      # eq. 4.11, 4.8, 4.5
                 for f, s, z in zip(b.sensors, s_ij, z_i, strict=True)]
        out = _rescale_outputs(np.stack([nxt for _, nxt in steps]), mod.rescale)
        g = combine_outputs(out, mod.combine)                          # eq. 4.13
        events = _behavior_events(b, g, mod.crisp)                     # eq. 4.12 (4.17)
        sensor_steps.append(steps)
        outputs.append(out)
        gamma.append(g)
        own.append(events)
        predicted.append(max_product(s_i, events).max(axis=0))         # ṡ_i (eq. 4.4–4.5)
    gamma, predicted = np.stack(gamma), np.stack(predicted)

    # 2. Control: the Arbiter. Steps 1–4 find B̂ and [B̂]; Step 5 keeps the events of
    # [B̂] (Theorem 1) and gives the others deactivating events (eq. 4.14–4.15).
    winner, coop = _arbitrate(predicted, mod.priorities, angles, mod.delta, mod.cooperate,
                              mod.step1_ties == "higher")
    chosen = [own[i] if coop[i] else deactivating_events(b.structure, predicted[i])
              for i, b in enumerate(bs)]

    # 3. Action execution: F_i steps on Σ̃_i from the same s_i; ṡ̃_i gives β_i (eq. 4.16).
    per_event = [max_product(s_i[None, :], ev)
                 for s_i, ev in zip(state.behaviors, chosen, strict=True)]
    executed = np.stack([pe.max(axis=0) for pe in per_event])
    beta = defuzzify(executed)
    if not mod.cooperate:                                              # Remark 2
        beta = np.where(np.arange(len(beta)) == winner, beta, 0 * beta)

    # What the next cycle starts from (Modulator.carry, Modulator.rescale).
    if mod.rescale == "none":
        raw = [np.stack([nxt for _, nxt in steps]) for steps in sensor_steps]
        _check_underflow(mod, raw, predicted, executed)
        scaled = executed
        kept = predicted if mod.carry == "predicted" else executed
    else:
        scaled = normalize(executed)
        kept = normalize(predicted) if mod.carry == "predicted" else scaled

    # O (eq. 4.9) of every F_ij on its step and of every F_i on its executed step; C
    # (eq. 4.10) of every F_ij on its output before rescaling, of every F_i on ṡ̃_i
    # rescaled as it would be kept.
    sens_obs = tuple([None if f.L is None else _observability(pe, f.L)
                      for f, (pe, _) in zip(b.sensors, steps, strict=True)]
                     for b, steps in zip(bs, sensor_steps, strict=True))
    sens_ctl = tuple([None if f.W is None else controllability(s, nxt, f.W)
                      for f, s, (_, nxt) in zip(b.sensors, s_ij, steps, strict=True)]
                     for b, s_ij, steps in zip(bs, state.sensors, sensor_steps, strict=True))
    obs = (None if any(b.L is None for b in bs) else
           np.stack([_observability(pe, b.L) for pe, b in zip(per_event, bs, strict=True)]))
    ctl = (None if any(b.W is None for b in bs) else
           np.stack([controllability(s, x, b.W)
                     for s, x, b in zip(state.behaviors, scaled, bs, strict=True)]))
    outputs = tuple(outputs)
    return Decision(ModulatorState(outputs, kept), outputs, gamma, predicted, int(winner),
                    coop, executed, beta, obs, ctl, sens_obs, sens_ctl)


# --- The packed form's results as a Decision ------------------------------------------------


def _packed_state(lay: packed.Layout, new) -> ModulatorState:
    """The memory of a packed cycle as a ModulatorState of views of the packed (N, A)
    array ``new``, so that the next cycle reads it without copying."""
    n, m, per = lay.n, lay.m, lay.per
    j = m * per
    views = new[:, :j].reshape(n, per, m).transpose(2, 1, 0)        # (M, per, N)
    sensors = (tuple(views) if lay.equal_counts
               else tuple(v[:k] for v, k in zip(views, lay.counts, strict=True)))
    memory = _new(ModulatorState, (sensors, new[:, j:].T))
    memory.__dict__["_packed"] = (new, lay.key)
    return memory


def _behavior_forms(lay: packed.Layout, raw: packed.Raw):
    """(O_i, C_i) of the behaviours from a packed cycle, as Decision.observability and
    Decision.controllability (None where some behaviour has no L, or no W)."""
    j, o, c = lay.m * lay.per, raw.observability, raw.controllability
    return (None if o is None or not lay.behaviors_have_L else o[j:],
            None if c is None or not lay.behaviors_have_W else c[j:])


def _packed_decision(lay: packed.Layout, raw: packed.Raw) -> Decision:
    """The Decision of a packed cycle; its memory is :func:`_packed_state`."""
    counts = lay.counts
    memory = _packed_state(lay, raw.memory)
    o, c = raw.observability, raw.controllability
    return _new(Decision, (
        memory, memory.sensors, raw.gamma.T, raw.predicted.T, raw.winner, raw.cooperative,
        raw.executed.T, raw.beta, *_behavior_forms(lay, raw),
        _nones(counts) if o is None else _per_behavior(list(o), lay.has_L, lay),
        _nones(counts) if c is None else _per_behavior(list(c), lay.has_W, lay)))


_FIELDS = {cls: tuple(f.name for f in fields(cls)) for cls in (Decision, ModulatorState)}


def _new(cls, values):
    """``cls(*values)`` for these frozen dataclasses (no __post_init__), without the
    per-field ``object.__setattr__`` of a frozen dataclass's __init__."""
    obj = object.__new__(cls)
    obj.__dict__.update(zip(_FIELDS[cls], values, strict=True))
    return obj


def _nones(counts):
    return tuple([None] * k for k in counts)


def _per_behavior(values, has, lay: packed.Layout):
    """The sensors' ``values`` (sensor-major columns) per behaviour, None where the
    automaton has no L (or W)."""
    if has is True:
        return lay.by_behavior(values)
    return tuple([values[c] if h else None for c, h in zip(cols, flags, strict=True)]
                 for cols, flags in zip(lay.sensor_columns, has, strict=True))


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
