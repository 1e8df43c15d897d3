"""§5.8: odometry-error correction on a large map, by scan matching against the known map.

The thesis drives its FDES-coordinated robot across a large floor (35.1 m ×
23.76 m, 1755 × 1188 pixels of 20 mm, Fig. 5.14, lost) and corrects its
odometry with an online localiser: a genetic-algorithm scan matcher against
the given map (adapted from its ref. [112]). The localiser runs when the
subgoal changes or the robot has moved more than 2 m from the previous fix;
each fix updates the estimated odometry error by

    xE = 0.5·xE′ + 0.5·(x_odo − x_loc)   (likewise y and θ),

and every decision cycle the coordinator uses the corrected pose
x̂ = x_odo − xE (:func:`update_error`, :func:`correct`, :func:`should_localize`).
The alternative of Fig. 5.17 grows the subgoals' radius of uncertainty with the
distance travelled instead (:func:`fit_radius`, :class:`GrowingRadius`).

What is chosen here (the figures are lost): the floor plan (:func:`floor`, an
office floor with two corridors joined by a third, rooms with doorways), the
start, the goal, the odometry drift and the matcher's settings, all in one
frozen :class:`LocParams` (:data:`LOC`). The genetic algorithm is stood in for
by scipy's differential evolution (:func:`scipy.optimize.differential_evolution`),
an evolutionary search of the same family (a population, mutation, crossover,
selection), seeded from the episode's seed. Its cost compares the sonar ranges
with ranges predicted on a 20 mm raster of the known map by sphere tracing its
distance transform (:func:`distance_field`, :func:`predicted_ranges`,
:func:`scan_cost`, :func:`match_scan`).

Examples
--------
The error update of §5.8 and the corrected pose, by hand: xE′ = 100,
x_odo = 5000, x_loc = 4800 give xE = 50 + 100 = 150; θ_odo − θ_loc wraps
from 358° to −2°.

>>> update_error((100.0, 0.0, 10.0), (5000.0, 0.0, 179.0), (4800.0, 40.0, -179.0))
(150.0, -20.0, 4.0)
>>> correct((5000.0, 0.0, 179.0), (150.0, -20.0, 4.0))
(4850.0, 20.0, 175.0)
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage
from scipy.optimize import differential_evolution

from ..errors import FDESTypeError, FDESValueError
from ..sim import _checks
from ..sim.geometry import hypot, libm, points_in_polygon, wrap_deg
from ..sim.planner import Subgoals, plan, thin
from ..sim.robot import RobotSpec, _ray_layout, _sonar_rays_local
from ..sim.world import Map, World, box
from .cases import Case
from .nav_episode import Ch5Controller, Episode, run_episode

__all__ = [
    "LOC",
    "MODES",
    "DistanceField",
    "Fix",
    "GrowingRadius",
    "LocParams",
    "Localizer",
    "LocRun",
    "Study",
    "correct",
    "distance_field",
    "drift_sensitivity",
    "fit_radius",
    "floor",
    "floor_case",
    "floor_route",
    "match_scan",
    "observations",
    "predicted_ranges",
    "radius_model",
    "replace",
    "run",
    "runs",
    "scan_cost",
    "should_localize",
    "study",
    "summary",
    "update_error",
]

#: The ways the robot knows where it is: perfect odometry (a reference), drifting
#: odometry alone (Fig. 5.16), drifting odometry with the online localiser (Fig. 5.15),
#: drifting odometry with the subgoal radius grown by the fitted model (Fig. 5.17).
MODES = ("ideal", "odometry", "localized", "radius")


@dataclass(frozen=True)
class LocParams:
    """The one parameter set of §5.8: the printed values and the chosen ones."""

    # printed in §5.8
    width_mm: float = 35100.0              # 1755 pix × 20 mm
    height_mm: float = 23760.0             # 1188 pix × 20 mm
    pixel_mm: float = 20.0
    gain: float = 0.5                      # xE = 0.5 xE' + 0.5 (x_odo − x_loc)
    fix_distance_mm: float = 2000.0        # invoke after more than 2 m from the last fix
    n_observations: int = 25               # Fig. 5.17: observations of sqrt(xE² + yE²)
    # chosen: the floor plan (Fig. 5.14 is lost)
    wall_mm: float = 150.0
    door_mm: float = 1400.0
    doors_open: bool = False                # the rooms' doors: closed (walls) or open gaps
    start: tuple = (11000.0, 8200.0, 0.0)   # in corridor A
    goal: tuple = (21000.0, 16200.0)        # in corridor B
    clearance_mm: float = 450.0             # as the lab's: half-width 250 + 200 margin
    subgoal_spacing_mm: float = 2000.0
    subgoal_radius_mm: float = 400.0        # as the lab's
    # chosen: a realistic drift for a skid-steered P3-AT without gyro
    odo_trans_sd_mm_per_m: float = 20.0
    odo_rot_sd_deg_per_rev: float = 4.0
    odo_heading_bias_deg_per_m: float = 0.4
    # chosen: the scan matcher
    search_xy_mm: float = 600.0            # half-width of the search box around x̂
    search_theta_deg: float = 8.0
    range_cap_mm: float = 500.0            # a residual counts at most this much (outliers)
    popsize: int = 10                      # per parameter (scipy's convention)
    maxiter: int = 30
    trace_steps: int = 48                  # sphere-tracing iterations per ray
    # chosen: the radius-of-uncertainty model
    radius_degree: int = 1
    time_limit_s: float = 300.0

    def robot(self, *, ideal: bool = False) -> RobotSpec:
        """The robot with this drift (``ideal``: perfect odometry, the same sonar noise)."""
        if ideal:
            return RobotSpec(odo_trans_sd_mm_per_m=0.0, odo_rot_sd_deg_per_rev=0.0,
                             odo_heading_bias_deg_per_m=0.0)
        return RobotSpec(odo_trans_sd_mm_per_m=self.odo_trans_sd_mm_per_m,
                         odo_rot_sd_deg_per_rev=self.odo_rot_sd_deg_per_rev,
                         odo_heading_bias_deg_per_m=self.odo_heading_bias_deg_per_m)


LOC = LocParams()


# --------------------------------------------------------------------------- the floor

def _wall(x0, y0, x1, y1, t, doors, door):
    """An axis-parallel wall from (x0, y0) to (x1, y1), ``t`` thick, with doorways."""
    horizontal = y0 == y1
    lo, hi = (x0, x1) if horizontal else (y0, y1)
    cuts = [lo]
    for c in sorted(doors):
        cuts += [c - door / 2, c + door / 2]
    cuts.append(hi)
    out = []
    for a, b in zip(cuts[::2], cuts[1::2]):
        if b - a > 1.0:
            out.append(box((a + b) / 2, y0, b - a, t) if horizontal else
                       box(x0, (a + b) / 2, t, b - a))
    return out


@functools.lru_cache(maxsize=4)
def floor(params: LocParams = LOC) -> Map:
    """The large map of §5.8: an office floor of 35.1 m × 23.76 m.

    Two east–west corridors, A (y 7.0–9.4 m) and B (15.0–17.4 m), joined by a
    north–south corridor C (x 16.35–18.75 m); a row of six rooms below A and
    above B, four rooms in the middle band with 1.4 m doorways (closed unless
    ``doors_open``), a few cabinets along the corridors. Everything is known to
    the planner and the localiser.

    Examples
    --------
    >>> m = floor()
    >>> m.width_mm / 20, m.height_mm / 20, len(m.obstacles)
    (1755.0, 1188.0, 24)
    """
    W, H, t, d = params.width_mm, params.height_mm, params.wall_mm, params.door_mm

    def doors(*centres):
        return centres if params.doors_open else ()

    row = doors(2900, 8750, 14600, 20500, 26300, 32200)    # one per room of the outer rows
    obs = []
    obs += _wall(0, 7000, W, 7000, t, row, d)
    obs += _wall(0, 9400, 16350, 9400, t, doors(4000, 12000), d)
    obs += _wall(18750, 9400, W, 9400, t, doors(23000, 31000), d)
    obs += _wall(0, 15000, 16350, 15000, t, doors(8000), d)
    obs += _wall(18750, 15000, W, 15000, t, doors(27000), d)
    obs += _wall(0, 17400, W, 17400, t, row, d)
    for x in (5850, 11700, 17550, 23400, 29250):           # room dividers
        obs += _wall(x, 0, x, 7000 - t / 2, t, [], d)
        obs += _wall(x, 17400 + t / 2, x, H, t, [], d)
    for x in (8000, 16350, 18750, 27000):                  # the middle band
        obs += _wall(x, 9400 + t / 2, x, 15000 - t / 2, t, [], d)
    obs += [box(10000, 7300, 1200, 400), box(24500, 9100, 1500, 400),    # cabinets in A
            box(23500, 16700, 900, 400), box(6000, 15300, 1200, 400)]   # ... in B
    return Map(width_mm=W, height_mm=H, obstacles=tuple(obs))


@functools.lru_cache(maxsize=4)
def floor_route(params: LocParams = LOC) -> np.ndarray:
    """The planned subgoals from ``params.start`` to ``params.goal`` (Voronoi, A*, thinned).

    Examples
    --------
    >>> r = floor_route()
    >>> r[-1].tolist(), len(r) > 7
    ([21000.0, 16200.0], True)
    """
    r = plan(floor(params), params.start[:2], params.goal, params.clearance_mm)
    out = thin(r, params.subgoal_spacing_mm)
    out.flags.writeable = False
    return out


def floor_case(params: LocParams = LOC) -> Case:
    """The large map as a :class:`~fdes_theory.apps.cases.Case` (world = known map)."""
    m = floor(params)
    return Case("large", "an office floor, 35.1 m × 23.76 m (§5.8)", m, m,
                start=tuple(params.start), goal=tuple(params.goal))


# --------------------------------------------------------------------------- the error model

def update_error(previous, odometry, localized, *, gain: float = 0.5) -> tuple:
    """The odometry-error estimate after a fix (§5.8).

    ``xE = (1 − g)·xE′ + g·(x_odo − x_loc)``, likewise y and θ, with the
    thesis's g = 0.5; θ_odo − θ_loc is wrapped into (−180°, 180°].

    Parameters
    ----------
    previous
        The previous estimate ``(xE′, yE′, θE′)`` (mm, mm, deg).
    odometry, localized
        The odometry's pose and the localiser's pose at the fix.

    Examples
    --------
    >>> update_error((0.0, 0.0, 0.0), (1000.0, 2000.0, 5.0), (900.0, 2100.0, 0.0))
    (50.0, -50.0, 2.5)
    """
    e = _checks.pose(previous, "previous")
    o = _checks.pose(odometry, "odometry")
    p = _checks.pose(localized, "localized")
    g = _checks.real(gain, "gain", low=0, high=1)
    dx, dy, dth = o[0] - p[0], o[1] - p[1], wrap_deg(o[2] - p[2])
    return ((1 - g) * e[0] + g * dx, (1 - g) * e[1] + g * dy, (1 - g) * e[2] + g * dth)


def correct(odometry, error) -> tuple:
    """The corrected pose of §5.8: ``x̂ = x_odo − xE``, ``ŷ``, ``θ̂`` (θ wrapped).

    Examples
    --------
    >>> correct((1000.0, 2000.0, -178.0), (50.0, -50.0, 4.0))
    (950.0, 2050.0, 178.0)
    """
    o = _checks.pose(odometry, "odometry")
    e = _checks.pose(error, "error")
    return (o[0] - e[0], o[1] - e[1], wrap_deg(o[2] - e[2]))


def should_localize(subgoal_changed: bool, moved_mm: float, *,
                    threshold_mm: float = 2000.0) -> bool:
    """The invocation rule of §5.8: the subgoal changed, or the robot moved more than 2 m.

    ``moved_mm`` is the distance from the previous fix (for the first fix, the start).

    Examples
    --------
    >>> should_localize(False, 1999.0), should_localize(False, 2000.5), should_localize(True, 0)
    (False, True, True)
    """
    if not isinstance(subgoal_changed, bool | np.bool_):
        raise FDESTypeError(f"subgoal_changed: expected a bool, got "
                            f"{type(subgoal_changed).__name__}")
    moved = _checks.real(moved_mm, "moved_mm", low=0)
    return bool(subgoal_changed) or moved > _checks.real(threshold_mm, "threshold_mm", low=0)


# --------------------------------------------------------------------------- scan matching

@dataclass(frozen=True)
class DistanceField:
    """The distance (mm) from each pixel centre of a map raster to the nearest occupied pixel.

    ``values[i, j]`` is the pixel whose centre is ``((j + ½)·pixel, (i + ½)·pixel)``;
    everything outside the map counts as occupied.
    """

    values: np.ndarray
    pixel_mm: float

    def __call__(self, points) -> np.ndarray:
        """The field at ``points`` (..., 2): the value of the pixel each falls in (0 outside)."""
        p = np.asarray(points, dtype=float)
        j = np.floor(p[..., 0] / self.pixel_mm).astype(np.int64)
        i = np.floor(p[..., 1] / self.pixel_mm).astype(np.int64)
        rows, cols = self.values.shape
        inside = (i >= 0) & (i < rows) & (j >= 0) & (j < cols)
        return np.where(inside, self.values[np.clip(i, 0, rows - 1), np.clip(j, 0, cols - 1)],
                        0.0)


def _occupied(map: Map, pixel_mm: float) -> np.ndarray:
    rows = int(round(map.height_mm / pixel_mm))
    cols = int(round(map.width_mm / pixel_mm))
    occ = np.zeros((rows, cols), dtype=bool)
    for poly in map.obstacles:
        pts = np.asarray(poly.points)
        (x0, y0), (x1, y1) = pts.min(axis=0), pts.max(axis=0)
        j0, j1 = max(0, int(x0 // pixel_mm)), min(cols, int(np.ceil(x1 / pixel_mm)))
        i0, i1 = max(0, int(y0 // pixel_mm)), min(rows, int(np.ceil(y1 / pixel_mm)))
        if j0 >= j1 or i0 >= i1:
            continue
        jj, ii = np.meshgrid(np.arange(j0, j1), np.arange(i0, i1))
        centres = np.stack([(jj + 0.5) * pixel_mm, (ii + 0.5) * pixel_mm], axis=-1)
        occ[i0:i1, j0:j1] |= points_in_polygon(centres.reshape(-1, 2), pts).reshape(jj.shape)
    return occ


def distance_field(map: Map, *, pixel_mm: float = 20.0) -> DistanceField:
    """Rasterise ``map`` (pixel centres inside an obstacle are occupied) and take its
    Euclidean distance transform (:func:`scipy.ndimage.distance_transform_edt`).

    The outer walls are a one-pixel occupied border just outside the raster.
    Values are the distance between pixel centres less half a pixel, so they
    approximate the distance to the obstacle's surface.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map
    >>> f = distance_field(Map(width_mm=2000, height_mm=1000), pixel_mm=20)
    >>> f.values.shape, float(f([[1010.0, 490.0]])[0]), float(f([[10.0, 490.0]])[0])
    ((50, 100), 490.0, 10.0)
    """
    if not isinstance(map, Map):
        raise FDESTypeError(f"map: expected a Map, got {type(map).__name__}")
    px = _checks.real(pixel_mm, "pixel_mm", low=0, strict_low=True)
    occ = np.pad(_occupied(map, px), 1, constant_values=True)
    d = ndimage.distance_transform_edt(~occ, sampling=px)[1:-1, 1:-1]
    return DistanceField(np.maximum(d - px / 2, 0.0), px)


def predicted_ranges(field: DistanceField, spec: RobotSpec, poses, *, steps: int = 48):
    """The sonar ranges (P, S) the known map predicts at each of ``poses`` (P, 3).

    Each sonar is the shortest of its ``rays_per_beam`` rays, as
    :meth:`~fdes_theory.sim.world.World.sonar` reads it (without noise); each
    ray is sphere-traced on the distance field (step by the field's value
    until it is under a pixel, or the range is exceeded).

    Examples
    --------
    A robot in the middle of a 4 m × 4 m room facing +x: the front sonars
    (10°, −10°) see the wall 1750 mm from the body's face (cone half-width 15°,
    so the shortest ray is a little shorter).

    >>> from fdes_theory.sim.world import Map
    >>> f = distance_field(Map(width_mm=4000, height_mm=4000))
    >>> r = predicted_ranges(f, RobotSpec(), [(2000.0, 2000.0, 0.0)])
    >>> r.shape, bool(1700 < r[0, 4] < 1760)
    ((1, 16), True)
    """
    p = _checks.array(poses, "poses", (None, 3))
    m, _ = _ray_layout(spec)  # the simulated sonar's mounts
    _, _, ux, uy, _, _ = _sonar_rays_local(spec)   # and its rays' robot-frame directions
    th = np.radians(p[:, 2])[:, None]
    c, s = libm(math.cos, th), libm(math.sin, th)   # by the C library: no SIMD code
    ox = p[:, 0, None] + c * m[None, :, 0] - s * m[None, :, 1]        # (P, S)
    oy = p[:, 1, None] + s * m[None, :, 0] + c * m[None, :, 1]
    c, s = c[:, :, None], s[:, :, None]
    dx, dy = c * ux - s * uy, s * ux + c * uy      # (P, S, R): the rays turned by θ
    reach = spec.sonar_range_mm
    t = np.zeros(dx.shape)
    eps = field.pixel_mm
    for _ in range(steps):
        d = field(np.stack([ox[..., None] + t * dx, oy[..., None] + t * dy], axis=-1))
        t = np.where((d > eps) & (t < reach), t + d, t)
    return np.minimum(t, reach).min(axis=-1)


def scan_cost(field: DistanceField, spec: RobotSpec, ranges, poses, *, cap_mm: float = 500.0,
              steps: int = 48) -> np.ndarray:
    """How badly each pose (P, 3) explains the sonar ``ranges`` (S,): mean truncated |residual|.

    The residual of a sonar is its reading less the predicted range; it counts
    at most ``cap_mm``, so a dropout or a spurious echo cannot dominate.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map
    >>> f = distance_field(Map(width_mm=4000, height_mm=4000))
    >>> spec = RobotSpec()
    >>> r = predicted_ranges(f, spec, [(2000.0, 1500.0, 30.0)])[0]
    >>> scan_cost(f, spec, r, [(2000, 1500, 30), (2300, 1500, 30)]).round(1).tolist()
    [0.0, 150.6]
    """
    r = _checks.array(ranges, "ranges", (spec.n_sonars,))
    cap = _checks.real(cap_mm, "cap_mm", low=0, strict_low=True)
    pred = predicted_ranges(field, spec, poses, steps=steps)
    return np.minimum(np.abs(pred - r[None, :]), cap).mean(axis=-1)


def match_scan(field: DistanceField, spec: RobotSpec, ranges, guess, *, rng,
               params: LocParams = LOC) -> tuple:
    """The pose that best explains ``ranges``: differential evolution in a box around ``guess``.

    The box is ±``search_xy_mm`` in x and y and ±``search_theta_deg`` in θ
    around ``guess``. Differential evolution (scipy) stands in for the
    thesis's genetic algorithm: both evolve a population of candidate poses
    by recombination and selection; the whole population is scored at once.

    Parameters
    ----------
    rng
        A seed or :class:`numpy.random.Generator`; the same one gives the same pose.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map
    >>> room = Map(width_mm=4000, height_mm=3000, obstacles=(box(3000, 800, 600, 600),))
    >>> f = distance_field(room)
    >>> spec = RobotSpec()
    >>> true = (1800.0, 1400.0, 20.0)
    >>> r = predicted_ranges(f, spec, [true])[0]
    >>> x, y, th = match_scan(f, spec, r, (2100.0, 1200.0, 25.0), rng=0)
    >>> bool(abs(x - 1800) < 40 and abs(y - 1400) < 40 and abs(th - 20) < 2)
    True
    """
    r = _checks.array(ranges, "ranges", (spec.n_sonars,))
    g = _checks.pose(guess, "guess")
    bx, bt = params.search_xy_mm, params.search_theta_deg
    bounds = [(g[0] - bx, g[0] + bx), (g[1] - bx, g[1] + bx), (g[2] - bt, g[2] + bt)]

    def cost(x):                     # x is (3, P): scipy's vectorized layout
        return scan_cost(field, spec, r, np.asarray(x).T.reshape(-1, 3),
                         cap_mm=params.range_cap_mm, steps=params.trace_steps)

    res = differential_evolution(cost, bounds, rng=rng, popsize=params.popsize,
                                 maxiter=params.maxiter, tol=1e-6, polish=False,
                                 vectorized=True, updating="deferred", init="sobol")
    x, y, th = (float(v) for v in res.x)
    return x, y, wrap_deg(th)


# --------------------------------------------------------------------------- the pose hooks

@dataclass
class Fix:
    """One invocation of the localiser."""

    time_s: float
    reason: str                   # "subgoal" or "distance"
    true: tuple
    odometry: tuple
    localized: tuple
    error: tuple                  # (xE, yE, θE) after the update
    travelled_mm: float           # odometry path length since the start


class _PathLength:
    """The odometry's path length so far, summed over the poses it is given."""

    def __init__(self):
        self.mm, self._prev = 0.0, None

    def to(self, odo) -> float:
        """The length after moving to ``odo`` (x, y, θ)."""
        if self._prev is not None:
            self.mm += float(hypot(odo[0] - self._prev[0], odo[1] - self._prev[1]))
        self._prev = odo
        return self.mm


class Localizer:
    """The pose hook of §5.8 for :func:`~fdes_theory.apps.nav_episode.run_episode`.

    Each decision cycle it returns the corrected pose ``x_odo − xE``; when
    :func:`should_localize` says so it first matches the sonar scan on the known
    map (:func:`match_scan`, searching around the corrected pose) and updates
    the error (:func:`update_error`). A subgoal change is seen at the first
    cycle after it. Fix ``k`` of an episode with seed ``s`` draws its random
    numbers from ``SeedSequence(s, spawn_key=(k,))``.
    """

    def __init__(self, field: DistanceField, seed: int, params: LocParams = LOC):
        self.field, self.params, self.seed = field, params, int(seed)
        self.radius_mm = params.subgoal_radius_mm
        self.error = (0.0, 0.0, 0.0)
        self.fixes: list[Fix] = []
        self.log: list[tuple] = []            # (time, odometry pose, error) every cycle
        self._remaining = None
        self._last = None                     # odometry position at the last fix
        self._path = _PathLength()

    def __call__(self, world: World, goals: Subgoals) -> tuple:
        odo = world.odometry()
        goals.radius_mm = self.radius_mm
        travelled = self._path.to(odo)
        if self._last is None:
            self._last, self._remaining = odo[:2], len(goals.remaining)
        changed = len(goals.remaining) != self._remaining
        moved = float(hypot(odo[0] - self._last[0], odo[1] - self._last[1]))
        if should_localize(changed, moved, threshold_mm=self.params.fix_distance_mm):
            ranges = world.sonar()
            rng = np.random.default_rng(np.random.SeedSequence(self.seed,
                                                               spawn_key=(len(self.fixes),)))
            loc = match_scan(self.field, world.robot, ranges, correct(odo, self.error), rng=rng,
                             params=self.params)
            self.error = update_error(self.error, odo, loc, gain=self.params.gain)
            self.fixes.append(Fix(world.time_s, "subgoal" if changed else "distance",
                                  world.pose, odo, loc, self.error, travelled))
            self._last, self._remaining = odo[:2], len(goals.remaining)
        self.log.append((world.time_s, odo, self.error))
        return correct(odo, self.error)


def fit_radius(travelled_mm, radius_mm, *, degree: int = 1) -> np.ndarray:
    """Least-squares polynomial (numpy.polyfit) of the radius of uncertainty on the distance.

    Returns the coefficients, highest power first (:func:`numpy.polyval`).

    Examples
    --------
    >>> fit_radius([0, 1000, 2000, 3000], [10, 60, 110, 160]).round(6).tolist()
    [0.05, 10.0]
    """
    d = _checks.array(travelled_mm, "travelled_mm", (None,))
    r = _checks.array(radius_mm, "radius_mm", (len(d),))
    k = _checks.integer(degree, "degree", low=0)
    if len(d) <= k:
        raise FDESValueError(f"travelled_mm: expected more than degree = {k} observations, "
                             f"got {len(d)}")
    return np.polyfit(d, r, k)


class GrowingRadius:
    """The pose hook of Fig. 5.17: odometry alone, the subgoal radius grown with the distance.

    Each cycle the subgoals' radius becomes ``base + max(0, polyval(coef, d))``
    where ``d`` is the odometry path length so far.
    """

    def __init__(self, coef, base_mm: float):
        self.coef = np.asarray(coef, dtype=float)
        self.base_mm = float(base_mm)
        self.log: list[tuple] = []            # (time, odometry pose, radius)
        self._path = _PathLength()

    def __call__(self, world: World, goals: Subgoals) -> tuple:
        odo = world.odometry()
        travelled = self._path.to(odo)
        goals.radius_mm = self.base_mm + max(0.0, float(np.polyval(self.coef, travelled)))
        self.log.append((world.time_s, odo, goals.radius_mm))
        return odo


class _Odometry:
    """The default hook, logging the odometry (so every mode has the same log)."""

    def __init__(self, radius_mm: float):
        self.radius_mm = radius_mm
        self.log: list[tuple] = []

    def __call__(self, world: World, goals: Subgoals) -> tuple:
        odo = world.odometry()
        goals.radius_mm = self.radius_mm
        self.log.append((world.time_s, odo, (0.0, 0.0, 0.0)))
        return odo


# --------------------------------------------------------------------------- the experiment

@dataclass
class LocRun:
    """One episode of §5.8: the episode log, the mode and what the pose hook saw."""

    mode: str
    episode: Episode
    fixes: list = field(default_factory=list)
    log: list = field(default_factory=list)

    @property
    def final_error_mm(self) -> float:
        """Distance between the robot's true final position and where it believed it was."""
        if not self.episode.pose:
            return 0.0
        return float(hypot(*np.subtract(self.episode.pose[-1][:2],
                                           self.episode.estimate[-1][:2])))

    @property
    def odometry_heading_error_deg(self) -> float:
        """The raw odometry's heading error at the last logged decision cycle."""
        if not self.episode.pose:
            return 0.0
        odo = self.log[len(self.episode.pose) - 1][1]
        return float(wrap_deg(odo[2] - self.episode.pose[-1][2]))

    def fix_errors(self) -> np.ndarray:
        """Per fix (n, 3): how far (mm) the localiser's pose, the corrected pose before the
        fix (the search's centre) and the corrected pose after it were from the truth."""
        out, e = [], (0.0, 0.0, 0.0)
        for f in self.fixes:
            before, after = correct(f.odometry, e), correct(f.odometry, f.error)
            out.append([float(hypot(p[0] - f.true[0], p[1] - f.true[1]))
                        for p in (f.localized, before, after)])
            e = f.error
        return np.array(out).reshape(-1, 3)

    @property
    def goal_miss_mm(self) -> float:
        """Distance from the robot's true final position to the goal."""
        if not self.episode.pose:
            return float("nan")
        return float(hypot(*np.subtract(self.episode.pose[-1][:2], self.episode.route[-1])))


@functools.lru_cache(maxsize=2)
def _field(params: LocParams) -> DistanceField:
    return distance_field(floor(params), pixel_mm=params.pixel_mm)


def run(mode: str, seed: int, *, params: LocParams = LOC, coef=None,
        time_limit_s: float | None = None) -> LocRun:
    """One FDES episode on the large map in one of :data:`MODES`.

    ``coef`` (mode ``"radius"``) is the fitted radius model (:func:`radius_model`).
    """
    if mode not in MODES:
        raise FDESValueError(f"mode: expected one of {', '.join(MODES)}, got {mode!r}")
    if mode == "radius" and coef is None:
        raise FDESValueError("coef: mode 'radius' needs the fitted model (radius_model)")
    seed = _checks.integer(seed, "seed", low=0)
    if mode == "localized":
        hook = Localizer(_field(params), seed, params)
    elif mode == "radius":
        hook = GrowingRadius(coef, params.subgoal_radius_mm)
    else:
        hook = _Odometry(params.subgoal_radius_mm)
    route = np.array(floor_route(params))
    limit = params.time_limit_s if time_limit_s is None else time_limit_s
    ep = run_episode(floor_case(params), Ch5Controller("fdes"), seed, time_limit_s=limit,
                     robot=params.robot(ideal=mode == "ideal"), route=route, pose=hook)
    return LocRun(mode, ep, getattr(hook, "fixes", []), hook.log)


def _run_task(task) -> LocRun:
    mode, seed, params, coef, limit = task
    return run(mode, seed, params=params, coef=coef, time_limit_s=limit)


def runs(modes, seeds, *, params: LocParams = LOC, coef=None, time_limit_s=None,
         workers: int | None = None) -> dict:
    """``{mode: [LocRun per seed]}``, run through :func:`fdes_theory.sweep.sweep`."""
    from ..sweep import sweep

    modes, seeds = list(modes), list(seeds)
    tasks = [(m, s, params, coef, time_limit_s) for m in modes for s in seeds]
    out = sweep(_run_task, tasks, workers=workers, progress=False, label="localization")
    k = len(seeds)
    return {m: out[i * k:(i + 1) * k] for i, m in enumerate(modes)}


def drift_sensitivity(biases, *, modes=("odometry", "localized"), seeds=(0,),
                      params: LocParams = LOC, time_limit_s=None,
                      workers: int | None = None) -> dict:
    """``{(bias, mode): [LocRun per seed]}`` with the odometry's heading bias set to each of
    ``biases`` (deg/m), all in one :func:`fdes_theory.sweep.sweep`."""
    from ..sweep import sweep

    keys = [(float(b), m) for b in biases for m in modes]
    seeds = list(seeds)
    tasks = [(m, s, dataclasses.replace(params, odo_heading_bias_deg_per_m=b), None, time_limit_s)
             for b, m in keys for s in seeds]
    out = sweep(_run_task, tasks, workers=workers, progress=False, label="drift")
    k = len(seeds)
    return {key: out[i * k:(i + 1) * k] for i, key in enumerate(keys)}


def observations(localized_runs, *, n: int = 25) -> tuple[np.ndarray, np.ndarray]:
    """Fig. 5.17's data: (odometry distance travelled, sqrt(xE² + yE²)) at the first ``n``
    fixes of the runs, in order (the positions where the localiser ran)."""
    d, r = [], []
    for lr in localized_runs:
        for f in lr.fixes:
            if len(d) < n:
                d.append(f.travelled_mm)
                r.append(float(hypot(f.error[0], f.error[1])))
    return np.array(d), np.array(r)


def radius_model(localized_runs, *, params: LocParams = LOC):
    """The fitted radius of uncertainty: (coefficients, distances, radii)."""
    d, r = observations(localized_runs, n=params.n_observations)
    return fit_radius(d, r, degree=params.radius_degree), d, r


def summary(lr: LocRun) -> dict:
    """The numbers reported per episode."""
    m = lr.episode.metrics
    return {"mode": lr.mode, "seed": lr.episode.seed, "reached": bool(m["reached"]),
            "collisions": int(m["COL"]), "t_nav_s": float(m["t_nav_ms"]) / 1000,
            "D_tra_mm": float(m["D_tra_mm"]), "fixes": len(lr.fixes),
            "final_error_mm": lr.final_error_mm, "goal_miss_mm": lr.goal_miss_mm,
            "odometry_heading_error_deg": lr.odometry_heading_error_deg}


@dataclass
class Study:
    """The §5.8 experiment: ``runs[mode]`` (one :class:`LocRun` per seed) and the fitted
    radius model (coefficients, and the observations it was fitted to)."""

    runs: dict
    coef: np.ndarray
    distances_mm: np.ndarray
    radii_mm: np.ndarray


def study(seeds, *, params: LocParams = LOC, time_limit_s: float | None = None,
          workers: int | None = None) -> Study:
    """Every mode of :data:`MODES` over ``seeds``: first perfect odometry, drifting odometry
    and the localiser; then the radius model fitted to the localiser's fixes
    (:func:`radius_model`), and the episodes that grow the radius by it."""
    first = runs(("ideal", "odometry", "localized"), seeds, params=params,
                 time_limit_s=time_limit_s, workers=workers)
    coef, d, r = radius_model(first["localized"], params=params)
    second = runs(("radius",), seeds, params=params, coef=coef, time_limit_s=time_limit_s,
                  workers=workers)
    return Study({**first, **second}, coef, d, r)


def replace(params: LocParams = LOC, **changes) -> LocParams:
    """A copy of ``params`` with ``changes`` (for a shorter run under test)."""
    return dataclasses.replace(params, **changes)
