"""Chapter 6: box pulling coordinated by a two-level FDES decomposition (§6.2–6.3, §6.5).

Six motor schemas V1–V6 (§6.2) feed six behaviours B1–B6 with priorities 1–6
(§6.3). The task *navigation and pulling* is a :class:`~fdes_theory.behavior.DecisionTree`
of two abstract behaviours switched by the discrete event *object-anchored*
(Fig. 6.1): *anchoring* modulates B2–B6 and *navigate-to-goal* modulates B1
and B6, each with its own FDES modulator (Table 6.1). Everything here is a
pure function of what the robot perceives; the episode loop lives in
:mod:`fdes_theory.apps.pull_episode`.

The membership functions of Fig. 6.3 are lost. :data:`CH6` holds the one
parameter set used for every case, chosen by §4.5.5: each input range is
divided equally into low / medium / high with peaks at the ends and in the
middle, and the thresholds of §6.4 are, as the thesis says, peaks of these
functions. Those thresholds are printed in pixels of the thesis's map images;
§5.8 gives their scale (35.1 m ↔ 1755 pix), 20 mm per pixel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..behavior import CARRY, RESCALE, Behavior, DecisionTree, Modulator, SensorFDES, decide
from ..errors import FDESValueError
from ..membership import partition
from ..sim.geometry import hypot
from ..structure import reach_structure

__all__ = [
    "ANCHORING",
    "BEHAVIORS",
    "CH6",
    "NAVIGATE",
    "PIX_MM",
    "PullParams",
    "SEARCH_PAN_DEG",
    "TABLE_6_1",
    "behavior",
    "decomposition",
    "membership_sets",
    "modulator",
    "modulator_readings",
    "readings",
    "schemas",
    "single_level",
    "step",
    "velocity_command",
    "wrap",
]

PIX_MM = 35_100 / 1755          # §5.8: a 35.1 m map is 1755 pix wide, 20 mm per pixel
BEHAVIORS = ("go-to-goal", "anchor-object", "go-to-anchor", "swirl-object", "go-to-object",
             "swirl-obstacle")                     # B1 … B6, priority = index + 1 (§6.3)
ANCHORING, NAVIGATE = "anchoring", "navigate-to-goal"
#: Table 6.1: the behaviours i (1-based) of each abstract behaviour and their inputs j.
TABLE_6_1 = {ANCHORING: {2: (1, 2), 3: (1,), 4: (1, 2), 5: (1,), 6: (1, 2)},
             NAVIGATE: {1: (1,), 6: (1, 2)}}


#: Pan offsets (degrees) tried in turn, around the remembered bearing, while the box is lost.
SEARCH_PAN_DEG = (0.0, 40.0, -40.0, 80.0, -80.0, 120.0, -120.0, 160.0, -160.0)


@dataclass(frozen=True)
class PullParams:
    """Chapter 6's parameters: the printed ones (§6.3–6.5) and the chosen ones.

    Every chosen field is registered with its alternatives, the text it rests
    on and the reason for its value in :mod:`fdes_theory.choices` (section
    "Chapter 6"); the Chapter 6 notebook's parameter table is generated from
    that register.
    """

    # printed in §6.3
    initial_state: tuple = (0.1, 0.9, 0.1)
    delta_deg: float = 15.0                  # cooperation threshold δ
    # printed in §6.5
    kappa: float = 1.0                       # Ω = κ ∠A
    v_max_mm_s: float = 180.0                # v = 180 − |Ω|
    t_anchoring_s: float = 0.25              # T_p while anchoring
    t_anchor_object_s: float = 3.0           # T_p once anchor-object holds the highest activity
    t_navigate_s: float = 0.05               # T_p after anchoring
    robot_mass_kg: float = 32.0              # "The robot is weighed about 32 kg"
    # printed in §6.4 (pix): thresholds = peaks of the membership functions
    near_goal_pix: float = 10.0              # α_goal: z11 ≤ 10;  α_anch: z22 ≤ 10
    near_object_pix: float = 30.0            # α_aobs, α_gobj, α_sobj: 30
    aligned_deg: float = 15.0                # α_ganc, α_anch: < 15°;  α_aobs, α_sobj: ≥ 15°
    # chosen (Fig. 6.3 is lost): the far ends of the ranges, the overlap, d_e
    far_goal_pix: float = 50.0               # z11, z22 range 10–50 pix (200–1000 mm)
    far_object_pix: float = 90.0             # z41, z51, z61 range 30–90 pix (600–1800 mm)
    angle_deg: tuple = (0.0, 30.0)           # z21, z31, z42, z62 range 0–30°, medium at 15°
    overlap: float = 0.2                     # λ, as in Chapter 5
    degrees: float = 0.8                     # d_e of every F_ij, as in Chapter 5
    L: tuple = ((0, 0.4, 0.8), (0.4, 0, 0.4), (0.8, 0.4, 0))   # eq. 4.18 with λ = 0.2
    W: tuple = ((0, 0, 1), (0, 0, 0), (1, 0, 0))
    # chosen: the modulator's reading of the carried-over vector (§4.4, §7.3)
    carry: str = "predicted"
    rescale: str = "per_behavior"            # how the kept states are rescaled (core.rescale)
    # chosen: perception where the thesis is silent
    unseen_align_deg: float = 180.0          # z21 = z31 = z42 while the anchor is not in view
    anchor_memory_s: float = 1.0             # a sighting of the anchor is trusted this long
    search_pan_deg: tuple = SEARCH_PAN_DEG   # camera pans tried while the box is lost; () none
    box_echo_margin_mm: float | None = 150.0  # echoes this near the believed box are the box's
    sonar_rays: int = 3                      # rays per sonar beam (Chapter 5 uses 5): cheaper

    def __post_init__(self):
        for name, allowed in (("carry", CARRY), ("rescale", RESCALE)):
            if getattr(self, name) not in allowed:
                raise FDESValueError(f"{name}: expected one of {', '.join(map(repr, allowed))}, "
                                     f"got {getattr(self, name)!r}")

    @property
    def goal_mm(self) -> tuple[float, float]:
        return self.near_goal_pix * PIX_MM, self.far_goal_pix * PIX_MM

    @property
    def object_mm(self) -> tuple[float, float]:
        return self.near_object_pix * PIX_MM, self.far_object_pix * PIX_MM


CH6 = PullParams()


def wrap(angle_deg):
    """An angle (or array) in degrees wrapped to [−180, 180)."""
    return (np.asarray(angle_deg, dtype=float) + 180.0) % 360.0 - 180.0


def membership_sets(params: PullParams = CH6) -> dict:
    """The membership functions f_ij^e (e = low, medium, high activity) of §6.3.

    Base families (Fig. 6.3 a–c): f11 rises with the subgoal distance, f21
    falls with the angle, f41 falls with the object distance. The others are
    the thesis's mappings: f22^e = f11^(3−e+1), f31 = f21, f42^e = f31^(3−e+1),
    f51^e = f41^(3−e+1), f61 = f41, f62^e = f31^(3−e+1).
    """
    o = params.overlap
    f11 = partition(*params.goal_mm, 3, overlap=o)
    f21 = partition(*params.angle_deg, 3, overlap=o)[::-1]
    f41 = partition(*params.object_mm, 3, overlap=o)[::-1]
    rev = lambda f: f[::-1]  # noqa: E731  f^(3−e+1)
    return {(1, 1): f11, (2, 1): f21, (2, 2): rev(f11), (3, 1): f21, (4, 1): f41,
            (4, 2): rev(f21), (5, 1): rev(f41), (6, 1): f41, (6, 2): rev(f21)}


def behavior(i: int, params: PullParams = CH6) -> Behavior:
    """B_i (1-based) of §6.3 with its inputs z_ij and the structure of Fig. 6.2."""
    if i not in range(1, 7):
        raise FDESValueError(f"i: expected a behaviour 1…6, got {i!r}")
    g = reach_structure(3)
    mfs = membership_sets(params)
    s0 = params.initial_state
    js = sorted(j for (k, j) in mfs if k == i)
    sensors = tuple(SensorFDES(g, mfs[(i, j)], s0, degrees=[params.degrees] * 3,
                               L=params.L, W=params.W) for j in js)
    return Behavior(BEHAVIORS[i - 1], i, sensors, g, s0, L=params.L, W=params.W)


def modulator(task: str, params: PullParams = CH6) -> Modulator:
    """The FDES modulator of one abstract behaviour (Table 6.1, Fig. 6.4)."""
    if task not in TABLE_6_1:
        raise FDESValueError(f"task: expected {ANCHORING!r} or {NAVIGATE!r}, got {task!r}")
    return Modulator(tuple(behavior(i, params) for i in TABLE_6_1[task]),
                     delta=params.delta_deg, carry=params.carry, rescale=params.rescale)


def single_level(params: PullParams = CH6) -> Modulator:
    """All six behaviours under one modulator (the single-level decomposition, Fig. 4.6)."""
    return Modulator(tuple(behavior(i, params) for i in range(1, 7)), delta=params.delta_deg,
                     carry=params.carry, rescale=params.rescale)


def decomposition(params: PullParams = CH6) -> DecisionTree:
    """Fig. 6.1: navigation-and-pulling = anchoring, then navigate-to-goal.

    Examples
    --------
    >>> tree = decomposition()
    >>> path, mod = tree.active(set())
    >>> path, [b.name for b in mod.behaviors][:2]
    (('navigation-and-pulling', 'anchoring'), ['anchor-object', 'go-to-anchor'])
    >>> tree.active({"object-anchored"})[0]
    ('navigation-and-pulling', 'navigate-to-goal')
    """
    return DecisionTree("navigation-and-pulling", (ANCHORING, NAVIGATE),
                        (modulator(ANCHORING, params), modulator(NAVIGATE, params)),
                        ("object-anchored", "at-goal"))


def _heading(frm, to) -> float:
    d = np.asarray(to, float) - np.asarray(frm, float)
    return math.degrees(math.atan2(float(d[1]), float(d[0])))


def _closer(candidates, reference) -> float:
    c = np.asarray(candidates, float)
    return float(c[np.argmin(np.abs(wrap(c - reference)))])


def schemas(pose, subgoal, box_xy, anchor_xy, obstacle_points, *, anchored: bool):
    """V1–V6 of §6.2 as world-frame headings (degrees), and the repulsion's direction.

    ``anchor_xy`` is None when the anchor is not in view. V4 is normal to V5
    on the side of the anchor (of the robot's heading when the anchor is not
    visible); V6 is normal to the resultant repulsive force Σ (r − o)/|r − o|³
    on the side of the object (of the subgoal once anchored). Returns
    ``(angles (6,), force_deg or None)``.

    Examples
    --------
    The anchor ahead and to the left of the box: swirl-object turns left.

    >>> v, f = schemas((0, 0, 0), (0, 1000), (1000, 0), (800, 200), np.zeros((0, 2)),
    ...                anchored=False)
    >>> v.round(1).tolist(), f
    ([90.0, 14.0, 14.0, 90.0, 0.0, 0.0], None)
    """
    x, y, th = pose
    v1 = _heading((x, y), subgoal)
    v5 = _heading((x, y), box_xy)
    v3 = v5 if anchor_xy is None else _heading((x, y), anchor_xy)
    v4 = _closer(wrap([v5 + 90.0, v5 - 90.0]), th if anchor_xy is None else v3)
    pts = np.asarray(obstacle_points, dtype=float).reshape(-1, 2)
    d = np.array([x, y]) - pts
    r = hypot(d[:, 0], d[:, 1]) if len(pts) else np.zeros(0)
    keep = r > 0
    force = None
    target = v1 if anchored else v5
    v6 = float(wrap(th))
    if keep.any():
        rk = r[keep]
        f = (d[keep] / (rk * rk * rk)[:, None]).sum(axis=0)   # |r − o|³ by products
        force = math.degrees(math.atan2(float(f[1]), float(f[0])))
        v6 = _closer(wrap([force + 90.0, force - 90.0]), target)
    return np.array([v1, v3, v3, v4, v5, v6]), force


def readings(angles, force_deg, *, subgoal_mm, anchor_mm, object_mm, obstacle_mm,
             anchor_seen: bool, anchored: bool, unseen_align_deg: float = 180.0) -> dict:
    """The inputs z_ij of §6.3 as a dict keyed (i, j).

    z11 subgoal distance; z21 = z31 = z42 = |∠V3 − ∠V5| (``unseen_align_deg``,
    :attr:`PullParams.unseen_align_deg`, when the anchor is not in view: §6.3
    defines no V3 then); z22 anchor distance; z41 = z51 object distance; z61
    nearest obstacle; z62 = |∠V5 − force| (∠V1 once anchored), where the
    thesis's ∠V6 + 90° is the direction of the repulsive force (0 with no
    obstacle in view).

    Examples
    --------
    >>> z = readings([0, 10, 10, 90, 0, 0], None, subgoal_mm=1, anchor_mm=2, object_mm=3,
    ...              obstacle_mm=4, anchor_seen=False, anchored=False)
    >>> z[(2, 1)], z[(3, 1)], z[(4, 2)]
    (180.0, 180.0, 180.0)
    """
    v = np.asarray(angles, float)
    align = float(abs(wrap(v[2] - v[4]))) if anchor_seen else float(unseen_align_deg)
    target = v[0] if anchored else v[4]
    z62 = 0.0 if force_deg is None else float(abs(wrap(target - force_deg)))
    return {(1, 1): float(subgoal_mm), (2, 1): align, (2, 2): float(anchor_mm),
            (3, 1): align, (4, 1): float(object_mm), (4, 2): align, (5, 1): float(object_mm),
            (6, 1): float(obstacle_mm), (6, 2): z62}


def modulator_readings(mod: Modulator, z: dict):
    """``readings[i][j]`` for :func:`~fdes_theory.behavior.decide` from a :func:`readings` dict."""
    out = []
    for b in mod.behaviors:
        i = b.priority
        out.append([z[(i, j)] for j in range(1, len(b.sensors) + 1)])
    return out


def step(mod: Modulator, memory, z: dict, angles):
    """One decision of an abstract behaviour's modulator: (β over B1…B6, Decision)."""
    idx = [b.priority - 1 for b in mod.behaviors]
    d = decide(mod, memory, modulator_readings(mod, z), [float(angles[k]) for k in idx])
    beta = np.zeros(6)
    beta[idx] = d.beta
    return beta, d


def velocity_command(heading_error_deg, params: PullParams = CH6) -> tuple[float, float]:
    """§6.5: (v mm/s, Ω deg/s) with Ω = κ ∠A and v = 180 − |Ω|.

    Examples
    --------
    >>> velocity_command(-30.0)
    (150.0, -30.0)
    """
    omega = params.kappa * float(wrap(heading_error_deg))
    return max(params.v_max_mm_s - abs(omega), 0.0), omega
