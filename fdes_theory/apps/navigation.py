"""Chapter 5: FDES-based coordination of three navigation behaviours (§5.2–5.5).

The behaviours are go-to-target B1 (towards the second nearest subgoal),
route-follow B2 (towards the nearest subgoal) and avoid-obstacle B3 (along the
obstacle, normal to the repulsive force), with priorities B1 < B2 < B3
(§4.5.1: the behaviour that models dynamic change ranks highest). Everything
here is a pure function of the robot's situation; the episode loop lives in
:mod:`fdes_theory.apps.nav_episode`.

The membership functions of Fig. 5.4 are lost. :data:`CH5` holds the one
parameter set used for every case of the chapter, chosen from the text's
constraints and never from the FDES row of Table 5.1: each input range is
divided equally into low / medium / high (§4.5.5); f₁₁'s low peak is §6.4's
30-pixel (600 mm) obstacle threshold and its high peak the distance the
unmodulated robot keeps in the open Case I of Table 5.1 (2.4 m); f₁₂ spans
0 to the subgoal spacing (D₂ − D₁ cannot exceed it); neighbouring sets cross
at λ = 0.2, the overlap that the printed L of §5.3 implies through eq. 4.18
(0.5 · (1 − λ) = 0.4). The readings the text leaves open are named options
of :class:`NavParams` (see its docstring); the register of choices
(:mod:`fdes_theory.choices`, "Chapter 5") holds every value with its reasons.

A note on scale: the rescaling of the state vectors (``rescale``) is not a
presentation detail. Eq. 4.13 averages the F_ij outputs of a behaviour, so
rescaling each F_ij on its own changes the weights of that mean, and with them
β, O and the Arbiter's choice.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .. import packed
from ..behavior import (
    Behavior,
    Modulator,
    SensorFDES,
    _behavior_forms,
    _packed_memory,
    _packed_state,
    arbitration,
    decide,
    des,
    initial_state,
)
from ..errors import FDESValueError
from ..membership import partition
from ..structure import reach_structure

__all__ = [
    "CH5",
    "COORDINATORS",
    "NavParams",
    "Schemas",
    "coordinator",
    "detected",
    "engine_options",
    "inputs",
    "modulator",
    "nearest_reading",
    "reading_distances",
    "schemas",
    "velocity_command",
    "wrap",
]

COORDINATORS = ("unmodulated", "des", "arbitration", "fdes")


SUBGOAL_PICKS = ("nearest", "route")
OBSTACLE_ORIGINS = ("robot", "transducer")
SUBGOAL_RADII = ("growing", "fixed")


@dataclass(frozen=True)
class NavParams:
    """Chapter 5's parameters: the printed ones (§5.3, §5.5), the readings and the choices.

    Every field is registered with its alternatives, the thesis text on each side and the
    reasons in :mod:`fdes_theory.choices` (section "Chapter 5"); this class only holds the
    defaults. Fields, by kind:

    printed
        ``initial_state``, ``degrees`` (d_e), ``delta_deg`` (δ), ``L``, ``W`` (§5.3);
        ``kappa``, ``v_max_mm_s``, ``t_p_s`` (§5.5).
    readings the text fixes (the alternative is the earlier misreading, kept to compare)
        ``subgoal_pick``: "nearest" — V₂ to the geometrically nearest remaining subgoal,
        V₁ to the second nearest (§5.2); "route" — the next two in route order.
        ``obstacle_origin``: "robot" — z₁₁ measured from the robot's position (x_r, y_r) as
        eq. 3.3 does; "transducer" — the raw range from the sonar on the body's edge.
    open readings (engine options of :class:`~fdes_theory.behavior.Modulator`)
        ``carry``: which F_i vector the next cycle starts from, "executed" or "predicted";
        ``rescale``: "per_sensor", "per_behavior" or "none"; ``step1_ties``: "lower" or
        "higher"; the project-wide readings by default (:func:`engine_options`).
    Fig. 5.4 (lost), chosen from the text's constraints (never from the FDES row)
        ``obstacle_mm``: the peaks of f₁₁'s low and high sets, divided equally (§4.5.5):
        600 mm (§6.4's 30 px obstacle threshold) and 2400 mm (Table 5.1's unmodulated
        D_obs in the open Case I, the distance the robot cruises at); ``subgoal_gap_mm``:
        0 to the subgoal spacing (D₂ − D₁ never exceeds the distance between the two
        subgoals); ``angle_deg``: 0–180° equally divided (90° in the middle, as eq. 3.8
        asks of Chapter 3's angle sets); ``overlap`` λ = 0.2, which the printed
        l₁₂ = 0.4 gives through eq. 4.18.
    the episode
        ``subgoal_radius``: "growing" (§5.8: the Table 5.1 runs grew the radius of
        uncertainty with the distance travelled, Fig. 5.17) or "fixed";
        ``subgoal_radius_mm`` the radius at the start; ``radius_slope`` the growth per mm
        travelled (fitted to the lab robot's odometry error, see
        :mod:`fdes_theory.apps.calibration`); ``time_limit_factor``: an episode fails
        after this many times the case's longest successful t_nav in Table 5.1;
        ``detect_mm`` (eq. 3.3's detected set) and ``t_p_min_s``.
    """

    # printed in §5.3
    initial_state: tuple = (0.1, 0.9, 0.1)
    degrees: float = 0.8                     # d_e of every F_ij
    delta_deg: float = 15.0                  # cooperation threshold δ
    L: tuple = ((0, 0.4, 0.8), (0.4, 0, 0.4), (0.8, 0.4, 0))
    W: tuple = ((0, 0, 1), (0, 0, 0), (1, 0, 0))
    # printed in §5.5
    kappa: float = 1.0                       # Ω = κ θ
    v_max_mm_s: float = 180.0                # v = 180 − |Ω|
    t_p_s: float = 0.05                      # decision cycle
    # readings the text fixes (§5.2, eq. 3.3)
    subgoal_pick: str = "nearest"
    obstacle_origin: str = "robot"
    # open readings of §4.4: the engine's options
    carry: str = "predicted"
    rescale: str = "per_behavior"
    step1_ties: str = "lower"
    # Fig. 5.4 (lost): the low and high peaks of each input, divided equally; overlap λ
    obstacle_mm: tuple = (600.0, 2400.0)     # z11 from the robot's position
    subgoal_gap_mm: tuple = (0.0, 1000.0)    # z12 = D2 − D1 ≤ the subgoal spacing
    angle_deg: tuple = (0.0, 180.0)          # z13, z23
    overlap: float = 0.2
    # the episode (§5.8, Table 5.1)
    subgoal_radius: str = "growing"
    subgoal_radius_mm: float = 400.0
    radius_slope: float = 0.015             # calibration.fit_radius_slope(): 1.5 cm per m
    time_limit_factor: float = 2.0
    # chosen: eq. 3.3 sums over the obstacle points "detected" in a cycle; an echo
    # farther than this is not one (inf: every echo shorter than the sonar's range)
    detect_mm: float = float("inf")
    # chosen: a decision cycle is never shorter than one physics step
    t_p_min_s: float = 0.01

    def __post_init__(self):
        for name, allowed in (("subgoal_pick", SUBGOAL_PICKS),
                              ("obstacle_origin", OBSTACLE_ORIGINS),
                              ("subgoal_radius", SUBGOAL_RADII)):
            if getattr(self, name) not in allowed:
                raise FDESValueError(f"{name}: expected one of {', '.join(allowed)}, "
                                     f"got {getattr(self, name)!r}")
        for name in ("subgoal_radius_mm", "time_limit_factor"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not 0 < v < math.inf:
                raise FDESValueError(f"{name}: expected a positive number, got {v!r}")
        if isinstance(self.radius_slope, bool) or not 0 <= self.radius_slope < math.inf:
            raise FDESValueError(f"radius_slope: expected a number ≥ 0, got "
                                 f"{self.radius_slope!r}")


def engine_options(params: NavParams) -> dict:
    """The Modulator keywords for ``params``' open readings of §4.4.

    Examples
    --------
    >>> engine_options(CH5)
    {'carry': 'predicted', 'rescale': 'per_behavior', 'step1_ties': 'lower'}
    """
    return {"carry": params.carry, "rescale": params.rescale, "step1_ties": params.step1_ties}


CH5 = NavParams()


def wrap(angle_deg):
    """An angle (or array) in degrees wrapped to [−180, 180)."""
    return (np.asarray(angle_deg, dtype=float) + 180.0) % 360.0 - 180.0


def membership_sets(params: NavParams = CH5):
    """The three base families of Fig. 5.4: f11 (obstacle distance), f12 (D2 − D1), f13 (angle).

    Each is (low, medium, high) activity for *go-to-target*: f11 rises with the
    obstacle distance, f12 and f13 fall with their inputs (§5.3).
    """
    near_far = partition(*params.obstacle_mm, 3, overlap=params.overlap)
    gap = partition(*params.subgoal_gap_mm, 3, overlap=params.overlap)
    angle = partition(*params.angle_deg, 3, overlap=params.overlap)
    return near_far, gap[::-1], angle[::-1]


def modulator(params: NavParams = CH5) -> Modulator:
    """The FDES coordinator of §5.3 (Fig. 5.2–5.5).

    Every F_ij and F_i has the 3-state structure of Fig. 5.3. The membership
    mappings are the thesis's: f_21 = f_11, f_22^e = f_12^(3−e+1), f_23 = f_13;
    f_31^e = f_11^(3−e+1), f_32^e = f_33^e = f_13^(3−e+1).
    """
    g = reach_structure(3)
    f11, f12, f13 = membership_sets(params)
    rev = lambda f: f[::-1]  # noqa: E731  f^(3−e+1)
    s0, d = params.initial_state, [params.degrees] * 3

    def fdes(mfs):
        return SensorFDES(g, mfs, s0, degrees=d, L=params.L, W=params.W)

    spec = {
        "go-to-target": (1, (f11, f12, f13)),
        "route-follow": (2, (f11, rev(f12), f13)),
        "avoid-obstacle": (3, (rev(f11), rev(f13), rev(f13))),
    }
    behaviors = tuple(Behavior(name, prio, tuple(fdes(m) for m in mfs), g, s0,
                               L=params.L, W=params.W)
                      for name, (prio, mfs) in spec.items())
    return Modulator(behaviors, delta=params.delta_deg, **engine_options(params))


def coordinator(name: str, params: NavParams = CH5):
    """The modulator for one of :data:`COORDINATORS` (None for unmodulated summation);
    built once per (name, parameter set): a Modulator is frozen, episodes share it."""
    if name not in COORDINATORS:
        raise FDESValueError(f"coordinator: expected one of {', '.join(COORDINATORS)}, "
                             f"got {name!r}")
    if name == "unmodulated":
        return None
    try:
        return _coordinator(name, params)
    except TypeError:  # pragma: no cover - a parameter set with unhashable values
        return _coordinator.__wrapped__(name, params)


@functools.lru_cache(maxsize=32)
def _coordinator(name: str, params: NavParams):
    mod = modulator(params)
    return {"fdes": mod, "des": des(mod), "arbitration": arbitration(mod)}[name]


@dataclass(frozen=True)
class Schemas:
    """The three motor schemas of §5.2 as headings in degrees (world frame)."""

    go_to_target: float
    route_follow: float
    avoid_obstacle: float

    @property
    def angles(self) -> np.ndarray:
        return np.array([self.go_to_target, self.route_follow, self.avoid_obstacle])


def schemas(pose, nearest, second, points) -> Schemas:
    """V1, V2, V3 of §5.2 for a robot at ``pose`` = (x, y, θ°) seeing obstacle ``points``.

    V3 is normal to the resultant repulsive force Σ (r − o)/|r − o|³ (eq. 3.3,
    pointing away from the obstacles), on the side of the robot's current
    heading. With no obstacle in view V3 keeps the current heading.

    Examples
    --------
    An obstacle straight ahead: avoid-obstacle turns the robot sideways.

    >>> s = schemas((0, 0, 0), (1000, 0), (2000, 500), np.array([[500.0, 10.0]]))
    >>> round(s.route_follow), round(s.go_to_target, 1), round(abs(s.avoid_obstacle))
    (0, 14.0, 89)
    """
    return Schemas(*_situation(pose, nearest, second, points)[0])


def _situation(pose, nearest, second, points):
    """:func:`schemas` and the distances to the subgoals: ``((∠V1, ∠V2, ∠V3), D1, D2)``
    (D1 to ``nearest``, D2 to ``second``), as Python floats.

    Plain float arithmetic on scalars: distances as √(dx² + dy²) and angles by the C
    library's atan2 (through :mod:`math`), the force of eq. 3.3 summed over the points
    in their order, |r − o|³ as a product. Nothing here goes through numpy's SIMD code,
    whose last bits depend on the CPU.
    """
    x, y, th = pose
    sqrt, atan2, degrees = math.sqrt, math.atan2, math.degrees
    sx, sy = float(second[0]) - x, float(second[1]) - y
    qx, qy = float(nearest[0]) - x, float(nearest[1]) - y
    fx = fy = 0.0
    k = 0
    pts = (points if type(points) is np.ndarray and points.dtype == np.float64
           and points.ndim == 2 else np.asarray(points, dtype=float).reshape(-1, 2))
    for px, py in pts.tolist():
        dx, dy = x - px, y - py
        r = sqrt(dx * dx + dy * dy)
        k += 1
        if r > 0:
            r3 = r * r * r
            fx, fy = fx + dx / r3, fy + dy / r3          # eq. 3.3, pointing away
    d2, d1 = sqrt(sx * sx + sy * sy), sqrt(qx * qx + qy * qy)
    a1, a2 = atan2(sy, sx), atan2(qy, qx)
    if not k:
        v3 = (th + 180.0) % 360.0 - 180.0                # wrap(th)
    else:   # the two normals to the force, wrapped; the one nearer the heading
        away = degrees(atan2(fy, fx))
        n0, n1 = (away + 90.0 + 180.0) % 360.0 - 180.0, (away - 90.0 + 180.0) % 360.0 - 180.0
        e0, e1 = abs((n0 - th + 180.0) % 360.0 - 180.0), abs((n1 - th + 180.0) % 360.0 - 180.0)
        v3 = n1 if e1 < e0 else n0                       # argmin: the first on a tie
    return (degrees(a1), degrees(a2), float(v3)), d1, d2


def reading_distances(robot, ranges) -> np.ndarray:
    """Distance (S,) from the robot's position (x_r, y_r) to where each sonar reading ends.

    Eq. 3.3 and z₁₁ of §5.3 measure D(x_o, y_o) from the robot's position, not
    from the transducer on the body's edge: a reading r of the sonar mounted at
    (m_x, m_y) with axis h (robot frame) ends at (m_x + r cos h, m_y + r sin h),
    whose distance from the centre is what the robot knows of that obstacle
    point. A reading of the sonar's full range (no echo) ends at that range.

    Examples
    --------
    >>> from fdes_theory.sim.robot import RobotSpec
    >>> r = np.full(16, 5000.0); r[4] = 1000.0      # the front sonar at +10°
    >>> round(float(reading_distances(RobotSpec(), r).min()), 1)
    1251.1
    """
    r = np.asarray(ranges, dtype=float).reshape(-1)
    return np.array(_reading_distances(_mount_lists(robot), r))


def _reading_distances(mounts, ranges) -> list:
    """:func:`reading_distances` of a float array, as a list of Python floats: + × and
    √ one number at a time (for sixteen sonars numpy's calls cost more; the same
    correctly rounded operations as :func:`~fdes_theory.sim.geometry.hypot`);
    ``mounts`` is the robot's :func:`_mount_lists`."""
    sqrt, out = math.sqrt, []
    for mx, my, ux, uy, r in zip(*mounts, ranges.tolist()):
        x, y = mx + r * ux, my + r * uy
        out.append(sqrt(x * x + y * y))
    return out


@functools.lru_cache(maxsize=8)
def _mount_lists(robot):
    """:func:`_mount_geometry` as lists of Python floats."""
    return tuple(a.tolist() for a in _mount_geometry(robot))


@functools.lru_cache(maxsize=8)
def _mount_geometry(robot):
    from ..sim.robot import _ray_layout

    m = _ray_layout(robot)[0]
    h = [math.radians(a) for a in m[:, 2].tolist()]          # libm: the same on every CPU
    return m[:, 0], m[:, 1], np.array([math.cos(a) for a in h]), np.array([math.sin(a) for a in h])


def nearest_reading(robot, ranges) -> float:
    """z₁₁ = D_obs(k): the least of :func:`reading_distances`, in mm (§5.3, §5.5)."""
    return float(reading_distances(robot, ranges).min())


def detected(points, pose, params: NavParams = CH5) -> np.ndarray:
    """The obstacle points that count as detected: within ``params.detect_mm`` of ``pose``.

    Examples
    --------
    >>> import dataclasses
    >>> near = dataclasses.replace(CH5, detect_mm=1000.0)
    >>> detected([[500.0, 0.0], [3000.0, 0.0]], (0, 0, 0), near).tolist()
    [[500.0, 0.0]]
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if not np.isfinite(params.detect_mm):
        return pts
    dx, dy = pts[:, 0] - pose[0], pts[:, 1] - pose[1]
    return pts[np.sqrt(dx * dx + dy * dy) <= params.detect_mm]


def inputs(s: Schemas, obstacle_mm: float, d1_mm: float, d2_mm: float):
    """The readings z_ij of §5.3, as ``readings[i][j]`` for B1, B2, B3.

    z11 = z21 = z31 = closest obstacle distance; z12 = z22 = D2 − D1;
    z13 = z32 = |∠V3 − ∠V1|; z23 = z33 = |∠V3 − ∠V2|.
    """
    return _readings((s.go_to_target, s.route_follow, s.avoid_obstacle), obstacle_mm, d1_mm, d2_mm)


def _readings(angles, obstacle_mm, d1_mm, d2_mm):
    """:func:`inputs` from the headings (∠V1, ∠V2, ∠V3), in plain float arithmetic
    (wrap's ``(a + 180) % 360 − 180`` and abs, as numpy does them)."""
    v1, v2, v3 = (float(a) for a in angles)
    z13 = abs((v3 - v1 + 180.0) % 360.0 - 180.0)
    z23 = abs((v3 - v2 + 180.0) % 360.0 - 180.0)
    gap = float(d2_mm - d1_mm)
    return ((obstacle_mm, gap, z13), (obstacle_mm, gap, z23), (obstacle_mm, z13, z23))


def velocity_command(heading_error_deg, oc: float = 1.0, params: NavParams = CH5):
    """The velocity law of §5.5: (v mm/s, Ω deg/s, t_p s) for a heading error θ.

    Ω = O_a C_a κ θ, v = O_a C_a (180 − |Ω|), t_p = O_a C_a · 50 ms (never
    below ``t_p_min_s``). ``oc`` = O_a·C_a is 1 for unmodulated summation.

    Examples
    --------
    >>> velocity_command(30.0, 0.5)
    (82.5, 15.0, 0.025)
    """
    e = (float(heading_error_deg) + 180.0) % 360.0 - 180.0   # wrap(), in Python's float %
    omega = oc * params.kappa * e
    v = oc * max(params.v_max_mm_s - abs(omega), 0.0)
    return v, omega, max(oc * params.t_p_s, params.t_p_min_s)


def start(coord):
    """The initial memory of a coordinator (None for unmodulated summation)."""
    return None if coord is None else initial_state(coord)


def step(coord, memory, angles, readings):
    """One decision on the schemas' headings ``angles`` (∠V1, ∠V2, ∠V3) and the readings
    z_ij: (β, O_a·C_a, new memory, index of B̂); (1, 1, 1), 1, None, −1 unmodulated.

    :func:`~fdes_theory.behavior.decide`'s numbers. Where its packed form runs, without
    making the Decision (an episode reads four of its fields), and the new memory is the
    packed cycle's own array (:func:`memory_state` turns it into a ModulatorState); else
    it is the Decision's ModulatorState. ``memory`` is either."""
    if coord is None:
        return np.ones(3), 1.0, None, -1
    lay = coord._layout
    s = memory if type(memory) is np.ndarray else _packed_memory(coord, memory)
    raw = None if s is None else packed.cycle(lay, s, readings, angles)
    if raw is None:
        d = decide(coord, memory_state(coord, memory), readings, angles)
        return d.beta, _oc(d.observability, d.controllability), d.state, d.winner
    return raw.beta, _oc(*_behavior_forms(lay, raw)), raw.memory, raw.winner


def memory_state(coord, memory):
    """:func:`step`'s memory as a :class:`~fdes_theory.behavior.ModulatorState`."""
    if type(memory) is np.ndarray:
        return _packed_state(coord._layout, memory)
    return memory


def _oc(o, c) -> float:
    """O_a·C_a from a Decision's O_i and C_i: the mean O_i times the mean C_i, as np.mean
    computes them (for three values, ((0 + a0) + a1) + a2 over 3; numpy's sum of so few
    numbers runs in order from 0), in plain floats."""
    if type(o) is np.ndarray and type(c) is np.ndarray and o.shape == c.shape == (3,):
        o0, o1, o2 = o.tolist()
        c0, c1, c2 = c.tolist()
        return (((0.0 + o0) + o1) + o2) / 3 * ((((0.0 + c0) + c1) + c2) / 3)
    return float(np.mean(o) * np.mean(c))


def heading(beta, s: Schemas) -> float:
    """∠V of eq. 5.1, V = Σ β_i V_i with unit vectors V_i, in degrees.

    Examples
    --------
    >>> heading([1.0, 1.0, 0.0], Schemas(0.0, 90.0, 180.0))
    45.0
    """
    return _heading(np.asarray(beta, dtype=float).tolist(), s.angles.tolist())


def _heading(beta, angles) -> float:
    """:func:`heading` for β and the headings (lists of floats), in plain floats:
    ∠Σ β_i (cos θ_i, sin θ_i), the C library's cos, sin and atan2 (through
    :mod:`math`), the sum in order from 0."""
    re = im = 0.0
    cos, sin, radians = math.cos, math.sin, math.radians
    for b, a in zip(beta, angles, strict=True):
        t = radians(a)
        re, im = re + b * cos(t), im + b * sin(t)
    return math.degrees(math.atan2(im, re))
