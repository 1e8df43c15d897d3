"""The robot: a Pioneer 3-AT-like spec, its sonar ring and its odometry noise.

Everything here is a pure function of a :class:`RobotSpec`, a pose and
random numbers handed in by the caller; :class:`~fdes_theory.sim.world.World`
supplies the physics and the seeded generators.

Frames: a pose is ``(x_mm, y_mm, theta_deg)`` in the map frame, ``theta`` measured
counter-clockwise from +x. In the robot frame +x points forward and +y to the left.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import FDESTypeError, FDESValueError
from . import _checks
from .geometry import rotate

__all__ = [
    "P3AT_SONAR_ARIA",
    "RobotSpec",
    "body_corners",
    "compose",
    "corrupt_ranges",
    "odometry_increment",
    "sonar_rays",
    "sonar_points",
]

#: The P3-AT sonar ring as ARIA's parameter file lists it: ``(x_mm, y_mm, heading_deg)``,
#: reordered to the front array from right to left (−90 … 90) then the rear array
#: from left to right (90, 130 … −130, −90), i.e. ARIA units 7…0, 15…8.
P3AT_SONAR_ARIA = (
    (147, -136, -90), (193, -119, -50), (227, -79, -30), (245, -27, -10),
    (245, 27, 10), (227, 79, 30), (193, 119, 50), (147, 136, 90),
    (-144, 136, 90), (-189, 119, 130), (-223, 79, 150), (-241, 27, 170),
    (-241, -27, -170), (-223, -79, -150), (-189, -119, -130), (-144, -136, -90),
)


def _push_to_edge(x, y, heading_deg, half_length, half_width):
    """Move (x, y) along its heading until it reaches the box |x| ≤ L/2, |y| ≤ W/2."""
    a = math.radians(heading_deg)
    c, s = math.cos(a), math.sin(a)
    ts = [(math.copysign(half_length, c) - x) / c if abs(c) > 1e-12 else math.inf,
          (math.copysign(half_width, s) - y) / s if abs(s) > 1e-12 else math.inf]
    t = max(0.0, min(ts))
    return (round(float(x + t * c), 6), round(float(y + t * s), 6), float(heading_deg))


@dataclass(frozen=True)
class RobotSpec:
    """A Pioneer 3-AT-like robot: a box body, a 16-sonar ring, drifting odometry.

    Parameters
    ----------
    length_mm, width_mm
        The body is a box ``length × width`` centred on the pose (P3-AT:
        508 × 497 mm; here 500 × 500).
    mass_kg
        Body mass (P3-AT: 12 kg plus payload).
    max_speed_mm_s, max_omega_deg_s
        Commands are clipped to these, as the robot's firmware does
        (P3-AT: 700 mm/s; ARIA's rotational limit, 300 deg/s, admits the
        thesis's Ω = θ up to 180 deg/s).
    sonar_mounts
        ``(x_mm, y_mm, heading_deg)`` of each sonar in the robot frame.
        ``None`` (default) takes :data:`P3AT_SONAR_ARIA` and pushes each
        transducer along its axis onto the body edge, so a reading is the
        distance from the body's surface.
    sonar_range_mm
        Maximum range; "no echo" reads this value.
    beam_half_width_deg, rays_per_beam
        Each sonar is ``rays_per_beam`` rays spread evenly over
        ±``beam_half_width_deg``; it reads the shortest (the first echo).
    range_sd_mm
        Standard deviation of Gaussian range noise on an echo.
    dropout_prob
        Probability that a reading is lost (reads ``sonar_range_mm``).
    spurious_prob
        Probability of a spurious short echo: uniform in [0, reading).
    odo_trans_sd_mm_per_m
        Random along-track odometry error: its standard deviation after
        1 m of travel; it grows with the square root of the distance.
    odo_rot_sd_deg_per_rev
        Random heading error per full turn (360°) of rotation, growing with
        the square root of the angle turned.
    odo_heading_bias_deg_per_m
        Systematic heading drift per metre driven forward (counter-clockwise
        positive), e.g. unequal wheel diameters.
    dead_sonars
        Indices of failed transducers: they never report an echo (read
        ``sonar_range_mm``). A fault to inject; none by default.
    odo_slip
        Wheel slip: the odometry over-reports the distance driven and the angle
        turned by this fraction (0.1 = 10 % more than the robot moved). A fault
        to inject; 0 by default.

    Notes
    -----
    The noise defaults are plausible for a Polaroid-sonar P3-AT with
    gyro-corrected odometry, chosen rather than measured (the thesis gives
    no numbers); :meth:`without_noise` switches all of them off.

    Examples
    --------
    >>> spec = RobotSpec()
    >>> spec.sonar_angles_deg[:8]
    (-90.0, -50.0, -30.0, -10.0, 10.0, 30.0, 50.0, 90.0)
    >>> spec.sonar_mounts[4]          # the front sonar at +10°, on the front face
    (250.0, 27.881635, 10.0)
    >>> RobotSpec(dropout_prob=2)
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: dropout_prob: expected a number ≤ 1, got 2
    """

    length_mm: float = 500.0
    width_mm: float = 500.0
    mass_kg: float = 20.0
    max_speed_mm_s: float = 700.0
    max_omega_deg_s: float = 300.0
    sonar_mounts: tuple | None = None
    sonar_range_mm: float = 5000.0
    beam_half_width_deg: float = 15.0
    rays_per_beam: int = 5
    range_sd_mm: float = 10.0
    dropout_prob: float = 0.02
    spurious_prob: float = 0.01
    odo_trans_sd_mm_per_m: float = 10.0
    odo_rot_sd_deg_per_rev: float = 2.0
    odo_heading_bias_deg_per_m: float = 0.2
    dead_sonars: tuple = ()
    odo_slip: float = 0.0

    def __post_init__(self):
        for name in ("length_mm", "width_mm", "mass_kg", "max_speed_mm_s", "max_omega_deg_s",
                     "sonar_range_mm"):
            _checks.real(getattr(self, name), name, low=0, strict_low=True)
        _checks.real(self.beam_half_width_deg, "beam_half_width_deg", low=0, high=90)
        _checks.integer(self.rays_per_beam, "rays_per_beam", low=1)
        for name in ("range_sd_mm", "odo_trans_sd_mm_per_m", "odo_rot_sd_deg_per_rev"):
            _checks.real(getattr(self, name), name, low=0)
        for name in ("dropout_prob", "spurious_prob"):
            _checks.real(getattr(self, name), name, low=0, high=1)
        _checks.real(self.odo_heading_bias_deg_per_m, "odo_heading_bias_deg_per_m")
        _checks.real(self.odo_slip, "odo_slip", low=0)
        if self.sonar_mounts is None:
            mounts = tuple(_push_to_edge(x, y, h, self.length_mm / 2, self.width_mm / 2)
                           for x, y, h in P3AT_SONAR_ARIA)
        else:
            arr = _checks.array(self.sonar_mounts, "sonar_mounts", (None, 3))
            if len(arr) == 0:
                raise FDESValueError("sonar_mounts: expected at least one sonar, got none")
            mounts = tuple(tuple(float(v) for v in row) for row in arr)
        object.__setattr__(self, "sonar_mounts", mounts)
        dead = self.dead_sonars
        if not isinstance(dead, tuple | list):
            raise FDESTypeError(f"dead_sonars: expected a tuple of sonar indices, got "
                                f"{type(dead).__name__}")
        for k in dead:
            if _checks.integer(k, "dead_sonars", low=0) >= len(mounts):
                raise FDESValueError(f"dead_sonars: expected sonar indices 0…{len(mounts) - 1}, "
                                     f"got {k}")
        object.__setattr__(self, "dead_sonars", tuple(sorted({int(k) for k in dead})))

    @property
    def n_sonars(self) -> int:
        """Number of sonars (16 for the P3-AT ring)."""
        return len(self.sonar_mounts)

    @property
    def sonar_angles_deg(self) -> tuple[float, ...]:
        """Axis of each sonar in the robot frame, degrees."""
        return tuple(m[2] for m in self.sonar_mounts)

    @property
    def half_width_mm(self) -> float:
        """Half the larger body dimension: the amount obstacles are grown by."""
        return max(self.length_mm, self.width_mm) / 2

    def without_noise(self) -> RobotSpec:
        """The same robot with perfect sonar and odometry.

        Examples
        --------
        >>> RobotSpec().without_noise().dropout_prob
        0.0
        """
        return dataclasses.replace(self, range_sd_mm=0.0, dropout_prob=0.0, spurious_prob=0.0,
                                   odo_trans_sd_mm_per_m=0.0, odo_rot_sd_deg_per_rev=0.0,
                                   odo_heading_bias_deg_per_m=0.0, dead_sonars=(), odo_slip=0.0)


def _to_world(local_xy, pose) -> np.ndarray:
    x, y, theta = pose
    return rotate(local_xy, theta) + np.array([x, y])


def body_corners(spec: RobotSpec, pose) -> np.ndarray:
    """The body's four corners (4, 2) in the map frame, counter-clockwise.

    Examples
    --------
    >>> body_corners(RobotSpec(), (1000, 1000, 0))
    array([[1250.,  750.],
           [1250., 1250.],
           [ 750., 1250.],
           [ 750.,  750.]])
    """
    hl, hw = spec.length_mm / 2, spec.width_mm / 2
    return _to_world(np.array([[hl, -hw], [hl, hw], [-hl, hw], [-hl, -hw]]), pose)


@functools.lru_cache(maxsize=16)
def _ray_layout(spec: RobotSpec):
    """The mounts (S, 3) and the ray offsets (R,) in degrees of a spec (computed once)."""
    m = np.asarray(spec.sonar_mounts, dtype=float)
    spread = (np.linspace(-1, 1, spec.rays_per_beam) if spec.rays_per_beam > 1
              else np.zeros(1)) * spec.beam_half_width_deg
    m.flags.writeable = spread.flags.writeable = False
    return m, spread


@functools.lru_cache(maxsize=16)
def _sonar_rays_local(spec: RobotSpec):
    """The sonar rays in the robot frame, worked out once with the C library's cos and
    sin: the mounts' x and y (S, 1), the rays' unit directions ux, uy (S, R) and the
    sonars' axes hx, hy (S,), as read-only arrays."""
    m, spread = _ray_layout(spec)
    ang = [[math.radians(h + o) for o in spread.tolist()] for h in m[:, 2].tolist()]
    axes = [math.radians(h) for h in m[:, 2].tolist()]
    out = (m[:, 0:1].copy(), m[:, 1:2].copy(),
           np.array([[math.cos(a) for a in row] for row in ang]),
           np.array([[math.sin(a) for a in row] for row in ang]),
           np.array([math.cos(a) for a in axes]), np.array([math.sin(a) for a in axes]))
    for a in out:
        a.flags.writeable = False
    return out


def sonar_rays(spec: RobotSpec, pose) -> tuple[np.ndarray, np.ndarray]:
    """Start points (S, 2) and unit directions (S, R, 2) of every sonar ray.

    S sonars, R = ``rays_per_beam`` rays each, in the map frame: the robot-frame
    mounts and ray directions turned by the pose's heading (the geometry
    :class:`~fdes_theory.sim.world.World` casts).

    Examples
    --------
    >>> origins, dirs = sonar_rays(RobotSpec(rays_per_beam=3), (0, 0, 90))
    >>> origins.shape, dirs.shape
    ((16, 2), (16, 3, 2))
    """
    x, y, theta = _checked_pose(pose)
    mx, my, ux, uy, _, _ = _sonar_rays_local(spec)
    a = math.radians(theta)
    c, s = math.cos(a), math.sin(a)
    origins = np.stack([(c * mx - s * my + x)[:, 0], (s * mx + c * my + y)[:, 0]], axis=-1)
    return origins, np.stack([c * ux - s * uy, s * ux + c * uy], axis=-1)


def corrupt_ranges(spec: RobotSpec, true_ranges, rng: np.random.Generator) -> np.ndarray:
    """Noisy sonar readings from noise-free ones.

    In order: Gaussian noise on each echo (a reading at maximum range stays
    there); with ``spurious_prob`` a uniform short echo in [0, reading);
    with ``dropout_prob`` no echo (maximum range). Readings are clipped to
    [0, ``sonar_range_mm``]. Exactly four numbers are drawn per sonar on every
    call, so the stream does not depend on the readings.

    Examples
    --------
    >>> spec = RobotSpec(dropout_prob=1.0)
    >>> corrupt_ranges(spec, np.full(16, 800.0), np.random.default_rng(0))[:3]
    array([5000., 5000., 5000.])
    """
    r = np.asarray(true_ranges, dtype=float)
    n = r.shape
    gauss = rng.standard_normal(n)
    u_spur, u_len, u_drop = rng.random((3, *n))     # the same numbers as three random(n)
    echo = r < spec.sonar_range_mm
    out = np.where(echo, r + spec.range_sd_mm * gauss, r)
    spurious, dropped = u_spur < spec.spurious_prob, u_drop < spec.dropout_prob
    if spurious.any():                    # (most calls have neither: nothing to replace)
        out = np.where(spurious, u_len * np.clip(out, 0, None), out)
    if dropped.any():
        out = np.where(dropped, spec.sonar_range_mm, out)
    if spec.dead_sonars:
        out[..., list(spec.dead_sonars)] = spec.sonar_range_mm
    return _clip(out, 0.0, spec.sonar_range_mm)


try:   # np.clip(a, lo, hi) of a float array calls this ufunc, after a few Python checks
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - another numpy layout
    _clip = np.clip


def sonar_points(spec: RobotSpec, ranges, pose) -> np.ndarray:
    """Map-frame points (K, 2) of the echoes shorter than the maximum range.

    Each echo is placed on its sonar's axis, seen from ``pose`` (which may be
    the odometry estimate rather than the truth).

    Examples
    --------
    >>> spec = RobotSpec()
    >>> r = np.full(16, spec.sonar_range_mm); r[4] = 1000.0
    >>> sonar_points(spec, r, (0, 0, 0)).round(1)
    array([[1234.8,  201.5]])
    """
    r = _checked_ranges(ranges, spec.n_sonars)
    p = _checked_pose(pose)
    return _echo_points(spec, spec.sonar_range_mm, r, p)


def _echo_points(spec, max_range, r, p) -> np.ndarray:
    """sonar_points of checked ranges (S,) and pose: each sonar's mount seen from ``p``
    plus the reading along its axis turned by the pose's heading (plain + − ×, the C
    library's cos and sin of one angle)."""
    mx, my, _, _, hx, hy = _sonar_rays_local(spec)
    a = math.radians(p[2])
    c, s = math.cos(a), math.sin(a)
    keep = r < max_range
    out = np.empty((len(r), 2))
    out[:, 0] = (c * mx[:, 0] - s * my[:, 0] + p[0]) + r * (c * hx - s * hy)
    out[:, 1] = (s * mx[:, 0] + c * my[:, 0] + p[1]) + r * (s * hx + c * hy)
    return out[keep]


def _checked_ranges(r, n: int) -> np.ndarray:
    """``ranges`` as a finite float array (n,); a float64 array of that shape (what
    World.sonar returns) is checked without a copy."""
    if (type(r) is np.ndarray and r.dtype == np.float64 and r.shape == (n,)
            and bool(np.isfinite(r).all())):
        return r
    return _checks.array(r, "ranges", (n,))


def _checked_pose(p) -> tuple:
    """``pose`` as a tuple of three finite floats; such a tuple (what World.pose and
    World.odometry return) is taken as it is."""
    if (type(p) is tuple and len(p) == 3 and all(type(v) is float for v in p)
            and math.isfinite(p[0]) and math.isfinite(p[1]) and math.isfinite(p[2])):
        return p
    return _checks.pose(p, "pose")


def odometry_increment(spec: RobotSpec, forward_mm, lateral_mm, turn_deg, noise) -> tuple:
    """Corrupt one true motion increment (robot frame) as the odometry sees it.

    Parameters
    ----------
    forward_mm, lateral_mm, turn_deg
        The true displacement in the robot frame at the start of the
        increment, and the true change of heading.
    noise
        Two standard normal numbers.

    Returns
    -------
    (forward_mm, lateral_mm, turn_deg) as measured. The random errors have a
    variance proportional to the distance (the angle) moved, so the drift
    after a path does not depend on how finely it is stepped.

    Examples
    --------
    >>> odometry_increment(RobotSpec().without_noise(), 10.0, 0.0, 1.0, (0.3, -1.2))
    (10.0, 0.0, 1.0)
    """
    n_t, n_r = noise
    slip = 1.0 + spec.odo_slip
    f = slip * forward_mm + spec.odo_trans_sd_mm_per_m * math.sqrt(abs(forward_mm) / 1000.0) * n_t
    t = (slip * turn_deg + spec.odo_rot_sd_deg_per_rev * math.sqrt(abs(turn_deg) / 360.0) * n_r
         + spec.odo_heading_bias_deg_per_m * forward_mm / 1000.0)
    return float(f), float(lateral_mm), float(t)


def compose(pose, forward_mm, lateral_mm, turn_deg) -> tuple[float, float, float]:
    """Apply a robot-frame increment to a pose.

    Examples
    --------
    >>> compose((100.0, 0.0, 0.0), 10.0, 2.0, 5.0)
    (110.0, 2.0, 5.0)
    """
    x, y, theta = pose
    a = math.radians(theta)                # rotate() and wrap_deg() on one point, in math:
    c, s = math.cos(a), math.sin(a)        # the same IEEE operations numpy applies
    dx, dy = c * forward_mm - s * lateral_mm, s * forward_mm + c * lateral_mm
    return float(x + dx), float(y + dy), 180.0 - (180.0 - float(theta + turn_deg)) % 360.0
