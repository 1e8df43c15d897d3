"""Chapter 3: motor schemas and their fuzzy context-dependent modulation (§3.2–3.4).

Four motor schemas (unit vectors, eq. 3.1–3.4 and wall-follow) are summed with
weights ``(β_R, β_T, β_O, β_W)`` into ``V`` (eq. 3.5); the robot steers towards
``θ = ∠V``. The weights come from one of the three methods of §3.4.2:

1. :func:`conventional_weights` – the conventional motor schema,
2. :func:`unmodulated_weights` – every weight 1,
3. :func:`fuzzy_weights` – the four max-min-centroid FISs FS_R, FS_T, FS_O,
   FS_W of §3.3.2, whose rule tables come from eq. 3.7–3.10.

Every function takes the robot's situation -- ``position`` (x, y), ``heading``
θ̃, the nearest and second-nearest subgoals and a ``(K, 2)`` array of the
obstacle points sensed this cycle -- and is pure. Units are the thesis's:
millimetres and degrees (angles counter-clockwise from the x axis). Weights
and schemas are always ordered R, T, O, W, as in eq. 3.5.

The membership functions of Fig. 3.10–3.11 are lost; :data:`CH3_PARAMS` holds
the one parameter set this package uses for the whole chapter.

Conventions where the thesis is silent or inconsistent
------------------------------------------------------
* **Repulsion points away from obstacles.** Eq. 3.3 as printed sums
  ``(x_o − x_r, y_o − y_r)/D³``, which points *towards* the obstacles; the text
  calls the forces repulsive and says z₂ᴼ is 180° when the obstacle is in
  front (Fig. 3.8a), which needs ``(x_r − x_o, y_r − y_o)/D³``. We use the
  latter (an erratum).
* **Wall-follow** is the perpendicular of V̂_O with the larger component along
  V̂_R (the safe path, which leads to the target); on a tie the one closer to
  the current heading; on a second tie V̂_O turned counter-clockwise.
* **No obstacle in sight** (K = 0): V_O = V̂_O = V̂_W = 0, the closest-obstacle
  distance reads the sonar range (5 m) and the angles measured from V̂_O read 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Real

import numpy as np

from ..errors import FDESTypeError, FDESValueError, real_array
from ..fis import FIS, infer, rules_fs_o, rules_fs_r, rules_fs_t, rules_fs_w
from ..membership import PiecewiseLinear, partition
from ..sim import _checks
from ..sim.geometry import hypot, libm, wrap_deg

__all__ = [
    "CH3_PARAMS",
    "METHODS",
    "SCHEMAS",
    "Ch3Params",
    "angle_difference",
    "avoid_obstacle",
    "conventional_weights",
    "coordinate",
    "fis_inputs",
    "fuzzy_weights",
    "go_to_target",
    "motor_schemas",
    "obstacle_force",
    "route_follow",
    "unmodulated_weights",
    "wall_follow",
    "wall_side",
]

SCHEMAS = ("R", "T", "O", "W")
"""Order of the schemas and their weights everywhere in this module (eq. 3.5)."""


@dataclass(frozen=True)
class Ch3Params:
    """The membership functions of every FIS input and output of Chapter 3.

    Fig. 3.10–3.11 are lost, so the values are chosen by the guidelines of
    §4.5.5 for a Pioneer 3-AT (≈ 500 mm wide, sonar range 5 m) in the
    9 m × 12 m map of Fig. 3.2. Every range is divided equally into three
    triangles (low / medium / high, shoulders at both ends), since no state is
    to be favoured; neighbours cross at 0.5 (overlap λ = 0.5), so neighbouring
    states act alike. N = 3 everywhere, as in §3.4.1, which makes the rule
    tables need 5 output sets for β_O, β_W and 7 for β_R, β_T.

    Attributes
    ----------
    obstacle_distance
        z₁ᴼ = z₁ᵂ = z₂ᴿ = z₂ᵀ, closest-obstacle distance (Fig. 3.10a):
        ``partition(0, 2000, 3)``, peaks 0 / 1000 / 2000 mm. 2 m is four robot
        widths and more than 10 s of travel at the top speed of 180 mm/s
        (§3.4.2), so anything farther is simply "far" (the right shoulder
        covers the rest of the 5 m sonar range); "medium" at 1 m leaves
        ≈ 750 mm of clearance from the robot's side.
    obstacle_angle
        z₂ᴼ = z₂ᵂ = |∠V̂_O − θ̃| (Fig. 3.10b): ``partition(0, 180, 3)``, peaks
        0° (obstacle behind), 90° (beside), 180° (in front). Eq. 3.8 requires
        the middle set centred on 90°.
    subgoal_distance
        z₁ᴿ = D(x₁, y₁), nearest subgoal (Fig. 3.10c): ``partition(0, 3000, 3)``,
        peaks 0 / 1500 / 3000 mm, the spread of Voronoi-vertex spacings in a
        9 m × 12 m map.
    target_distance
        z₁ᵀ = D(x₂, y₂), second-nearest subgoal (Fig. 3.10e):
        ``partition(0, 4000, 3)``, peaks 0 / 2000 / 4000 mm: one subgoal
        spacing (≈ 1 m) beyond z₁ᴿ's range.
    cooperation_angle
        z₃ᴿ = |∠V̂_R − ∠V̂_O| and z₃ᵀ = |∠V̂_T − ∠V̂_O| (Fig. 3.10d):
        ``partition(0, 180, 3)``.
    beta_reactive
        Y₁…Y₅ of β_O and β_W (Fig. 3.11a): ``partition(0, 1, 5)``.
    beta_strategic
        Y₁…Y₇ of β_R and β_T (Fig. 3.11b): ``partition(0, 1, 7)``.
    beta_range
        The universe of every β: (0, 1), a modulating factor.
    sonar_range
        5000 mm: the closest-obstacle distance when nothing is sensed.
    wall_follow_keep_deg
        How V̂_W's side carries over (:func:`wall_follow`): 0, chosen afresh every
        cycle, the plain reading of §3.2; 15 (the sonar's half-beam) keeps it near a
        tie; 90 keeps it once chosen. The text does not decide; the ``ch3`` study
        runs all three.

    The four FISs ``fs_r, fs_t, fs_o, fs_w`` are built from these sets and the
    generated rule tables when the parameter set is made; ``dataclasses.replace``
    rebuilds them, which is how the book varies one choice at a time.

    Examples
    --------
    >>> CH3_PARAMS.fs_o.shape, len(CH3_PARAMS.fs_r.outputs)
    ((3, 3), 7)
    >>> from dataclasses import replace
    >>> replace(CH3_PARAMS, obstacle_distance=partition(0, 1500, 3)).fs_o.inputs[0][1](750)
    1.0
    """

    obstacle_distance: tuple = partition(0, 2000, 3)
    obstacle_angle: tuple = partition(0, 180, 3)
    subgoal_distance: tuple = partition(0, 3000, 3)
    target_distance: tuple = partition(0, 4000, 3)
    cooperation_angle: tuple = partition(0, 180, 3)
    beta_reactive: tuple = partition(0, 1, 5)
    beta_strategic: tuple = partition(0, 1, 7)
    beta_range: tuple = (0.0, 1.0)
    sonar_range: float = 5000.0
    wall_follow_keep_deg: float = 0.0
    fs_r: FIS = field(init=False, repr=False, compare=False)
    fs_t: FIS = field(init=False, repr=False, compare=False)
    fs_o: FIS = field(init=False, repr=False, compare=False)
    fs_w: FIS = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if isinstance(self.sonar_range, bool) or not isinstance(self.sonar_range, Real) or not (
                0 < self.sonar_range < np.inf):
            raise FDESValueError(f"sonar_range: expected a positive distance, "
                                 f"got {self.sonar_range!r}")
        _checks.real(self.wall_follow_keep_deg, "wall_follow_keep_deg", low=0, high=90)
        for name in ("obstacle_distance", "obstacle_angle", "subgoal_distance",
                     "target_distance", "cooperation_angle", "beta_reactive", "beta_strategic"):
            mfs = getattr(self, name)
            if not isinstance(mfs, tuple | list) or not mfs or not all(
                    isinstance(f, PiecewiseLinear) for f in mfs):
                raise FDESTypeError(f"{name}: expected a non-empty tuple of PiecewiseLinear "
                                    f"membership functions, got {mfs!r}")
            object.__setattr__(self, name, tuple(mfs))
        d, a = self.obstacle_distance, self.obstacle_angle
        c = self.cooperation_angle
        specs = {
            "fs_o": ((d, a), rules_fs_o, "beta_reactive"),
            "fs_w": ((d, a), rules_fs_w, "beta_reactive"),
            "fs_r": ((self.subgoal_distance, d, c), rules_fs_r, "beta_strategic"),
            "fs_t": ((self.target_distance, d, c), rules_fs_t, "beta_strategic"),
        }
        for name, (inputs, rules, out) in specs.items():
            table = rules(*(len(mfs) for mfs in inputs))
            outputs = getattr(self, out)
            if len(outputs) != table.max() + 1:
                raise FDESValueError(f"{out}: {name}'s rule table needs {table.max() + 1} "
                                     f"output sets, got {len(outputs)}")
            object.__setattr__(self, name, FIS(inputs, outputs, table, self.beta_range))


CH3_PARAMS = Ch3Params()
"""The one parameter set of Chapter 3 (see :class:`Ch3Params` for every choice)."""


# --- motor schemas (eq. 3.1-3.4, wall-follow) ------------------------------------------------

def route_follow(position, subgoal1) -> np.ndarray:
    """V̂_R, the unit vector from the robot to the nearest subgoal (eq. 3.1).

    Examples
    --------
    >>> route_follow([0, 0], [3, 4]).tolist()
    [0.6, 0.8]
    """
    return _towards(_point(position, "position"), _point(subgoal1, "subgoal1"), "subgoal1")


def go_to_target(position, subgoal2) -> np.ndarray:
    """V̂_T, the unit vector from the robot to the second-nearest subgoal (eq. 3.2).

    Examples
    --------
    >>> go_to_target([1, 1], [1, 3]).tolist()
    [0.0, 1.0]
    """
    return _towards(_point(position, "position"), _point(subgoal2, "subgoal2"), "subgoal2")


def obstacle_force(position, obstacles) -> np.ndarray:
    """V_O, the sum of repulsive forces 1/D² away from every obstacle point (eq. 3.3).

    Each point pushes the robot along ``(x_r − x_o, y_r − y_o)/D`` with
    strength ``1/D²`` (the printed eq. 3.3 has the opposite sign; see the
    module notes). No obstacle gives the zero vector.

    Examples
    --------
    >>> obstacle_force([0, 0], [[1000, 0], [0, -2000]]).tolist()
    [-1e-06, 2.5e-07]
    """
    p = _point(position, "position")
    d = p - _obstacles(obstacles, p)  # (K, 2), robot minus obstacle
    r = hypot(d[:, 0], d[:, 1])
    return (d / (r * r * r)[:, None]).sum(axis=0)      # D³ by products, summed in order


def avoid_obstacle(position, obstacles) -> np.ndarray:
    """V̂_O = V_O / |V_O| (eq. 3.4); the zero vector when nothing is sensed.

    Examples
    --------
    >>> avoid_obstacle([0, 0], [[0, 500], [0, 900]]).tolist()
    [0.0, -1.0]
    """
    return _unit(obstacle_force(position, obstacles))


def wall_follow(v_o, v_r, heading: float = 0.0, *, side=None,
                keep_deg: float = 0.0) -> np.ndarray:
    """V̂_W: a unit vector ⟂ V̂_O, turned towards the safe path (§3.2).

    Of the two perpendiculars of ``v_o`` it returns the one with the larger
    component along ``v_r`` (V̂_R: the safe path leads to the target); on a tie
    (V̂_R parallel to V̂_O, e.g. straight into a U-shaped trap) the one closer
    to ``heading`` (degrees), so the robot keeps turning the way it faces; on a
    second tie ``v_o`` turned counter-clockwise. ``v_o = 0`` gives 0.

    How the side carries from one cycle to the next is a reading the text leaves
    open (``Ch3Params.wall_follow_keep_deg``): ``side`` is the side of the cycle
    before (+1: ``v_o`` turned counter-clockwise, −1: clockwise; :func:`wall_side`),
    kept while V̂_R lies within ``keep_deg`` of the line of V̂_O. ``keep_deg = 0``
    chooses afresh every cycle, 90 keeps the side once chosen.

    Examples
    --------
    >>> wall_follow([1.0, 0.0], [0.6, 0.8]).tolist()     # turn towards the route
    [0.0, 1.0]
    >>> wall_follow([-1.0, 0.0], [1.0, 0.0], heading=-80).tolist()   # tie: heading decides
    [0.0, -1.0]
    >>> wall_follow([1.0, 0.0], [0.6, 0.8], side=-1, keep_deg=90).tolist()   # side kept
    [0.0, -1.0]
    """
    o, r = _vector(v_o, "v_o"), _vector(v_r, "v_r")
    h = np.deg2rad(_angle(heading, "heading"))
    keep = _checks.real(keep_deg, "keep_deg", low=0, high=90)
    if side not in (None, 1, -1):
        raise FDESValueError(f"side: expected None, 1 or -1, got {side!r}")
    ccw = np.array([-o[1], o[0]])
    cx, cy = float(ccw[0]), float(ccw[1])      # scalar products in plain floats, cos/sin by math
    score = [cx * float(r[0]) + cy * float(r[1]), cx * math.cos(h) + cy * math.sin(h)]
    if side is not None and keep > 0 and (
            keep >= 90 or abs(score[0]) < math.sin(math.radians(keep)) * hypot(*o) * hypot(*r)):
        return _unit(float(side) * ccw)
    eps = 1e-12 * max(1.0, hypot(*o))
    sign = next((np.sign(s) for s in score if abs(s) > eps), 1.0)
    return _unit(sign * ccw)


def wall_side(v_o, v_w):
    """The side of ``v_w`` about ``v_o`` (+1: counter-clockwise, −1: clockwise), None if
    either is zero: the ``side`` :func:`wall_follow` keeps.

    Examples
    --------
    >>> wall_side([1.0, 0.0], [0.0, -1.0]), wall_side([0.0, 0.0], [0.0, 0.0])
    (-1, None)
    """
    s = -float(v_o[1]) * float(v_w[0]) + float(v_o[0]) * float(v_w[1])
    return None if s == 0 else (1 if s > 0 else -1)


def motor_schemas(position, heading, subgoal1, subgoal2, obstacles, *, side=None,
                  keep_deg: float = 0.0) -> np.ndarray:
    """The four schemas as rows ``[V̂_R, V̂_T, V̂_O, V̂_W]``, shape (4, 2); ``side`` and
    ``keep_deg`` as for :func:`wall_follow`.

    Examples
    --------
    >>> motor_schemas([0, 0], 0, [1000, 0], [0, 1000], [[0, 500]]).round(3).tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, -1.0], [1.0, 0.0]]
    """
    v_r = route_follow(position, subgoal1)
    v_o = avoid_obstacle(position, obstacles)
    return np.stack([v_r, go_to_target(position, subgoal2), v_o,
                     wall_follow(v_o, v_r, heading, side=side, keep_deg=keep_deg)])


# --- FIS inputs and the three coordination methods (§3.3.2, §3.4.2) --------------------------

def angle_difference(a, b):
    """``|a − b|`` on the circle, in [0, 180] degrees.

    Examples
    --------
    >>> angle_difference(170, -170), angle_difference([0, 90], 270).tolist()
    (20.0, [90.0, 180.0])
    """
    d = np.abs(wrap_deg(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))
    return float(d) if d.ndim == 0 else d


def fis_inputs(position, heading, subgoal1, subgoal2, obstacles, *,
               params: Ch3Params = CH3_PARAMS) -> dict:
    """The readings Z of the four FISs, as §3.3.2 defines them.

    Returns
    -------
    dict
        ``{"R": (z₁ᴿ, z₂ᴿ, z₃ᴿ), "T": (z₁ᵀ, z₂ᵀ, z₃ᵀ), "O": (z₁ᴼ, z₂ᴼ), "W": (z₁ᵂ, z₂ᵂ)}``
        as arrays: z₁ᴼ = closest-obstacle distance (= z₁ᵂ = z₂ᴿ = z₂ᵀ),
        z₂ᴼ = z₂ᵂ = |∠V̂_O − θ̃|, z₁ᴿ = D(x₁, y₁), z₃ᴿ = |∠V̂_R − ∠V̂_O|,
        z₁ᵀ = D(x₂, y₂), z₃ᵀ = |∠V̂_T − ∠V̂_O|; angle differences on the circle.

    Examples
    --------
    >>> z = fis_inputs([0, 0], 90, [1000, 0], [0, 2000], [[0, 500]])
    >>> z["O"].tolist(), z["R"].tolist(), z["T"].tolist()
    ([500.0, 180.0], [1000.0, 500.0, 90.0], [2000.0, 500.0, 180.0])
    """
    p = _point(position, "position")
    h = _angle(heading, "heading")
    pts = _obstacles(obstacles, p)
    s1, s2 = _point(subgoal1, "subgoal1"), _point(subgoal2, "subgoal2")
    v_r, v_t = _towards(p, s1, "subgoal1"), _towards(p, s2, "subgoal2")
    v_o = avoid_obstacle(p, pts)
    if len(pts):
        z_obs = float(hypot(*(pts - p).T).min())
        a_o = _deg(v_o)
        z2, z3r, z3t = (angle_difference(a_o, h), angle_difference(_deg(v_r), a_o),
                        angle_difference(_deg(v_t), a_o))
    else:
        z_obs, z2, z3r, z3t = float(params.sonar_range), 0.0, 0.0, 0.0
    return {"R": np.array([hypot(*(s1 - p)), z_obs, z3r]),
            "T": np.array([hypot(*(s2 - p)), z_obs, z3t]),
            "O": np.array([z_obs, z2]),
            "W": np.array([z_obs, z2])}


def conventional_weights(position, heading, subgoal1, subgoal2, obstacles, *,
                         params: Ch3Params = CH3_PARAMS) -> np.ndarray:
    """Method 1 (§3.4.2): β_R = 1/D²(x₁, y₁), β_T = 1/D²(x₂, y₂), β_O = |V_O|, β_W = 0.

    Attraction and repulsion both fall with the square of the distance, as
    the thesis prints them (distances in mm, so the weights are in mm⁻²;
    only their ratios steer). ``heading`` and ``params`` are unused: every
    method takes the same arguments.

    Examples
    --------
    >>> conventional_weights([0, 0], 0, [1000, 0], [2000, 0], [[0, 500]]).tolist()
    [1e-06, 2.5e-07, 4e-06, 0.0]
    """
    p = _point(position, "position")
    _angle(heading, "heading")
    d1 = hypot(*(_point(subgoal1, "subgoal1") - p))
    d2 = hypot(*(_point(subgoal2, "subgoal2") - p))
    for name, d in (("subgoal1", d1), ("subgoal2", d2)):
        if d == 0:
            raise FDESValueError(f"{name}: expected a point other than position")
    v_o = obstacle_force(p, obstacles)
    return np.array([1 / (d1 * d1), 1 / (d2 * d2), hypot(*v_o), 0.0])


def unmodulated_weights(position, heading, subgoal1, subgoal2, obstacles, *,
                        params: Ch3Params = CH3_PARAMS) -> np.ndarray:
    """Method 2 (§3.4.2): the unmodulated sum, every weight 1.

    Examples
    --------
    >>> unmodulated_weights([0, 0], 0, [1, 0], [2, 0], []).tolist()
    [1.0, 1.0, 1.0, 1.0]
    """
    motor_schemas(position, heading, subgoal1, subgoal2, obstacles)  # validates the situation
    return np.ones(4)


def fuzzy_weights(position, heading, subgoal1, subgoal2, obstacles, *,
                  params: Ch3Params = CH3_PARAMS) -> np.ndarray:
    """Method 3 (§3.3–3.4): ``(β_R, β_T, β_O, β_W)`` from FS_R, FS_T, FS_O, FS_W.

    Examples
    --------
    >>> # an obstacle 400 mm dead ahead, the route to the right: avoid it first
    >>> b = fuzzy_weights([0, 0], 90, [1500, 0], [1500, 1500], [[0, 400]])
    >>> b.round(3).tolist()
    [0.403, 0.322, 0.794, 0.395]
    """
    if not isinstance(params, Ch3Params):
        raise FDESTypeError(f"params: expected a Ch3Params, got {type(params).__name__}")
    z = fis_inputs(position, heading, subgoal1, subgoal2, obstacles, params=params)
    fis = {"R": params.fs_r, "T": params.fs_t, "O": params.fs_o, "W": params.fs_w}
    return np.array([infer(fis[k], z[k]) for k in SCHEMAS])


METHODS = {1: conventional_weights, 2: unmodulated_weights, 3: fuzzy_weights}
"""The coordination methods of §3.4.2 by number; all take the same arguments."""


def coordinate(weights, schemas, *, heading: float = 0.0):
    """θ = ∠V with V = Σ β·V̂ (eq. 3.5), in degrees, relative to ``heading``.

    Parameters
    ----------
    weights
        ``(β_R, β_T, β_O, β_W)``, shape ``(..., 4)``.
    schemas
        Rows ``V̂_R, V̂_T, V̂_O, V̂_W``, shape ``(..., 4, 2)``.
    heading
        θ̃ in degrees. The default 0 gives ∠V in the world frame; the robot's
        heading gives the turn θ that §3.4.2 feeds to Ω = κθ.

    Returns
    -------
    float or numpy.ndarray
        In (−180, 180]. Where V = 0 (the local minimum of Case I) the angle is
        undefined; 0 is returned: keep the current heading.

    Examples
    --------
    >>> S = motor_schemas([0, 0], 0, [1000, 0], [0, 1000], [[0, 500]])
    >>> round(coordinate([1, 1, 1, 1], S), 2)
    0.0
    >>> round(coordinate([0, 1, 0, 0], S, heading=45), 2)
    45.0
    """
    w = _finite(weights, "weights")
    s = _finite(schemas, "schemas")
    if w.ndim < 1 or w.shape[-1] != 4:
        raise FDESValueError(f"weights: expected shape (..., 4), got {w.shape}")
    if s.ndim < 2 or s.shape[-2:] != (4, 2):
        raise FDESValueError(f"schemas: expected shape (..., 4, 2), got {s.shape}")
    v = (w[..., :, None] * s).sum(axis=-2)
    h = _angle(heading, "heading")
    zero = (v[..., 0] == 0) & (v[..., 1] == 0)
    theta = np.where(zero, 0.0, wrap_deg(np.degrees(libm(math.atan2, v[..., 1], v[..., 0])) - h))
    return float(theta) if theta.ndim == 0 else theta


# --- helpers ---------------------------------------------------------------------------------

def _deg(v):
    return math.degrees(math.atan2(float(v[1]), float(v[0])))


def _unit(v):
    n = hypot(*v)
    return v / n + 0.0 if n > 0 else np.zeros(2)  # + 0.0: no negative zeros


def _towards(p, goal, name):
    d = goal - p
    n = hypot(*d)
    if n == 0:
        raise FDESValueError(f"{name}: expected a point other than position")
    return d / n


def _finite(value, name):
    return real_array(value, name, "finite numbers", kind="real numbers")


def _point(value, name, what="a point (x, y)"):
    arr = _finite(value, name)
    if arr.shape != (2,):
        raise FDESValueError(f"{name}: expected {what}, got shape {arr.shape}")
    return arr


def _vector(value, name):
    return _point(value, name, "a vector (x, y)")


def _obstacles(value, position):
    arr = _finite(value, "obstacles")
    if arr.size == 0:
        arr = arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise FDESValueError(f"obstacles: expected a (K, 2) array of points, got shape "
                             f"{arr.shape}")
    hit = np.flatnonzero((arr == position).all(axis=1))
    if hit.size:
        raise FDESValueError(f"obstacles: point {int(hit[0])} coincides with position")
    return arr


def _angle(value, name):
    if isinstance(value, bool) or not isinstance(value, Real):
        raise FDESTypeError(f"{name}: expected an angle in degrees, got {value!r}")
    if not np.isfinite(float(value)):
        raise FDESValueError(f"{name}: expected a finite angle, got {value!r}")
    return float(value)
