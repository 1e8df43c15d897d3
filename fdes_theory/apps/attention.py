"""Chapter 7: a biased-competition model of visual attention with FDES (§7.2–7.4).

Every object in view is a behaviour B_i = (A_i, Z_i, F_i) (§7.2): its action
points the camera at it, its six features z_i1 … z_i6 (§7.4.1) drive six
5-state sensor FDESs F_ij whose outputs F_i combines into the stimulus
strength. The Arbiter (§4.4, δ = 0) picks the object to attend among those the
top-down bias favours: working memory (a user's feature or location cue) over
long-term memory (an ART2 network whose novelty bias favours objects it has
not learned) over none (bottom-up saliency alone). The pan and tilt commands
are the weighted action of eq. 7.1–7.2 scaled by O_a·C_a (eq. 7.3–7.4).

:data:`CH7` holds the one parameter set of the chapter: the printed values
(L, W, the default state, δ, FV, the image size) and the chosen ones (the lost
membership functions of Fig. 7.6, ART2's constants, tracking and cue
tolerances), used for all three experiments.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..algebra import max_product
from ..art2 import ART2, ART2Params
from ..automaton import controllability, normalize, observability
from ..behavior import (
    CARRY,
    RESCALE,
    arbitrate,
    combine_outputs,
    deactivating_events,
    defuzzify,
)
from ..errors import FDESTypeError, FDESUnderflowError, FDESValueError, boolean, count, real_array
from ..membership import memberships, partition
from ..sim.camera import Camera, CameraSpec, SceneObject
from ..sim.geometry import hypot
from ..structure import (
    event_matrices,
    inconsistency_matrix,
    patterns,
    reach_structure,
    undesired_transitions,
)
from ..vision import Detection, detect

__all__ = [
    "CH7",
    "PRINTED_L",
    "PRINTED_W",
    "AttentionParams",
    "AttentionSystem",
    "Cue",
    "CycleRecord",
    "Experiment",
    "ExperimentRun",
    "cue_levels",
    "experiment",
    "inconsistency",
    "membership_functions",
    "name_at",
    "run_experiment",
    "saliency",
    "sensor_structures",
]

# §7.4.2, printed: L_i1 (= L_ij = L_i) and W_i1 … W_i5 (W_i2 = W_i1, W_i6 = W_i = W_i5).
PRINTED_L = ((0, 0.125, 0.375, 0.65625, 0.9375),
             (0.125, 0, 0.125, 0.375, 0.65625),
             (0.375, 0.125, 0, 0.125, 0.375),
             (0.65625, 0.375, 0.125, 0, 0.125),
             (0.9375, 0.65625, 0.375, 0.125, 0))
_W1 = ((0, 0, 0, 0, 0), (0, 0, 0, 0, 0), (1, 0, 0, 0, 0), (1, 1, 0, 0, 0), (1, 1, 1, 0, 0))
_W3 = ((0, 0, 0, 0, 1), (0, 0, 0, 0, 0), (1, 0, 0, 0, 0), (1, 1, 0, 0, 0), (1, 1, 1, 0, 0))
_W4 = ((0, 0, 0, 1, 1), (0, 0, 0, 0, 1), (1, 0, 0, 0, 0), (1, 1, 0, 0, 0), (1, 1, 1, 0, 0))
_W5 = ((0, 0, 1, 1, 1), (0, 0, 0, 1, 1), (1, 0, 0, 0, 1), (1, 1, 0, 0, 0), (1, 1, 1, 0, 0))
PRINTED_W = {"F_i1": _W1, "F_i2": _W1, "F_i3": _W3, "F_i4": _W4, "F_i5": _W5, "F_i6": _W5,
             "F_i": _W5}


@dataclass(frozen=True)
class AttentionParams:
    """Chapter 7's parameters: printed (§7.4.2, §7.4.3) and chosen (Fig. 7.6 is lost)."""

    # printed in §7.4.2
    n_states: int = 5
    up: tuple = (4, 4, 3, 2, 1, 1)        # Fig. 7.5: how far one step may rise, F_i1 … F_i6
    up_overall: int = 1                   # F_i: Fig. 7.5(d)
    down: int = 1                         # every structure falls by one state at most
    reversed_features: tuple = (2,)       # f_i3^(5−e+1) = f_i1^e: hue counts inversely
    default_state: tuple = (0.9, 0.1, 0.1, 0.1, 0.1)   # printed with six entries (errata)
    delta_deg: float = 0.0
    fov_deg: float = 63.0
    width_px: int = 320
    height_px: int = 240
    # printed in §7.4.3: each new object is learned 2N = 10 times (§7.3 says N)
    learn_cycles: int = 10
    # chosen: Fig. 7.6 is lost; every f_ij^e = f_i1^e (§7.4.2) splits [0, 1] into five
    # equal triangles crossing at λ = 0.5, the overlap the printed L implies (eq. 4.18–4.19)
    feature_range: tuple = (0.0, 1.0)
    overlap: float = 0.5
    # chosen: perception, memory and biases
    threshold: float = 0.75               # RGB background threshold (fraction of 255)
    min_area_px: int = 60                 # smaller components are noise
    track_gate: float = 0.25              # largest feature distance of a tracked match
    cue_cycles: int = 10                  # how long a working-memory cue is held
    # chosen: readings of §7.3 the text leaves open (registered in fdes_theory.choices)
    carry: str = "predicted"              # which F_i state the lookup table keeps
    rescale: str = "per_behavior"         # how kept states are rescaled (as Modulator.rescale)
    cue_match: str = "nearest"            # "nearest": the best match only; "similar": all close
    cue_feature_radius: float = 0.25      # "similar": feature distance of a cued object
    cue_location_radius_deg: float = 10.0  # "similar": angular distance of a cued object
    novel_until: str = "learned"          # novel until learned learn_cycles times, or "seen"
    clear_on_empty: bool = True           # an empty frame empties the lookup table
    art2: ART2Params = field(default_factory=ART2Params)
    camera: CameraSpec = field(default_factory=CameraSpec)
    # chosen: the scenes of §7.4.3 (Fig. 7.7–7.11 are lost)
    exp2_yellow_deg: tuple = (10.0, 7.0)  # experiment 2's yellow object (w, h): exp. 3's card
    exp3_onsets: tuple = (22, 44)         # cycles at which the yellow card, the green book appear

    def __post_init__(self):
        for name, allowed in (("carry", CARRY), ("rescale", RESCALE),
                              ("cue_match", ("nearest", "similar")),
                              ("novel_until", ("learned", "seen"))):
            if getattr(self, name) not in allowed:
                raise FDESValueError(f"{name}: expected one of {', '.join(map(repr, allowed))}, "
                                     f"got {getattr(self, name)!r}")
        boolean(self.clear_on_empty, "clear_on_empty")
        if not isinstance(self.art2, ART2Params):
            raise FDESTypeError(f"art2: expected an ART2Params, got {type(self.art2).__name__}")
        on = self.exp3_onsets
        if (not isinstance(on, tuple) or len(on) != 2
                or not all(isinstance(k, int) and not isinstance(k, bool) for k in on)
                or not 0 < on[0] < on[1]):
            raise FDESValueError(f"exp3_onsets: expected two cycles 0 < a < b, got {on!r}")


CH7 = AttentionParams()


def sensor_structures(params: AttentionParams = CH7):
    """The structures of F_i1 … F_i6 and F_i (Fig. 7.5) as networkx graphs."""
    n = params.n_states
    sens = tuple(reach_structure(n, down=params.down, up=u) for u in params.up)
    return sens, reach_structure(n, down=params.down, up=params.up_overall)


def membership_functions(params: AttentionParams = CH7):
    """f_ij^e for j = 1…6 (lowest event first); f_i3 is f_i1 reversed."""
    base = partition(*params.feature_range, params.n_states, overlap=params.overlap)
    return tuple(base[::-1] if j in params.reversed_features else base for j in range(6))


def inconsistency(params: AttentionParams = CH7) -> np.ndarray:
    """L_i1 from eq. 4.18–4.19 with the chosen overlap λ between neighbouring states."""
    return inconsistency_matrix([params.overlap] * (params.n_states - 1))


@dataclass(frozen=True)
class _Model:
    """The constant arrays of one parameter set (stacked once)."""

    sensor_patterns: tuple
    overall_pattern: np.ndarray
    mfs: tuple
    L: np.ndarray
    W: tuple
    W_overall: np.ndarray


def _model(params: AttentionParams) -> _Model:
    sens, overall = sensor_structures(params)
    return _Model(tuple(patterns(g) for g in sens), patterns(overall),
                  membership_functions(params), inconsistency(params),
                  tuple(undesired_transitions(g) for g in sens), undesired_transitions(overall))


def _rescaled(states, rescale: str, what: str):
    """States rescaled as the modulator keeps them (``Modulator.rescale``): ``states`` (K, N)
    are one behaviour's F_ij outputs (or one F_i state, K = 1)."""
    if rescale == "per_sensor":
        return normalize(states)
    top = float(states.max())
    if rescale == "per_behavior":
        return states / top if top > 0 else states
    if 0 < top < _TINY:
        raise FDESUnderflowError(f"{what}: the states fell below 2**-511 with rescale='none'")
    return states


_TINY = math.ldexp(1.0, -511)


def _sensor_steps(model: _Model, sensor_states, z, rescale: str = "per_behavior"):
    """Prediction of one object's six F_ij: kept outputs (6, N), O_ij and C_ij (6,).

    The outputs are rescaled as ``rescale`` says (:class:`AttentionParams`); C_ij is
    measured on the output before rescaling, as the modulator measures it.
    """
    raw, obs, ctl = [], [], []
    for j, (p, mfs) in enumerate(zip(model.sensor_patterns, model.mfs, strict=True)):
        ev = event_matrices(p, memberships(mfs, float(z[j])))
        per_event = max_product(sensor_states[j][None, :], ev)
        nxt = per_event.max(axis=0)
        raw.append(nxt)
        obs.append(float(observability(per_event, model.L)))
        ctl.append(float(controllability(sensor_states[j], nxt, model.W[j])))
    return _rescaled(np.stack(raw), rescale, "F_ij"), np.array(obs), np.array(ctl)


def saliency(feature_vectors, *, cycles: int = 1, params: AttentionParams = CH7) -> np.ndarray:
    """Bottom-up strength β of objects attended alone for ``cycles`` cycles from the default state.

    Each object's F_ij and F_i start in the default state and step with its
    fixed features, its F_i taking its own events (as the attended object
    does); the result is β (eq. 4.16) after the last step, one per object.

    Examples
    --------
    >>> saliency([[0.9, 0.5, 0.0, 0.6, 0.2, 0.5], [0.1, 0.5, 0.9, 0.1, 0.0, 0.1]]).round(3)
    array([0.314, 0.153])
    """
    z = real_array(feature_vectors, "feature_vectors", "rows of six feature values")
    if z.ndim != 2 or z.shape[1] != 6:
        raise FDESValueError(f"feature_vectors: expected rows of six feature values, "
                             f"got shape {z.shape}")
    count(cycles, "cycles", least=1)
    model = _model(params)
    s0 = np.asarray(params.default_state, float)
    out = []
    for zi in z:
        sens, state = np.tile(s0, (6, 1)), s0.copy()
        for _ in range(cycles):
            sens, _, _ = _sensor_steps(model, sens, zi, params.rescale)
            gamma = combine_outputs(sens)
            executed = max_product(state[None, :],
                                   event_matrices(model.overall_pattern, gamma)).max(axis=0)
            beta = float(defuzzify(executed))
            state = _rescaled(executed[None, :], params.rescale, "F_i")[0]
        out.append(beta)
    return np.array(out)


@dataclass(frozen=True)
class Cue:
    """A working-memory cue (§7.3) held from ``start`` for ``params.cue_cycles`` cycles.

    ``kind`` is ``"feature"`` (``value`` = six feature values: the object in
    view nearest to them is favoured) or ``"location"`` (``value`` = a
    direction (azimuth, elevation) in degrees: the object in view nearest to it).
    """

    start: int
    kind: str
    value: tuple
    label: str = ""

    def __post_init__(self):
        if self.kind not in ("feature", "location"):
            raise FDESValueError(f"kind: expected 'feature' or 'location', got {self.kind!r}")
        n = 6 if self.kind == "feature" else 2
        v = real_array(self.value, "value", f"{n} finite numbers")
        if v.shape != (n,):
            raise FDESValueError(f"value: expected {n} numbers for a {self.kind} cue, "
                                 f"got shape {v.shape}")
        count(self.start, "start")


@dataclass(frozen=True)
class CycleRecord:
    """What one decision cycle did (one row of the Fig. 7.8 / 7.10 / 7.12 traces)."""

    cycle: int
    tracks: tuple
    """Track ids of the objects in view (stable across frames while tracked)."""
    attended: int | None
    """Track id of the attended object B̂ (None when nothing is in view)."""
    attended_name: str | None
    """The scene object under the attended object's centroid (for evaluation only)."""
    weight: float
    Oa: float
    Ca: float
    pan_deg: float
    tilt_deg: float
    bias: str
    """Which bias selected the candidates: none, novelty, feature or location."""
    n_categories: int
    n_learned: int
    """How many ART2 categories have been learned ``learn_cycles`` times (after the cycle)."""
    learning: bool
    """True if the LTM learned the attended object in this cycle."""
    camera_pan_deg: float
    camera_tilt_deg: float

    def as_json(self) -> dict:
        """The ``attention --json`` entry of this cycle."""
        return {"attended": self.attended, "weight": self.weight, "Oa": self.Oa, "Ca": self.Ca,
                "pan_deg": self.pan_deg, "tilt_deg": self.tilt_deg}


@dataclass
class _Track:
    track_id: int
    features: np.ndarray
    sensors: np.ndarray      # (6, N)
    state: np.ndarray        # (N,)


class AttentionSystem:
    """The attention model with its memories: the lookup table, the LTM and the learning count.

    Examples
    --------
    >>> from fdes_theory.vision import Detection
    >>> sys_ = AttentionSystem()
    >>> det = Detection(1, (200.0, 100.0), 3000, np.array([0.8, 0.3, 0.02, 0.7, 0.05, 0.3]))
    >>> r = sys_.cycle([det])
    >>> r["attended"], round(r["pan_deg"], 3) > 0
    (0, True)
    """

    def __init__(self, params: AttentionParams = CH7):
        if not isinstance(params, AttentionParams):
            raise FDESTypeError(f"params: expected an AttentionParams, "
                                f"got {type(params).__name__}")
        self.params = params
        self._model = _model(params)
        self.ltm = ART2(6, params.art2)
        self.table: list[_Track] = []
        self._next_id = 0
        self._times: list[int] = []          # how often each ART2 category was learned

    # --- tracking (§7.3's lookup table) -------------------------------------------------
    def _match(self, feats: np.ndarray) -> list[_Track]:
        p = self.params
        s0 = np.asarray(p.default_state, float)
        out: list[_Track | None] = [None] * len(feats)
        if self.table and len(feats):
            stored = np.stack([t.features for t in self.table])
            diff = feats[:, None, :] - stored[None, :, :]
            d = np.sqrt((diff * diff).sum(axis=-1))     # the norm, as np.linalg.norm sums it
            pairs = sorted((float(d[i, k]), i, k) for i in range(d.shape[0])
                           for k in range(d.shape[1]))
            used_i, used_k = set(), set()
            for dist, i, k in pairs:
                if dist > p.track_gate or i in used_i or k in used_k:
                    continue
                t = self.table[k]
                out[i] = _Track(t.track_id, feats[i], t.sensors.copy(), t.state.copy())
                used_i.add(i)
                used_k.add(k)
        for i in range(len(feats)):
            if out[i] is None:
                out[i] = _Track(self._next_id, feats[i], np.tile(s0, (6, 1)), s0.copy())
                self._next_id += 1
        return out

    # --- biases --------------------------------------------------------------------------
    def _novel(self, feats) -> np.ndarray:
        """Which objects are new to the LTM: no category resonates, or (``novel_until``
        "learned") the one that does has been learned fewer than ``learn_cycles`` times."""
        cats = [self.ltm.present(z).category for z in feats]
        need = self.params.learn_cycles if self.params.novel_until == "learned" else 1
        return np.array([c is None or self._times[c] < need for c in cats])

    @property
    def n_learned(self) -> int:
        """How many ART2 categories have been learned ``learn_cycles`` times (whole objects)."""
        return sum(t >= self.params.learn_cycles for t in self._times)

    def _cued(self, values, target, radius) -> np.ndarray:
        """The objects a cue favours: the nearest to ``target`` (``cue_match`` "nearest"),
        or all within ``radius`` of it ("similar"; none if none is)."""
        diff = np.asarray(values, float) - np.asarray(target, float)
        d = np.sqrt((diff * diff).sum(axis=-1))
        return d == d.min() if self.params.cue_match == "nearest" else d <= radius

    def cycle(self, detections, *, camera: tuple = (0.0, 0.0), cue: Cue | None = None) -> dict:
        """One decision cycle on one frame's detections; returns its numbers as a dict.

        ``camera`` is the current (pan, tilt) in degrees (for location cues).
        """
        p, model = self.params, self._model
        dets = tuple(detections)
        for k, d in enumerate(dets):
            if not isinstance(d, Detection):
                raise FDESTypeError(f"detections[{k}]: expected a vision.Detection, "
                                    f"got {type(d).__name__}")
        if not dets:
            if p.clear_on_empty:
                self.table = []
            return {"attended": None, "tracks": (), "weight": 0.0, "Oa": 0.0, "Ca": 0.0,
                    "pan_deg": 0.0, "tilt_deg": 0.0, "bias": "none", "learning": False,
                    "index": None}
        feats = np.stack([d.features for d in dets])
        tracks = self._match(feats)
        cx, cy = (p.width_px - 1) / 2, (p.height_px - 1) / 2
        d_pan = np.array([d.centroid[0] - cx for d in dets])
        d_tilt = np.array([cy - d.centroid[1] for d in dets])
        a_pan = p.fov_deg / p.width_px * d_pan          # ∠A_i,pan = FV/WFV · D_i,pan
        a_tilt = p.fov_deg / p.height_px * d_tilt       # ∠A_i,tilt = FV/HFV · D_i,tilt
        # priority by distance from the image centre: the nearest gets the highest (§7.2)
        order = np.lexsort((np.array([t.track_id for t in tracks]), -hypot(d_pan, d_tilt)))
        prios = np.empty(len(dets), int)
        prios[order] = np.arange(1, len(dets) + 1)
        # Prediction: every F_ij, then F_i
        steps = [_sensor_steps(model, t.sensors, t.features, p.rescale) for t in tracks]
        gamma = np.stack([combine_outputs(out) for out, _, _ in steps])
        states = np.stack([t.state for t in tracks])
        own = event_matrices(model.overall_pattern, gamma)           # (M, E, N, N)
        predicted = np.stack([max_product(s[None, :], ev).max(axis=0)
                              for s, ev in zip(states, own, strict=True)])
        # Top-down bias: working memory overrides long-term memory (§7.3)
        bias, favoured = "none", np.ones(len(dets), bool)
        if cue is not None:
            if cue.kind == "feature":
                cued = self._cued(feats, cue.value, p.cue_feature_radius)
            else:
                az = camera[0] + p.camera.deg_per_px * d_pan
                el = camera[1] + p.camera.deg_per_px * d_tilt
                cued = self._cued(np.stack([az, el], axis=1), cue.value,
                                  p.cue_location_radius_deg)
            if cued.any():
                bias, favoured = cue.kind, cued
        if bias == "none":
            novel = self._novel(feats)
            if novel.any() and not novel.all():
                bias, favoured = "novelty", novel
        cand = np.flatnonzero(favoured)
        w_local, _ = arbitrate(predicted[cand], prios[cand], np.zeros(len(cand)),
                               cooperate=False)
        winner = int(cand[int(w_local)])
        coop = favoured & (np.abs(a_pan - a_pan[winner]) <= p.delta_deg) & \
            (np.abs(a_tilt - a_tilt[winner]) <= p.delta_deg)
        coop[winner] = True
        # Action execution
        executed = np.stack([
            max_product(states[i][None, :],
                        own[i] if coop[i] else
                        deactivating_events(model.overall_pattern, predicted[i])).max(axis=0)
            for i in range(len(dets))])
        beta = defuzzify(executed)
        chosen = predicted if p.carry == "predicted" else executed
        # every F_i by its own largest possibility (rescale "none": as they are)
        kept = _rescaled(chosen, "none", "F_i") if p.rescale == "none" else normalize(chosen)
        o_a = float(np.mean(steps[winner][1]))
        c_a = float(np.mean(steps[winner][2]))
        ang_pan = _weighted_angle(beta, a_pan)        # eq. 7.1
        ang_tilt = _weighted_angle(beta, a_tilt)      # eq. 7.2
        # Long-term memory learns the attended object while it is new (§7.3)
        learned = self._learn(feats[winner])
        self.table = [_Track(t.track_id, t.features, out, s)
                      for t, (out, _, _), s in zip(tracks, steps, kept, strict=True)]
        return {"attended": tracks[winner].track_id, "tracks": tuple(t.track_id for t in tracks),
                "weight": float(beta[winner]), "Oa": o_a, "Ca": c_a,
                "pan_deg": o_a * c_a * ang_pan, "tilt_deg": o_a * c_a * ang_tilt,   # eq. 7.3–7.4
                "bias": bias, "learning": learned, "index": winner}

    def _learn(self, z) -> bool:
        """Learn the attended object while it is new (§7.3); True if it was learned.

        An object is new while the ART2 category it resonates with (or none)
        has been learned fewer than ``learn_cycles`` times; each cycle it is
        attended, its feature vector is learned once more.
        """
        cat = self.ltm.present(z).category
        if cat is not None and self._times[cat] >= self.params.learn_cycles:
            return False
        r = self.ltm.learn(z)
        if r.new:
            self._times.append(0)
        self._times[r.category] += 1
        return True


def _weighted_angle(beta, angles_deg) -> float:
    """∠(Σ β_i A_i) for unit vectors A_i at the given angles (eq. 7.1–7.2), degrees."""
    re = im = 0.0            # Σ β_i (cos, sin)(A_i) in order, by math (no SIMD code)
    for b, a in zip(np.asarray(beta, float).tolist(), np.radians(angles_deg).tolist(),
                    strict=True):
        re, im = re + b * math.cos(a), im + b * math.sin(a)
    return math.degrees(math.atan2(im, re)) if (re != 0.0 or im != 0.0) else 0.0


# --- the experiments of §7.4.3 -------------------------------------------------------------

@dataclass(frozen=True)
class Experiment:
    """One experiment: the objects, the cues, how long it runs, and when the camera resets."""

    number: int
    objects: tuple
    cycles: int
    cues: tuple = ()
    reset_after_learning: bool = False


RED_DISC = SceneObject("red disc", "disc", 13.0, -7.0, 16.0, 16.0, (205, 45, 35))
YELLOW_CARD = SceneObject("yellow card", "box", -14.0, 2.0, 10.0, 7.0, (245, 215, 50))


def experiment(number: int, params: AttentionParams = CH7) -> Experiment:
    """Experiments 1–3 of §7.4.3 (the scene layout is chosen; Fig. 7.7–7.11 are lost).

    1. "A circular red cardboard" alone; after it is learned (2N cycles) the
       camera returns home. 2. "two objects, colored red and yellow": the red
       disc of experiment 1 and the yellow cardboard of experiment 3 (its size
       ``params.exp2_yellow_deg``), the only red and yellow objects the chapter
       names. 3. a red box, then a yellow card on its left, then a green book
       on its right (at the cycles ``params.exp3_onsets``); then a location cue
       for the green book and feature cues for the yellow card and the red box
       (their features as seen in a clean frame at the centre), at the cycles
       §7.4.3 gives (75, 85, 100).
    """
    if number == 1:
        return Experiment(1, (RED_DISC,), 30, reset_after_learning=True)
    if number == 2:
        w, h = params.exp2_yellow_deg
        return Experiment(2, (RED_DISC, replace(YELLOW_CARD, az_deg=-15.0, el_deg=5.0,
                                                 width_deg=w, height_deg=h)), 45)
    if number == 3:
        red = SceneObject("red box", "box", 0.0, -4.0, 14.0, 10.0, (190, 42, 30),
                          texture="stripes", texture_period_deg=2.0, texture_depth=0.12)
        yellow = replace(YELLOW_CARD, appears_at=params.exp3_onsets[0])
        green = SceneObject("green book", "box", 14.0, 3.0, 11.0, 15.0, (40, 135, 60),
                            texture="checker", texture_period_deg=3.0, texture_depth=0.2,
                            appears_at=params.exp3_onsets[1])
        cues = (Cue(75, "location", (green.az_deg, green.el_deg), "green book"),
                Cue(85, "feature", tuple(_clean_features(yellow, params)), "yellow card"),
                Cue(100, "feature", tuple(_clean_features(red, params)), "red box"))
        return Experiment(3, (red, yellow, green), 115, cues)
    raise FDESValueError(f"number: expected an experiment 1, 2 or 3, got {number!r}")


def _clean_features(obj: SceneObject, params: AttentionParams) -> np.ndarray:
    """The features of an object seen alone at the image centre, without noise (a user's cue)."""
    spec = replace(params.camera, noise_sd=0.0, illumination_sd=0.0, glare_probability=0.0)
    centred = replace(obj, az_deg=0.0, el_deg=0.0, appears_at=0)
    frame = Camera(spec).render([centred], np.random.default_rng(0))
    (d,) = detect(frame, threshold=params.threshold, min_area=params.min_area_px)
    return d.features


@dataclass(frozen=True)
class ExperimentRun:
    """The result of one experiment: its records and the frames kept."""

    experiment: Experiment
    seed: int
    records: tuple
    frames: tuple
    """(cycle, RGB frame) pairs for the cycles asked for."""

    def trace(self, key: str) -> np.ndarray:
        return np.array([getattr(r, key) for r in self.records], dtype=float)

    def story(self, start: int = 0) -> list[str]:
        """The cycles (from ``start`` on) where the attended object or the bias changed."""
        out, prev = [], None
        for r in self.records:
            key = (r.attended_name, r.bias)
            if key != prev and r.cycle >= start:
                out.append(f"cycle {r.cycle}: {r.attended_name} ({r.bias}, weight "
                           f"{r.weight:.3f})")
            prev = key
        return out


def cue_levels(weights, start: int, length: int = 10, *, side: int = 3):
    """The attended weight around a cue held from ``start`` for ``length`` cycles:
    ``(before, lowest during, highest during, after)``, before and after the means of
    ``side`` cycles either side (after = before when the run ends with the cue).

    Examples
    --------
    >>> cue_levels([0.5] * 5 + [0.2, 0.4, 0.55, 0.55] + [0.5] * 4, 5, 4)
    (0.5, 0.2, 0.55, 0.5)
    """
    w = np.asarray(weights, float)
    count(start, "start", least=side)
    before = float(w[start - side:start].mean())
    during = w[start:start + length]
    tail = w[start + length:start + length + side]
    after = float(tail.mean()) if len(tail) else before
    return before, float(during.min()), float(during.max()), after


def name_at(objects, cam: Camera, centroid) -> str | None:
    """The scene object seen at a pixel (within 0.75 of its half-size), for evaluation."""
    az, el = cam.direction_of(*centroid)
    best, dist = None, np.inf
    for o in objects:
        d = hypot((az - o.az_deg) / o.width_deg, (el - o.el_deg) / o.height_deg)
        if d < dist:
            best, dist = o.name, d
    return best if dist <= 0.75 else None


def run_experiment(number: int, seed: int, *, params: AttentionParams = CH7,
                   keep_frames=(), cycles: int | None = None,
                   cues: tuple | None = None) -> ExperimentRun:
    """Run experiment 1, 2 or 3 of §7.4.3 with a seeded camera.

    ``keep_frames`` lists the cycles whose frame is returned (``"all"`` for
    every one); ``cycles`` shortens the run; ``cues`` replaces the
    experiment's working-memory cues (a tuple of :class:`Cue`).
    """
    exp = experiment(number, params)
    if cues is not None:
        cues = tuple(cues)
        for k, c in enumerate(cues):
            if not isinstance(c, Cue):
                raise FDESTypeError(f"cues[{k}]: expected a Cue, got {type(c).__name__}")
        exp = replace(exp, cues=cues)
    seed = count(seed, "seed")
    n = exp.cycles if cycles is None else count(cycles, "cycles", least=1)
    rng = np.random.default_rng(seed)
    cam = Camera(params.camera)
    system = AttentionSystem(params)
    records, frames = [], []
    reset_done = False
    for k in range(n):
        visible = [o for o in exp.objects if o.appears_at <= k]
        frame = cam.render(visible, rng)
        if keep_frames == "all" or k in keep_frames:
            frames.append((k, frame))
        dets = detect(frame, threshold=params.threshold, min_area=params.min_area_px)
        cue = next((c for c in exp.cues if c.start <= k < c.start + params.cue_cycles), None)
        r = system.cycle(dets, camera=(cam.pan_deg, cam.tilt_deg), cue=cue)
        name = None if r["index"] is None else name_at(visible, cam, dets[r["index"]].centroid)
        records.append(CycleRecord(k, r["tracks"], r["attended"], name, r["weight"], r["Oa"],
                                   r["Ca"], r["pan_deg"], r["tilt_deg"], r["bias"],
                                   system.ltm.n_categories, system.n_learned, r["learning"],
                                   cam.pan_deg,
                                   cam.tilt_deg))
        cam.move_by(r["pan_deg"], r["tilt_deg"])
        if exp.reset_after_learning and not reset_done and system.n_learned > 0:
            cam.move_to(0.0, 0.0)      # §7.4.3, experiment 1: back home once learned
            reset_done = True
    return ExperimentRun(exp, seed, tuple(records), tuple(frames))

