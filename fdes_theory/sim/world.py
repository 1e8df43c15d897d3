"""The lab: obstacles, moving obstacles, a map, and the pymunk world the robot drives in.

Units are millimetres, seconds and degrees at every public interface (pymunk
works in radians inside). The lab of the thesis (§3.2) is 9 m × 12 m, so a
:class:`Map` defaults to 9000 × 12000 mm with its outer walls always present.

A :class:`World` is deterministic: physics steps have a fixed ``dt`` on one
thread, and all randomness comes from generators seeded by ``seed``, one per
purpose (sonar, odometry), so adding a sensor never shifts another's stream.

Examples
--------
>>> lab = Map(obstacles=(box(4500, 6000, 1000, 400),))
>>> w = World(lab, (4500, 3000, 90), seed=1)
>>> w.step(200, 0, 1.0)                      # 1 s at 200 mm/s, straight ahead
>>> x, y, theta = w.pose
>>> round(y), theta, w.collisions
(3198, 90.0, 0)
>>> w.sonar().shape
(16,)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import pymunk

from .._compiled import compiled_module
from ..errors import FDESTypeError, FDESValueError
from . import _checks
from .geometry import (
    hypot,
    is_convex,
    libm,
    outline_segments,
    points_in_polygon,
    rotate,
    segment_distance,
    signed_area,
    triangulate,
)
from .raycast import Planes, first_hits, sonar_cycle_kernel, sonar_ranges, transformed
from .robot import (
    RobotSpec,
    _checked_pose,
    _checked_ranges,
    _echo_points,
    _ray_layout,
    _sonar_rays_local,
    body_corners,
    compose,
    corrupt_ranges,
    odometry_increment,
)

__all__ = [
    "Map",
    "MovingObstacle",
    "Polygon",
    "RobotSpec",
    "World",
    "box",
    "path_position",
    "u_shape",
]

ROBOT, OBSTACLE = 1, 2          # pymunk collision types
_ROBOT_GROUP = 1                # ShapeFilter group: sonar rays ignore the robot's own shapes
_WALL_THICKNESS_MM = 200.0      # outer walls are boxes just outside the map
_RAY_BACKOFF_MM = 20.0          # rays start this far inside the body (see World.sonar)
_EPISODE_GAP_S = 0.1            # a contact episode ends after this long out of contact
_STREAMS = {"sonar": 0, "odometry": 1}   # fixed spawn keys: one random stream per purpose

try:  # pymunk's cffi module: World.step and World.pose call chipmunk directly
    from pymunk._chipmunk import ffi as _ffi
    from pymunk._chipmunk import lib as _lib

    _CP = (_ffi, _lib) if hasattr(_lib, "cpSpaceStep") else None
except ImportError:  # pragma: no cover - another pymunk layout: the public properties
    _CP = None


def _rejects(a, b) -> bool:
    """chipmunk's cpShapeFilterReject: shapes with filters a and b ignore each other."""
    return ((a.group != 0 and a.group == b.group) or (a.categories & b.mask) == 0
            or (a.mask & b.categories) == 0)


# --------------------------------------------------------------------------- shapes

@dataclass(frozen=True)
class Polygon:
    """A simple polygon (convex or not), vertices ``(x, y)`` in mm, either winding.

    Physics needs convex pieces: a non-convex polygon is triangulated
    (:meth:`convex_pieces`); the planner and the clearance use its outline
    (:attr:`edges`).

    Examples
    --------
    >>> sq = Polygon([(0, 0), (100, 0), (100, 100), (0, 100)])
    >>> sq.area, len(sq.convex_pieces())
    (10000.0, 1)
    >>> sq.contains([[50, 50], [150, 50]])
    array([ True, False])
    >>> Polygon([(0, 0), (1, 0)])
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: points: expected at least 3 vertices, got 2
    """

    points: tuple

    def __post_init__(self):
        if not _is_sequence(self.points):
            raise FDESTypeError(f"points: expected a sequence of (x, y), got "
                                f"{type(self.points).__name__}")
        pts = _checks.array(self.points, "points", (None, 2))
        if len(pts) < 3:
            raise FDESValueError(f"points: expected at least 3 vertices, got {len(pts)}")
        object.__setattr__(self, "points", tuple((float(x), float(y)) for x, y in pts))
        gaps = hypot(*(np.roll(pts, -1, axis=0) - pts).T)
        if gaps.min() <= 1e-6 * np.ptp(pts, axis=0).max():
            k = int(gaps.argmin())
            raise FDESValueError(f"points: vertices {k} and {(k + 1) % len(pts)} coincide")
        if abs(signed_area(pts)) <= 1e-9 * np.ptp(pts, axis=0).max() ** 2:
            raise FDESValueError("points: the polygon has no area")
        e = self.edges
        n = len(e)
        for i in range(n):
            others = [j for j in range(i + 2, n) if not (i == 0 and j == n - 1)]
            if others and (segment_distance(e[i, 0], e[i, 1], e[others, 0], e[others, 1])
                           == 0).any():
                raise FDESValueError("points: the outline crosses or touches itself")

    @property
    def area(self) -> float:
        """Area in mm²."""
        return abs(signed_area(self.points))

    @property
    def edges(self) -> np.ndarray:
        """Outline segments (n, 2, 2): vertex k to vertex k + 1."""
        return outline_segments(self.points)

    def convex_pieces(self) -> tuple[np.ndarray, ...]:
        """Convex pieces covering the polygon: itself if convex, else triangles."""
        p = np.asarray(self.points)
        return (p,) if is_convex(p) else tuple(triangulate(p))

    def contains(self, points) -> np.ndarray:
        """Which points (N, 2) are inside (the outline itself may fall either way)."""
        return points_in_polygon(points, self.points)

    def translated(self, dx: float, dy: float) -> Polygon:
        """The same polygon moved by (dx, dy)."""
        return Polygon(tuple((x + dx, y + dy) for x, y in self.points))


def _real(value, name: str) -> float:
    """``_checks.real(value, name)``, with a float taken as it is when finite."""
    return value if type(value) is float and math.isfinite(value) else _checks.real(value, name)


def _is_sequence(v) -> bool:
    return isinstance(v, list | tuple | np.ndarray)


def box(cx: float, cy: float, w: float, h: float, angle_deg: float = 0.0) -> Polygon:
    """A ``w × h`` rectangle centred on (cx, cy), turned by ``angle_deg``.

    Examples
    --------
    >>> box(0, 0, 200, 100).points
    ((-100.0, -50.0), (100.0, -50.0), (100.0, 50.0), (-100.0, 50.0))
    """
    cx, cy = _checks.real(cx, "cx"), _checks.real(cy, "cy")
    w = _checks.real(w, "w", low=0, strict_low=True)
    h = _checks.real(h, "h", low=0, strict_low=True)
    corners = np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / 2
    return Polygon(rotate(corners, _checks.real(angle_deg, "angle_deg")) + [cx, cy])


def u_shape(cx: float, cy: float, width: float, depth: float, thickness: float,
            opening_deg: float = 0.0) -> Polygon:
    """A U-shaped obstacle (one non-convex polygon) whose mouth faces ``opening_deg``.

    Its bounding box is ``depth`` along the opening direction by ``width``
    across it, centred on (cx, cy); the walls are ``thickness`` thick.

    Examples
    --------
    >>> u = u_shape(0, 0, width=1000, depth=800, thickness=100, opening_deg=0)
    >>> len(u.points), u.area
    (8, 240000.0)
    >>> u.contains([[0, 0], [-350, 0]])          # in the mouth; in the base
    array([False,  True])
    """
    cx, cy = _checks.real(cx, "cx"), _checks.real(cy, "cy")
    w = _checks.real(width, "width", low=0, strict_low=True)
    d = _checks.real(depth, "depth", low=0, strict_low=True)
    t = _checks.real(thickness, "thickness", low=0, strict_low=True)
    if t >= w / 2 or t >= d:
        raise FDESValueError(f"thickness: expected less than width/2 = {w / 2:g} and depth = "
                             f"{d:g}, got {t:g}")
    hd, hw = d / 2, w / 2
    local = np.array([[-hd, -hw], [hd, -hw], [hd, -hw + t], [-hd + t, -hw + t],
                      [-hd + t, hw - t], [hd, hw - t], [hd, hw], [-hd, hw]])
    return Polygon(rotate(local, _checks.real(opening_deg, "opening_deg")) + [cx, cy])


# --------------------------------------------------------------------------- moving obstacles

def path_position(waypoints, speed_mm_s: float, mode: str, t_s: float) -> np.ndarray:
    """Where a point moving at constant speed along ``waypoints`` is at time ``t_s``.

    ``"loop"`` returns from the last waypoint to the first and goes round
    again; ``"pingpong"`` goes back and forth along the open path.

    Examples
    --------
    >>> square = [(0, 0), (100, 0), (100, 100), (0, 100)]
    >>> path_position(square, 50, "loop", 3.0), path_position(square, 50, "loop", 8.0)
    (array([100.,  50.]), array([0., 0.]))
    >>> path_position([(0, 0), (100, 0)], 50, "pingpong", 3.0)
    array([50.,  0.])
    """
    try:   # a MovingObstacle's waypoints (a tuple of tuples): its path is worked out once
        p, seg, along, total = _cached_path(waypoints, mode)
    except TypeError:  # unhashable waypoints (a list, an array)
        p, seg, along, total = _path(waypoints, mode)
    if total == 0 or speed_mm_s == 0:
        return p[0].copy()
    s = speed_mm_s * max(t_s, 0.0)
    s = s % total if mode == "loop" else total - abs(s % (2 * total) - total)
    k = min(int(np.searchsorted(along, s, side="right")), len(seg) - 1)
    start = along[k] - seg[k]
    frac = 0.0 if seg[k] == 0 else (s - start) / seg[k]
    return p[k] + frac * (p[k + 1] - p[k])


def _path(waypoints, mode: str):
    """path_position's vertices (closed for ``"loop"``), segment lengths, their running
    sum and the total."""
    p = np.asarray(waypoints, dtype=float)
    if mode == "loop":
        p = np.vstack([p, p[:1]])
    seg = hypot(*np.diff(p, axis=0).T)
    out = p, seg, np.cumsum(seg)
    for a in out:
        a.flags.writeable = False
    return (*out, seg.sum())


_cached_path = functools.lru_cache(maxsize=64)(_path)


@dataclass(frozen=True)
class MovingObstacle:
    """An obstacle that travels along waypoints at constant speed (a kinematic body).

    Parameters
    ----------
    shape
        Its outline relative to its own origin; the origin follows the path.
    waypoints
        ``(x, y)`` points in the map frame; the obstacle starts at the first.
    speed_mm_s
        Constant speed along the path (0: it stands still).
    mode
        ``"loop"`` (back to the first waypoint, round again) or ``"pingpong"``.
    start_delay_s
        It waits at the first waypoint this long.

    Examples
    --------
    >>> m = MovingObstacle(box(0, 0, 300, 300), ((1000, 1000), (2000, 1000)), 100, "pingpong")
    >>> m.position_at(5.0), m.position_at(15.0)
    (array([1500., 1000.]), array([1500., 1000.]))
    """

    shape: Polygon
    waypoints: tuple
    speed_mm_s: float
    mode: str = "loop"
    start_delay_s: float = 0.0

    def __post_init__(self):
        if not isinstance(self.shape, Polygon):
            raise FDESTypeError(f"shape: expected a Polygon, got {type(self.shape).__name__}")
        wp = _checks.array(self.waypoints, "waypoints", (None, 2))
        if len(wp) == 0:
            raise FDESValueError("waypoints: expected at least one (x, y)")
        object.__setattr__(self, "waypoints", tuple((float(x), float(y)) for x, y in wp))
        _checks.real(self.speed_mm_s, "speed_mm_s", low=0)
        if self.mode not in ("loop", "pingpong"):
            raise FDESValueError(f"mode: expected 'loop' or 'pingpong', got {self.mode!r}")
        _checks.real(self.start_delay_s, "start_delay_s", low=0)

    def position_at(self, t_s: float) -> np.ndarray:
        """The obstacle's origin at time ``t_s``."""
        return path_position(self.waypoints, self.speed_mm_s, self.mode,
                             t_s - self.start_delay_s)


# --------------------------------------------------------------------------- map

@dataclass(frozen=True)
class Map:
    """The lab: a ``width × height`` mm rectangle with walls, static and moving obstacles.

    Examples
    --------
    >>> m = Map(obstacles=(box(4500, 6000, 1000, 1000),))
    >>> m.static_segments().shape            # 4 walls + 4 box edges
    (8, 2, 2)
    >>> m.in_obstacle([[4500, 6000], [100, 100]])
    array([ True, False])
    """

    width_mm: float = 9000.0
    height_mm: float = 12000.0
    obstacles: tuple = ()
    moving: tuple = ()

    def __post_init__(self):
        _checks.real(self.width_mm, "width_mm", low=0, strict_low=True)
        _checks.real(self.height_mm, "height_mm", low=0, strict_low=True)
        for name, kind in (("obstacles", Polygon), ("moving", MovingObstacle)):
            value = getattr(self, name)
            if isinstance(value, kind):
                value = (value,)
            if not isinstance(value, list | tuple):
                raise FDESTypeError(f"{name}: expected a tuple of {kind.__name__}, got "
                                    f"{type(value).__name__}")
            for k, v in enumerate(value):
                if not isinstance(v, kind):
                    raise FDESTypeError(f"{name}[{k}]: expected a {kind.__name__}, got "
                                        f"{type(v).__name__}")
            object.__setattr__(self, name, tuple(value))

    @property
    def walls(self) -> np.ndarray:
        """The four inner faces of the outer walls, (4, 2, 2)."""
        w, h = self.width_mm, self.height_mm
        return outline_segments([[0, 0], [w, 0], [w, h], [0, h]])

    def static_segments(self) -> np.ndarray:
        """Walls and static obstacle outlines as segments (M, 2, 2)."""
        return np.concatenate([self.walls] + [o.edges for o in self.obstacles])

    def in_obstacle(self, points) -> np.ndarray:
        """Which points (N, 2) lie inside a static obstacle or outside the walls."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        out = ~((p[:, 0] > 0) & (p[:, 0] < self.width_mm) & (p[:, 1] > 0)
                & (p[:, 1] < self.height_mm))
        for o in self.obstacles:
            out |= o.contains(p)
        return out


# --------------------------------------------------------------------------- world

_CHUNK = 512                    # poses per block in World.clearances (bounds the memory)


def _after_step(space):
    """What pymunk's Space.step does after chipmunk's step: add and remove the objects
    queued during it, then run (and forget) the post-step callbacks."""
    space.add(*space._add_later)
    space._add_later.clear()
    removed = set()
    while space._remove_later:
        to_remove, _ = space._remove_later.popitem()
        if to_remove not in removed:
            removed.add(to_remove)
            space._remove(to_remove)
    for key in space._post_step_callbacks:
        space._post_step_callbacks[key](space)
    space._post_step_callbacks.clear()


@functools.lru_cache(maxsize=16)
def _wall_boxes(w, h) -> tuple:
    """The four walls around a w × h lab, outside it (worked out once per size)."""
    t = _WALL_THICKNESS_MM
    return (box(w / 2, -t / 2, w + 2 * t, t), box(w / 2, h + t / 2, w + 2 * t, t),
            box(-t / 2, h / 2, t, h), box(w + t / 2, h / 2, t, h))


@functools.lru_cache(maxsize=256)
def _convex_pieces(poly: Polygon) -> tuple:
    """``poly.convex_pieces()``, worked out once per polygon (a Polygon is frozen)."""
    return poly.convex_pieces()


_CLEARANCE_KERNEL = []  # [the compiled static clearances, or None] once looked up


def _clearance_kernel():
    """The compiled clearances of a static scene, or None without numba (or with
    ``FDES_NUMBA=0``)."""
    if not _CLEARANCE_KERNEL:
        m = compiled_module("sim._clearance_kernel")
        _CLEARANCE_KERNEL[:] = [None if m is None else m.kernel]
    return _CLEARANCE_KERNEL[0]


def _point_distances(px, py, ax, ay, abx, aby, den):
    """``point_segment_distance`` of points (P, N) to segments a–a+ab (P, K), per row:
    (P, N, K). A leading 1 broadcasts (the static segments, the same for every pose)."""
    px, py = px[:, :, None], py[:, :, None]
    ax, ay, abx, aby, den = (v[:, None, :] for v in (ax, ay, abx, aby, den))
    t = np.minimum(np.maximum(((px - ax) * abx + (py - ay) * aby) / den, 0.0), 1.0)  # clip
    return hypot(px - (ax + t * abx), py - (ay + t * aby))


def _inside(qx, qy, ax, ay):
    """``points_in_polygon`` per row: points (P, V) in the polygons with vertices (P, n):
    (P, V). A leading 1 broadcasts."""
    bx, by = np.roll(ax, -1, axis=-1)[:, None, :], np.roll(ay, -1, axis=-1)[:, None, :]
    ax, ay = ax[:, None, :], ay[:, None, :]
    x, y = qx[:, :, None], qy[:, :, None]
    straddles = (ay > y) != (by > y)
    dy = np.where(straddles, by - ay, 1.0)
    x_cross = ax + (y - ay) * (bx - ax) / dy
    return (straddles & (x < x_cross)).sum(axis=-1) % 2 == 1


def _outline(x, y):
    """The closed outline through vertices (P, n) as segments: starts, ends, differences
    and point_segment_distance's denominators (|ab|², 1 where it is 0), each (P, n).
    Outlines join along the last axis (``_join``)."""
    bx, by = np.roll(x, -1, axis=-1), np.roll(y, -1, axis=-1)
    abx, aby = bx - x, by - y
    den = abx * abx + aby * aby
    return x, y, bx, by, abx, aby, np.where(den > 0, den, 1.0)


def _join(*outlines):
    """Several ``_outline`` tuples (with the same leading length) as one."""
    return tuple(np.concatenate(parts, axis=-1) for parts in zip(*outlines))


def _least_distances(body, segs):
    """For each row, the least distance between the body's outline (P, 4) and the
    segments ``segs`` (P or 1, K), both ``_outline`` tuples: the same number as
    ``segment_distance(...).min()`` over every pair of segments. The body's segment ends
    are its corners, so the least distance is 0 if two segments cross properly, else the
    least distance from a corner to a segment or from a segment's end to a body side.
    The segments must form closed outlines (``_outline``, ``_join``): their ends are then
    their starts."""
    px, py, p1x, p1y, ux, uy, uden = body
    ax, ay, bx, by, vx, vy, vden = segs
    # proper crossings, as geometry._cross of the same differences
    p0x, p0y, p1x, p1y = (v[:, :, None] for v in (px, py, p1x, p1y))
    u0x, u0y = ux[:, :, None], uy[:, :, None]
    qax, qay, qbx, qby, qvx, qvy = (v[:, None, :] for v in (ax, ay, bx, by, vx, vy))
    o1 = u0x * (qay - p0y) - u0y * (qax - p0x)
    o2 = u0x * (qby - p0y) - u0y * (qbx - p0x)
    o3 = qvx * (p0y - qay) - qvy * (p0x - qax)
    o4 = qvx * (p1y - qay) - qvy * (p1x - qax)
    crossing = ((o1 * o2 < 0) & (o3 * o4 < 0)).any(axis=(1, 2))
    d1 = _point_distances(px, py, ax, ay, vx, vy, vden).min(axis=(1, 2))
    # the segments' ends: each end of a closed outline is the start of the next segment
    d2 = _point_distances(ax, ay, px, py, ux, uy, uden).min(axis=(1, 2))
    return np.where(crossing, 0.0, np.minimum(d1, d2))


def _least_distances_near(body, segs, x, y, radius):
    """``_least_distances(body, segs)`` for segments ``segs`` (1, K) shared by every row,
    computed on the segments that can hold the least distance only.

    Every point of the body lies within ``radius`` of its centre (x, y) (P, 1), so a
    segment farther than δ + 2·radius from the centre, δ the centre's distance to the
    nearest segment, is farther from the body than that nearest segment is (1 mm more
    covers rounding): it can neither cross the body nor hold the least distance, and its
    start (another segment's end) is as far. The least distance over the other segments
    is the same number, from the same operations on the same pairs.
    """
    ax, ay, _, _, vx, vy, vden = segs
    near = _point_distances(x, y, ax, ay, vx, vy, vden)[:, 0, :]      # (P, K)
    rows, cols = np.nonzero(near <= near.min(axis=1, keepdims=True) + (2 * radius + 1.0))
    pairs = _least_distances(tuple(v[rows] for v in body),             # one row a pair
                             tuple(v[0, cols, None] for v in segs))
    first = np.flatnonzero(np.concatenate(([True], rows[1:] != rows[:-1])))
    return np.minimum.reduceat(pairs, first)      # rows are in order, each at least once


class World:
    """A pymunk simulation of one robot in a :class:`Map`.

    The robot is a dynamic box driven, as in pymunk's tank example, by a
    kinematic control body through a PivotJoint and a GearJoint with no
    position correction (``max_bias = 0``) and large but finite forces: in
    free space it follows the commanded (v, Ω) within one ``dt``; against an
    obstacle the contact, whose force is unlimited, stops it.

    Parameters
    ----------
    map
        The lab.
    start_pose
        ``(x_mm, y_mm, theta_deg)``; the body must lie inside the walls,
        clear of every obstacle.
    seed
        Seeds every random stream (sonar noise, odometry drift).
    robot
        The robot's spec.
    dt
        Physics time step, s. :meth:`step` runs whole multiples of it.

    Examples
    --------
    >>> w = World(Map(), (1000, 1000, 0), seed=0, robot=RobotSpec().without_noise())
    >>> w.step(0, 90, 1.0)                   # turn on the spot at 90 deg/s
    >>> round(w.pose[2]), round(w.time_s, 6)
    (89, 1.0)
    >>> np.allclose(w.odometry(), w.pose)
    True
    """

    def __init__(self, map: Map, start_pose, *, seed, robot: RobotSpec | None = None,
                 dt: float = 0.01):
        if not isinstance(map, Map):
            raise FDESTypeError(f"map: expected a Map, got {type(map).__name__}")
        robot = RobotSpec() if robot is None else robot
        if not isinstance(robot, RobotSpec):
            raise FDESTypeError(f"robot: expected a RobotSpec, got {type(robot).__name__}")
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
            raise FDESTypeError(f"seed: expected an integer, got {type(seed).__name__} {seed!r}")
        if seed < 0:
            raise FDESValueError(f"seed: expected an integer ≥ 0, got {seed}")
        self.map, self.robot, self.seed = map, robot, int(seed)
        self.dt = _checks.real(dt, "dt", low=0, strict_low=True)
        x, y, theta = _checks.pose(start_pose, "start_pose")

        self.space = space = pymunk.Space()       # not threaded: Space.threads == 1
        space.gravity = (0.0, 0.0)
        self._add_static(space)
        self._moving = [self._add_moving(space, m) for m in map.moving]
        self._body, self._control = self._add_robot(space, x, y, theta)
        self._physics = self._physics_step()      # Space.step(dt), see _physics_step

        self._steps = 0
        self._collisions = 0
        self._touching = 0
        self._contact_ended = -np.inf   # step at which the robot last stopped touching anything
        space.on_collision(ROBOT, OBSTACLE, begin=self._on_begin, separate=self._on_separate)
        self._rng = {name: np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(k,)))
                     for name, k in _STREAMS.items()}
        self._odometry = self.pose
        self._query_filter = pymunk.ShapeFilter(group=_ROBOT_GROUP)
        self._static_planes = None      # (number of static shapes, their Planes)
        self._local_planes = {}         # a moving shape: its Planes in its body's frame
        m, spread = _ray_layout(robot)
        self._ray_layout = m[:, 0, None], m[:, 1, None], m[:, 2, None], spread, m
        self._rays = _sonar_rays_local(robot)
        self._dead = np.zeros(robot.n_sonars, dtype=bool)      # the compiled sonar's mask
        self._dead[list(robot.dead_sonars)] = True
        # static geometry for clearances(), rows of length 1 that broadcast over poses
        outlines = [np.asarray(o.points) for o in map.obstacles]
        self._static_outlines = [(p[None, :, 0], p[None, :, 1]) for p in outlines]
        self._static_segs = _join(*[_outline(p[None, :, 0], p[None, :, 1])
                                    for p in [map.walls[:, 0]] + outlines])
        vertices = np.concatenate(outlines) if outlines else np.zeros((0, 2))
        self._static_vertices = vertices[None, :, 0], vertices[None, :, 1]
        hl, hw = robot.length_mm / 2, robot.width_mm / 2     # body_corners' local corners
        self._body_local = np.array([hl, hl, -hl, -hl]), np.array([-hw, hw, hw, -hw])
        self._body_radius = math.sqrt(hl * hl + hw * hw)     # every body point is this near
        self._clearance_arrays = None   # the static scene for the compiled clearances

        corners = body_corners(robot, self.pose)
        if map.in_obstacle(corners).any() or self.clearance() <= 0:
            raise FDESValueError(f"start_pose: the robot at {(x, y, theta)} overlaps a wall or "
                                 "an obstacle")

    # -- construction -------------------------------------------------------------------
    def _add_static(self, space):
        walls = _wall_boxes(self.map.width_mm, self.map.height_mm)
        for poly in walls + tuple(self.map.obstacles):
            for piece in _convex_pieces(poly):
                space.add(self._shape(space.static_body, piece))

    def _add_moving(self, space, m: MovingObstacle):
        body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body.position = tuple(m.position_at(0.0))
        space.add(body, *[self._shape(body, p) for p in m.shape.convex_pieces()])
        return body, m

    @staticmethod
    def _shape(body, vertices):
        shape = pymunk.Poly(body, [tuple(v) for v in vertices])
        shape.collision_type, shape.friction, shape.elasticity = OBSTACLE, 0.5, 0.0
        return shape

    def _add_robot(self, space, x, y, theta):
        spec = self.robot
        size = (spec.length_mm, spec.width_mm)
        body = pymunk.Body(spec.mass_kg, pymunk.moment_for_box(spec.mass_kg, size))
        body.position, body.angle = (x, y), math.radians(theta)
        shape = pymunk.Poly.create_box(body, size)
        shape.collision_type, shape.friction, shape.elasticity = ROBOT, 0.5, 0.0
        shape.filter = pymunk.ShapeFilter(group=_ROBOT_GROUP)
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        control.position, control.angle = (x, y), math.radians(theta)
        pivot = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
        pivot.max_bias = 0.0                          # match velocities only
        pivot.max_force = spec.mass_kg * 1e5          # ≈ 10 g: a new speed within a few ms
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = body.moment * 1e4            # angular acceleration up to 1e4 rad/s²
        space.add(body, shape, control, pivot, gear)
        return body, control

    def _on_begin(self, arbiter, space, data):
        # A new episode needs a real gap: on impact the contact flickers (touch, bounce
        # off by a hundredth of a mm, touch again) and that is one collision.
        if self._touching == 0 and (self._steps - self._contact_ended) * self.dt > _EPISODE_GAP_S:
            self._collisions += 1
        self._touching += 1

    def _on_separate(self, arbiter, space, data):
        self._touching = max(0, self._touching - 1)
        if self._touching == 0:
            self._contact_ended = self._steps

    # -- state ---------------------------------------------------------------------------
    @property
    def pose(self) -> tuple[float, float, float]:
        """True pose ``(x_mm, y_mm, theta_deg)``, theta in (−180, 180]."""
        if _CP is None:  # pragma: no cover - another pymunk layout: the public properties
            p, angle = self._body.position, self._body.angle
        else:            # the same chipmunk calls, without the Vec2d
            p, angle = _CP[1].cpBodyGetPosition(self._body._body), _CP[1].cpBodyGetAngle(
                self._body._body)
        # wrap_deg(np.degrees(angle)) on one number, in math: the same IEEE operations
        return float(p.x), float(p.y), 180.0 - (180.0 - math.degrees(angle)) % 360.0

    @property
    def body(self) -> pymunk.Body:
        """The robot's pymunk body, for attaching constraints (such as a tow rope)."""
        return self._body

    @property
    def time_s(self) -> float:
        """Simulated time: the number of physics steps times ``dt``."""
        return self._steps * self.dt

    @property
    def collisions(self) -> int:
        """Contact episodes so far.

        An episode begins when the robot, after at least 0.1 s touching nothing,
        touches a wall or an obstacle; touching several shapes at once, or
        sliding from one piece of an obstacle to the next, is one episode.
        """
        return self._collisions

    @property
    def in_contact(self) -> bool:
        """Whether the robot touches a wall or an obstacle now."""
        return self._touching > 0

    @property
    def moving_positions(self) -> np.ndarray:
        """Current origins (n, 2) of the moving obstacles."""
        return np.array([[b.position.x, b.position.y] for b, _ in self._moving]).reshape(-1, 2)

    def obstacle_outlines(self) -> list[np.ndarray]:
        """Outlines (n_k, 2) of the static obstacles and, where they are now, the moving ones."""
        static = [np.asarray(o.points) for o in self.map.obstacles]
        moving = [np.asarray(m.shape.points) + [b.position.x, b.position.y]
                  for b, m in self._moving]
        return static + moving

    # -- acting --------------------------------------------------------------------------
    def step(self, v_mm_s: float, omega_deg_s: float, duration_s: float) -> None:
        """Drive with (v, Ω) for ``round(duration_s / dt)`` physics steps (at least one).

        Commands are clipped to the spec's ``max_speed_mm_s`` and
        ``max_omega_deg_s``. The robot's velocity responds within one step;
        read :attr:`time_s` for the time actually simulated.
        """
        spec = self.robot
        v_max, w_max = spec.max_speed_mm_s, spec.max_omega_deg_s
        v = min(max(_real(v_mm_s, "v_mm_s"), -v_max), v_max)
        omega = math.radians(min(max(_real(omega_deg_s, "omega_deg_s"), -w_max), w_max))
        duration = _real(duration_s, "duration_s")
        if not duration > 0:
            _checks.real(duration_s, "duration_s", low=0, strict_low=True)   # raises
        n = max(1, round(duration / self.dt))
        noise = self._rng["odometry"].standard_normal((n, 2))
        if _CP is None:  # pragma: no cover - another pymunk layout: the public properties
            self._control.angular_velocity = omega
            self._step_public(v, noise)
            return
        _CP[1].cpBodySetAngularVelocity(self._control._body, omega)   # the property's call
        dt, spec = self.dt, self.robot
        body, control = self._body._body, self._control._body
        moving = [(b._body, m) for b, m in self._moving]
        lib = _CP[1]
        # the same chipmunk calls as pymunk's properties, without the Vec2d
        get_position, get_angle = lib.cpBodyGetPosition, lib.cpBodyGetAngle
        set_velocity = lib.cpBodySetVelocity
        physics = self._physics
        # scalars through math (the same IEEE functions numpy applies to one number);
        # odometry_increment and compose written out, the same operations in the same order
        cos, sin, sqrt, degrees, radians = math.cos, math.sin, math.sqrt, math.degrees, math.radians
        slip = 1.0 + spec.odo_slip
        sd_t, sd_r = spec.odo_trans_sd_mm_per_m, spec.odo_rot_sd_deg_per_rev
        bias = spec.odo_heading_bias_deg_per_m
        ox, oy, oth = self._odometry
        p0, a0 = get_position(body), get_angle(body)
        for n_t, n_r in noise.tolist():
            if moving:
                t_next = (self._steps + 1) * dt
                for mbody, m in moving:
                    (tx, ty), q = m.position_at(t_next), get_position(mbody)
                    set_velocity(mbody, ((tx - q.x) / dt, (ty - q.y) / dt))
            c, s = cos(a0), sin(a0)
            set_velocity(control, (v * c, v * s))
            physics(dt)
            self._steps += 1
            p1, a1 = get_position(body), get_angle(body)   # the next step starts here
            dx, dy = p1.x - p0.x, p1.y - p0.y
            forward, lateral, turn = c * dx + s * dy, -s * dx + c * dy, degrees(a1 - a0)
            f = slip * forward + sd_t * sqrt(abs(forward) / 1000.0) * n_t
            t = (slip * turn + sd_r * sqrt(abs(turn) / 360.0) * n_r
                 + bias * forward / 1000.0)
            a = radians(oth)
            co, so = cos(a), sin(a)
            ox, oy, oth = (ox + (co * f - so * lateral), oy + (so * f + co * lateral),
                           180.0 - (180.0 - (oth + t)) % 360.0)
            self._odometry = (ox, oy, oth)
            p0, a0 = p1, a1

    def _step_public(self, v, noise):  # pragma: no cover - another pymunk layout
        """step()'s physics steps through pymunk's public properties."""
        spec, dt, space = self.robot, self.dt, self.space
        body, control = self._body, self._control
        p0, a0 = body.position, body.angle
        for row in noise.tolist():
            if self._moving:
                t_next = (self._steps + 1) * dt
                for mbody, m in self._moving:
                    (tx, ty), q = m.position_at(t_next), mbody.position
                    mbody.velocity = ((tx - q.x) / dt, (ty - q.y) / dt)
            c, s = math.cos(a0), math.sin(a0)
            control.velocity = (v * c, v * s)
            space.step(dt)
            self._steps += 1
            p1, a1 = body.position, body.angle
            dx, dy = p1.x - p0.x, p1.y - p0.y
            measured = odometry_increment(spec, c * dx + s * dy, -s * dx + c * dy,
                                          math.degrees(a1 - a0), row)
            self._odometry = compose(self._odometry, *measured)
            p0, a0 = p1, a1

    def _physics_step(self):
        """``Space.step`` as a function of dt: chipmunk's cpSpaceStep called directly, with
        what Space.step does around it (the space locked during the step, the objects
        added, removed or called back meanwhile handled after it), or Space.step itself
        when the space is threaded, has bodies to check, or is not pymunk's layout."""
        space = self.space
        if (_CP is None or space.threaded or not all(
                hasattr(space, a) for a in ("_bodies_to_check", "_locked", "_removed_shapes",
                                            "_add_later", "_remove_later",
                                            "_post_step_callbacks", "_space"))):
            return space.step
        cp_step, cspace = _CP[1].cpSpaceStep, space._space

        def physics(dt):
            if space._bodies_to_check:   # new bodies: Space.step checks their masses
                space.step(dt)
                return
            space._locked = True
            try:
                cp_step(cspace, dt)
                space._removed_shapes.clear()
            finally:
                space._locked = False
            if space._add_later or space._remove_later or space._post_step_callbacks:
                _after_step(space)

        return physics

    # -- sensing -------------------------------------------------------------------------
    def sonar(self) -> np.ndarray:
        """Noisy ranges (S,) in mm, one per sonar, from each sonar's mount.

        Each sonar casts ``rays_per_beam`` rays over its cone (segment queries
        that ignore the robot's own shape) and reads the shortest hit, then
        :func:`~fdes_theory.sim.robot.corrupt_ranges` adds the noise. Rays
        start 20 mm inside the body so a robot pressed against a wall (a
        fraction of a mm of overlap) still sees it at range ≈ 0.
        """
        return self._sonar()[0]

    def _sonar(self, pose=None):
        """:meth:`sonar`, and with ``pose`` (checked) also :meth:`sonar_points` of its
        ranges seen from there: ``(ranges, points or None)``.

        The rays' directions are their robot-frame unit vectors (cosine and sine of the
        sonar's heading plus the ray's offset, worked out once) turned by the pose's
        heading, and every ray of the cycle is cast at once by
        :func:`~fdes_theory.sim.raycast.sonar_ranges` (chipmunk's polygon query,
        vectorised or compiled): only + − × ÷, comparisons and the C library's cos and
        sin of the heading, so the ranges do not depend on numpy's choice of SIMD code.
        """
        spec = self.robot
        x, y, theta = self.pose
        a = math.radians(theta)
        c, s = math.cos(a), math.sin(a)
        kernel = sonar_cycle_kernel()
        if kernel is not None:   # the same numbers as below, in one compiled call
            rng, n = self._rng["sonar"], spec.n_sonars
            gauss, u = rng.standard_normal(n), rng.random((3, n))   # corrupt_ranges' draws
            p = (x, y, theta) if pose is None else pose
            e = math.radians(p[2])
            ranges, points = np.empty(n), np.empty((n, 2))
            mx, my, ux, uy, hx, hy = self._rays
            k = kernel(self._scene_planes().data, x, y, c, s, mx, my, ux, uy, _RAY_BACKOFF_MM,
                       spec.sonar_range_mm + _RAY_BACKOFF_MM, spec.sonar_range_mm, gauss, u,
                       spec.range_sd_mm, spec.spurious_prob, spec.dropout_prob, self._dead,
                       p[0], p[1], math.cos(e), math.sin(e), hx, hy, ranges, points)
            return ranges, (None if pose is None else points[:k])
        true = sonar_ranges(self._scene_planes(), x, y, c, s, self._rays, _RAY_BACKOFF_MM,
                            spec.sonar_range_mm)
        ranges = corrupt_ranges(spec, true, self._rng["sonar"])
        if pose is None:
            return ranges, None
        return ranges, _echo_points(spec, spec.sonar_range_mm, ranges, pose)

    def _sonar_constants(self):
        """What :meth:`_sonar`'s compiled reading takes that never changes: the rays
        (mx, my, ux, uy, hx, hy), (back-off, reach, range, range sd, spurious and dropout
        probabilities) as an array, and the dead sonars' mask."""
        spec = self.robot
        sonar = np.array([_RAY_BACKOFF_MM, spec.sonar_range_mm + _RAY_BACKOFF_MM,
                          spec.sonar_range_mm, spec.range_sd_mm, spec.spurious_prob,
                          spec.dropout_prob])
        return self._rays, sonar, self._dead

    def _scene_planes(self) -> Planes:
        """The planes of every shape a sonar ray can hit now: the static ones (worked out
        once) and those of the other bodies (moving obstacles, a box) where they are,
        less the shapes the rays' filter rejects (the robot's group)."""
        space = self.space
        if self._static_planes is None or self._static_planes[0] != len(space.static_body.shapes):
            shapes = [sh for sh in space.static_body.shapes if isinstance(sh, pymunk.Poly)]
            self._static_planes = (len(space.static_body.shapes),
                                   Planes.of([[tuple(v) for v in sh.get_vertices()]
                                              for sh in shapes]))
        static = self._static_planes[1]
        if len(space.shapes) == self._static_planes[0] + len(self._body.shapes):
            return static   # no other body has a shape (a Chapter 5 lab without movers)
        flt = self._query_filter
        moving = []
        # the shapes of the space's other bodies (the static body is not among them),
        # body by body: in a Chapter 5 lab the robot and its control body only
        for sh in (sh for body in space.bodies if body is not self._body for sh in body.shapes):
            if (sh.space is not space or not isinstance(sh, pymunk.Poly) or sh.sensor
                    or _rejects(sh.filter, flt)):
                continue
            body = sh.body
            local = self._local_planes.get(sh)
            if local is None:
                local = self._local_planes[sh] = Planes.of([[tuple(v)
                                                             for v in sh.get_vertices()]])
            rot, pos, cog = body.rotation_vector, body.position, body.center_of_gravity
            tx = pos.x - (cog.x * rot.x - cog.y * rot.y)      # chipmunk's body transform
            ty = pos.y - (cog.x * rot.y + cog.y * rot.x)
            moving.append(transformed(local, rot.x, rot.y, tx, ty))
        return Planes.join(static, *moving) if moving else static

    def _first_hits(self, starts, ends) -> np.ndarray:
        """``alpha`` of the first hit of each ray (S, R) (inf: no hit), robot ignored:
        :func:`~fdes_theory.sim.raycast.first_hits` of the rays from ``starts`` to
        ``ends``, (2, S, R) arrays of x then y."""
        return first_hits(self._scene_planes(), starts[0], starts[1], ends[0], ends[1])

    def _first_hits_chipmunk(self, starts, ends) -> np.ndarray:
        """:meth:`_first_hits` by chipmunk's own ``Space.segment_query_first``, one ray at a
        time (the reference the tests compare the vectorised cast with)."""
        space, flt = self.space, self._query_filter
        shape = np.shape(starts)[1:]
        rays = zip(zip(*np.reshape(starts, (2, -1)).tolist()),
                   zip(*np.reshape(ends, (2, -1)).tolist()))
        hits = [space.segment_query_first(a, b, 0.0, flt) for a, b in rays]
        return np.array([np.inf if h is None else h.alpha for h in hits]).reshape(shape)

    def sonar_points(self, ranges, pose=None) -> np.ndarray:
        """Map-frame points (K, 2) of the echoes shorter than the maximum range.

        ``pose`` defaults to the true pose; pass :meth:`odometry` to see the
        echoes where the robot believes they are.
        """
        p = self.pose if pose is None else _checked_pose(pose)
        return _echo_points(self.robot, self.robot.sonar_range_mm,
                            _checked_ranges(ranges, self.robot.n_sonars), p)

    def odometry(self) -> tuple[float, float, float]:
        """The odometry's estimate of the pose: the true motion integrated with drift."""
        return self._odometry

    def clearance(self) -> float:
        """True distance (mm) from the robot's body to the nearest wall or obstacle.

        The least distance between the body's outline and every wall and
        obstacle outline (moving ones where they are now); 0 when they touch
        or overlap. This is D_obs(k) of §5.5.
        """
        if not self._moving and _clearance_kernel() is not None:
            return float(self.clearances(np.array([self.pose]))[0])
        return float(self._clearances(np.array([self.pose]), self.moving_positions[None])[0])

    def clearances(self, poses, moving_positions=None) -> np.ndarray:
        """:meth:`clearance` with the robot at each of ``poses`` (K, 3), all at once.

        ``moving_positions`` (K, n, 2) puts the n moving obstacles' origins
        where they were at each pose (default: where they are now), so an
        episode's D_obs can be computed after it from its log. Each value is
        the same number :meth:`clearance` gives at that pose, to the last digit
        (the same operations on the same numbers, one pose per row).

        Examples
        --------
        >>> w = World(Map(), (4500, 11000, 90), seed=0)
        >>> w.clearances([(4500, 11000, 90), (1000, 1000, 0)])
        array([750., 750.])
        >>> float(w.clearances([w.pose])[0]) == w.clearance()
        True
        """
        p = _checks.array(poses, "poses", (None, 3))
        n = len(self._moving)
        if moving_positions is None:
            mov = np.broadcast_to(self.moving_positions, (len(p), n, 2))
        else:
            mov = _checks.array(moving_positions, "moving_positions", (len(p), n, 2))
        out = np.empty(len(p))
        kernel = None if n else _clearance_kernel()
        if kernel is not None:      # a static scene: every pose in one compiled loop
            kernel(np.ascontiguousarray(p), *self._clearance_scene(), out)
            return out
        for k in range(0, len(p), _CHUNK):
            out[k:k + _CHUNK] = self._clearances(p[k:k + _CHUNK], mov[k:k + _CHUNK])
        return out

    def _clearance_scene(self):
        """The static scene as :mod:`fdes_theory.sim._clearance_kernel` takes it (the body's
        corners, the segments (7, K), the vertices (2, V), the outlines (2, W) and where
        each starts, the body's radius), worked out once."""
        scene = self._clearance_arrays      # (not self.__dict__: reading it slows every
        if scene is None:                  # attribute of the World in CPython 3.11+)
            outlines = [np.concatenate(o, axis=0) for o in self._static_outlines]  # (2, n)
            starts = np.cumsum([0] + [o.shape[1] for o in outlines]).astype(np.int64)
            scene = self._clearance_arrays = (
                *self._body_local, np.concatenate(self._static_segs, axis=0),
                np.concatenate(self._static_vertices, axis=0),
                np.concatenate(outlines, axis=1) if outlines else np.zeros((2, 0)), starts,
                self._body_radius)
        return scene

    def _clearances(self, p, mov) -> np.ndarray:
        """clearances() of one block of poses (P, 3), moving origins (P, n, 2)."""
        x, y = p[:, :1], p[:, 1:2]
        a = np.radians(p[:, 2:])                      # x·(π/180), as math.radians
        c, s = libm(math.cos, a), libm(math.sin, a)
        lx, ly = self._body_local                     # body_corners: rotate, then shift
        cx, cy = c * lx - s * ly + x, s * lx + c * ly + y
        body = _outline(cx, cy)
        d = _least_distances_near(body, self._static_segs, x, y, self._body_radius)
        vx, vy = self._static_vertices
        inside = _inside(vx, vy, cx, cy).any(axis=1)  # an obstacle vertex in the body
        for ox, oy in self._static_outlines:          # the centre in an obstacle
            inside |= _inside(x, y, ox, oy)[:, 0]
        for j, (_, m) in enumerate(self._moving):
            shape = np.asarray(m.shape.points)
            mx, my = shape[:, 0] + mov[:, j, :1], shape[:, 1] + mov[:, j, 1:]
            d = np.minimum(d, _least_distances(body, _outline(mx, my)))
            inside |= _inside(mx, my, cx, cy).any(axis=1) | _inside(x, y, mx, my)[:, 0]
        # One inside the other, with no outlines crossing: the distance is 0 as well.
        return np.where(inside, 0.0, d)
