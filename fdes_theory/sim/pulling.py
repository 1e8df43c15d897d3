"""Chapter 6's world: a light box with an anchor, a tow rope, and a pan–tilt bearing camera.

The thesis's robot fastens itself to a cardboard box (0.5 kg, wrapped in red
paper) by a strip of hook tape on one side of the box, the *anchor*, and then
pulls it (§6.2, §6.5). Here:

- the box is a dynamic pymunk body with floor friction (a pivot and a gear
  joint to the static body with no position correction and a force limit of
  μ m g, pymunk's top-down friction);
- anchoring creates a tow rope, a :class:`pymunk.SlideJoint` from the robot's
  centre to the anchor, once the robot's front touches the tape squarely
  (:meth:`PullingWorld.try_fasten`). The anchored box joins the robot's shape
  group: it no longer collides with the robot, and the sonar no longer sees it
  (the rear sonars would otherwise read the towed box as an obstacle);
- the camera (:meth:`PullingWorld.look`) pans towards where it is told, sees
  within its field of view, and reports the *bearings* of the box's centroid
  and of the anchor, with Gaussian noise, or nothing when a ray from the
  camera to the target meets another shape (occlusion) or the tape faces away;
- the camera also gives the box's angular half-width (:attr:`Sighting.extent`):
  the sonars whose beams overlap it are the box's (:func:`box_sonars`);
- ranges come, as in the thesis, from correlating a bearing with the sonar
  ring (:func:`correlate`): the reading of the sonar whose axis is nearest to
  the bearing. An obstacle between the robot and the box is therefore read as
  the box (the limitation of Case II, §6.5).

Units: mm, s, degrees; bearings are in the robot frame (0 = straight ahead,
counter-clockwise positive).

Examples
--------
>>> from fdes_theory.sim.world import Map
>>> w = PullingWorld(Map(4000, 4000), (1000, 2000, 0), (2000, 2000, 0), seed=0)
>>> s = w.look(0.0)
>>> abs(s.centroid) < 3, abs(s.anchor) < 3     # box ahead, its anchor facing the robot
(True, True)
>>> w.anchored
False
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from ..errors import FDESTypeError, FDESValueError
from . import _checks
from .geometry import points_in_polygon, rotate, wrap_deg
from .robot import RobotSpec, body_corners
from .world import OBSTACLE, Map, World

__all__ = ["BOX", "BoxSpec", "BearingCameraSpec", "PullingWorld", "Sighting", "box_sonars",
           "correlate"]

BOX = 3                         # pymunk collision type of the box
_GRAVITY_MM_S2 = 9810.0
_CAMERA_STREAM = 60             # spawn key of the camera's noise (World uses 0 and 1)


@dataclass(frozen=True)
class BoxSpec:
    """The box and its anchor (chosen: the thesis gives only the 0.5 kg mass, §6.5).

    The anchor is a strip of tape ``anchor_width_mm`` wide centred on the box's
    face at local −x (its outward normal points along the box's heading + 180°).
    """

    length_mm: float = 400.0
    width_mm: float = 400.0
    mass_kg: float = 0.5
    floor_mu: float = 0.5
    anchor_width_mm: float = 240.0
    rope_mm: float = 350.0       # from the robot's centre to the anchor: 100 mm behind its back
    fasten_mm: float = 40.0      # the tape fastens when the robot's front is this close ...
    fasten_deg: float = 30.0     # ... and square to the tape within this angle

    def __post_init__(self):
        for name in ("length_mm", "width_mm", "mass_kg", "anchor_width_mm", "rope_mm",
                     "fasten_mm"):
            _checks.real(getattr(self, name), name, low=0, strict_low=True)
        _checks.real(self.floor_mu, "floor_mu", low=0)
        _checks.real(self.fasten_deg, "fasten_deg", low=0, high=90)
        if self.anchor_width_mm > self.width_mm:
            raise FDESValueError(f"anchor_width_mm: expected at most width_mm = "
                                 f"{self.width_mm:g}, got {self.anchor_width_mm:g}")


@dataclass(frozen=True)
class BearingCameraSpec:
    """The pan–tilt camera of Chapter 6, which reports bearings.

    Its values are chosen; the thesis used a Bumblebee on a pan–tilt unit. Chapter 7's
    image-rendering camera is :class:`fdes_theory.sim.camera.CameraSpec`.
    """

    fov_deg: float = 60.0
    pan_limit_deg: float = 150.0
    bearing_sd_deg: float = 1.0
    range_mm: float = 8000.0
    anchor_view_deg: float = 35.0    # the tape is recognised up to this angle off its normal
    miss_prob: float = 0.0           # fault: a frame sees neither box nor anchor (occlusion)
    false_prob: float = 0.0          # fault: the box is reported at a random bearing in view

    def __post_init__(self):
        _checks.real(self.fov_deg, "fov_deg", low=0, high=360, strict_low=True)
        _checks.real(self.pan_limit_deg, "pan_limit_deg", low=0, high=180)
        _checks.real(self.bearing_sd_deg, "bearing_sd_deg", low=0)
        _checks.real(self.range_mm, "range_mm", low=0, strict_low=True)
        _checks.real(self.anchor_view_deg, "anchor_view_deg", low=0, high=90)
        for name in ("miss_prob", "false_prob"):
            _checks.real(getattr(self, name), name, low=0, high=1)


@dataclass(frozen=True)
class Sighting:
    """What the camera saw: robot-frame bearings (degrees) or None when not seen.

    ``extent`` is the box's angular half-width in the image (its red blob), degrees.
    """

    centroid: float | None
    anchor: float | None
    pan: float
    extent: float | None = None


def correlate(spec: RobotSpec, ranges, bearing_deg: float) -> tuple[int, float]:
    """The sonar whose axis is nearest to a robot-frame bearing, and its range (§6.3).

    Examples
    --------
    >>> spec = RobotSpec()
    >>> r = np.arange(16.0) * 100
    >>> correlate(spec, r, 12.0), correlate(spec, r, 178.0)
    ((4, 400.0), (11, 1100.0))
    """
    r = _checks.array(ranges, "ranges", (spec.n_sonars,))
    b = _checks.real(bearing_deg, "bearing_deg")
    k = int(np.argmin(np.abs(wrap_deg(np.asarray(spec.sonar_angles_deg) - b))))
    return k, float(r[k])


def box_sonars(spec: RobotSpec, bearing_deg: float, extent_deg: float) -> np.ndarray:
    """Mask of the sonars whose beams overlap the box seen at ``bearing_deg`` ± ``extent_deg``.

    A sonar belongs to the box when its beam (± ``beam_half_width_deg``)
    overlaps the box's angular extent; the others are obstacle readings.

    Examples
    --------
    >>> box_sonars(RobotSpec(), 0.0, 5.0).nonzero()[0].tolist()
    [3, 4]
    """
    b = _checks.real(bearing_deg, "bearing_deg")
    extent = _checks.real(extent_deg, "extent_deg", low=0)
    diff = np.abs(wrap_deg(np.asarray(spec.sonar_angles_deg) - b))
    return diff <= extent + spec.beam_half_width_deg


class PullingWorld(World):
    """A :class:`~fdes_theory.sim.world.World` with a box to anchor and pull, and a camera.

    Parameters
    ----------
    map, start_pose, seed, robot, dt
        As for :class:`~fdes_theory.sim.world.World` (``dt`` defaults to a
        coarse 0.05 s: Chapter 6's shortest decision cycle).
    box_pose
        ``(x_mm, y_mm, theta_deg)`` of the box centre; its anchor faces
        ``theta + 180``.
    box, camera
        :class:`BoxSpec`, :class:`BearingCameraSpec`.
    """

    def __init__(self, map: Map, start_pose, box_pose, *, seed, robot: RobotSpec | None = None,
                 box: BoxSpec | None = None, camera: BearingCameraSpec | None = None,
                 dt: float = 0.05):
        super().__init__(map, start_pose, seed=seed, robot=robot, dt=dt)
        self.box = BoxSpec() if box is None else box
        self.camera = BearingCameraSpec() if camera is None else camera
        if not isinstance(self.box, BoxSpec):
            raise FDESTypeError(f"box: expected a BoxSpec, got {type(self.box).__name__}")
        if not isinstance(self.camera, BearingCameraSpec):
            raise FDESTypeError(f"camera: expected a BearingCameraSpec, got "
                                f"{type(self.camera).__name__}")
        bx, by, bth = _checks.pose(box_pose, "box_pose")
        spec = self.box
        corners = rotate(np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) *
                         [spec.length_mm / 2, spec.width_mm / 2], bth) + [bx, by]
        robot_corners = body_corners(self.robot, self.pose)
        if (map.in_obstacle(corners).any() or points_in_polygon(corners, robot_corners).any()
                or points_in_polygon(robot_corners, corners).any()):
            raise FDESValueError(f"box_pose: the box at {(bx, by, bth)} overlaps a wall, an "
                                 "obstacle or the robot")
        size = (spec.length_mm, spec.width_mm)
        body = pymunk.Body(spec.mass_kg, pymunk.moment_for_box(spec.mass_kg, size))
        body.position, body.angle = (bx, by), math.radians(bth)
        shape = pymunk.Poly.create_box(body, size)
        shape.collision_type, shape.friction, shape.elasticity = BOX, 0.5, 0.0
        friction = spec.floor_mu * spec.mass_kg * _GRAVITY_MM_S2
        slide = pymunk.PivotJoint(self.space.static_body, body, (0, 0), (0, 0))
        slide.max_bias, slide.max_force = 0.0, friction
        spin = pymunk.GearJoint(self.space.static_body, body, 0.0, 1.0)
        spin.max_bias, spin.max_force = 0.0, friction * min(size) / 3
        self.space.add(body, shape, slide, spin)
        self._box_body, self._box_shape = body, shape
        self._anchor_local = (-spec.length_mm / 2, 0.0)
        self._rope = None
        self._box_collisions = 0
        self.space.on_collision(BOX, OBSTACLE, begin=self._on_box_hit)
        self._cam_rng = np.random.default_rng(
            np.random.SeedSequence(self.seed, spawn_key=(_CAMERA_STREAM,)))
        self._fault_rng = np.random.default_rng(  # used only when camera faults are set
            np.random.SeedSequence(self.seed, spawn_key=(_CAMERA_STREAM, 1)))
        self._pan = 0.0

    def _on_box_hit(self, arbiter, space, data):
        self._box_collisions += 1

    # -- state ---------------------------------------------------------------------------
    @property
    def box_pose(self) -> tuple[float, float, float]:
        """True pose of the box ``(x_mm, y_mm, theta_deg)``."""
        b = self._box_body
        return float(b.position.x), float(b.position.y), wrap_deg(math.degrees(b.angle))

    @property
    def anchor_point(self) -> np.ndarray:
        """Map-frame centre of the anchor tape."""
        p = self._box_body.local_to_world(self._anchor_local)
        return np.array([p.x, p.y])

    @property
    def anchor_normal_deg(self) -> float:
        """Direction the anchor faces (its outward normal), degrees."""
        return wrap_deg(self.box_pose[2] + 180.0)

    @property
    def anchored(self) -> bool:
        """Whether the tow rope is attached."""
        return self._rope is not None

    @property
    def box_collisions(self) -> int:
        """Times the box has struck a wall or an obstacle."""
        return self._box_collisions

    # -- anchoring -----------------------------------------------------------------------
    def fastening_gap(self) -> tuple[float, float, float]:
        """(gap mm along the anchor's normal, offset mm along the tape, misalignment deg).

        The gap is from the tape to the middle of the robot's front face;
        the misalignment is between the robot's heading and the direction into
        the tape.
        """
        x, y, th = self.pose
        a = math.radians(th)                  # scalars in math: the same bits on every CPU
        half = self.robot.length_mm / 2
        fx, fy = x + half * math.cos(a), y + half * math.sin(a)
        n = math.radians(self.anchor_normal_deg)
        c, s = math.cos(n), math.sin(n)
        ax, ay = self.anchor_point.tolist()
        dx, dy = fx - ax, fy - ay
        return (dx * c + dy * s, dx * -s + dy * c,
                abs(wrap_deg(th - (self.anchor_normal_deg + 180.0))))

    def try_fasten(self) -> bool:
        """Attach the tow rope if the robot's front presses the tape squarely; True if anchored."""
        if self._rope is not None:
            return True
        gap, offset, misalign = self.fastening_gap()
        spec = self.box
        corner = gap - self.robot.width_mm / 2 * math.sin(math.radians(min(misalign, 90.0)))
        if (gap >= -10.0 and corner <= spec.fasten_mm and abs(offset) <= spec.anchor_width_mm / 2
                and misalign <= spec.fasten_deg):  # the front's nearest corner meets the tape
            rope = pymunk.SlideJoint(self.body, self._box_body, (0, 0), self._anchor_local,
                                     0.0, spec.rope_mm)
            self.space.add(rope)
            self._rope = rope
            group = self._query_filter.group      # join the robot's group (see the module doc)
            self._box_shape.filter = pymunk.ShapeFilter(group=group)
        return self._rope is not None

    # -- the camera ----------------------------------------------------------------------
    def look(self, aim_deg: float | None = None) -> Sighting:
        """Pan towards the robot-frame bearing ``aim_deg`` (clipped) and look.

        ``None`` keeps the current pan. Returns noisy bearings of what is in
        view, unoccluded, and (for the anchor) facing the camera. With the
        spec's faults, a frame misses everything with ``miss_prob``, or else with
        ``false_prob`` reports the box at a uniform bearing in the field of view
        (a false blob, 5° wide when the box itself is not in view).
        """
        cam = self.camera
        if aim_deg is not None:
            self._pan = float(np.clip(wrap_deg(_checks.real(aim_deg, "aim_deg")),
                                      -cam.pan_limit_deg, cam.pan_limit_deg))
        noise = self._cam_rng.standard_normal(2) * cam.bearing_sd_deg  # always drawn: stable stream
        x, y, th = self.pose
        eye = np.array([x, y])
        centroid = np.array(self.box_pose[:2])
        anchor = self.anchor_point
        seen_c = self._visible(eye, th, centroid, inside_box=True)
        n = math.radians(self.anchor_normal_deg)
        tx, ty = (eye - anchor).tolist()
        facing = (tx * math.cos(n) + ty * math.sin(n)
                  > math.sqrt(tx * tx + ty * ty) * math.cos(math.radians(cam.anchor_view_deg)))
        seen_a = facing and self._visible(eye, th, anchor, inside_box=False)

        def bearing(p):
            return wrap_deg(math.degrees(math.atan2(float(p[1]) - y, float(p[0]) - x)) - th)
        extent = None
        if seen_c:
            corners = [self._box_body.local_to_world(v) for v in self._box_shape.get_vertices()]
            extent = float(max(abs(wrap_deg(bearing(np.array([c.x, c.y])) - bearing(centroid)))
                               for c in corners))
        c_deg = wrap_deg(bearing(centroid) + noise[0]) if seen_c else None
        a_deg = wrap_deg(bearing(anchor) + noise[1]) if seen_a else None
        if cam.miss_prob or cam.false_prob:
            u_miss, u_false, u_where = self._fault_rng.random(3)   # three per frame: stable
            if u_miss < cam.miss_prob:
                c_deg = a_deg = extent = None
            elif u_false < cam.false_prob:
                c_deg = wrap_deg(self._pan + (u_where - 0.5) * cam.fov_deg)
                extent = extent if extent is not None else 5.0
        return Sighting(c_deg, a_deg, self._pan, extent)

    def _visible(self, eye, heading, target, *, inside_box) -> bool:
        cam = self.camera
        d = target - eye
        dx, dy = float(d[0]), float(d[1])
        dist = math.sqrt(dx * dx + dy * dy)
        if dist > cam.range_mm or self.anchored:
            return False
        bearing = wrap_deg(math.degrees(math.atan2(float(d[1]), float(d[0]))) - heading)
        if abs(wrap_deg(bearing - self._pan)) > cam.fov_deg / 2:
            return False
        end = target if inside_box else target - d / max(dist, 1e-9) * 2.0
        hits = self.space.segment_query(tuple(eye), tuple(end), 0.0, self._query_filter)
        return all(h.shape is self._box_shape for h in hits)
