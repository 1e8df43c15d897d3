"""A pan–tilt camera looking at coloured objects on a white background (Chapter 7).

The scene is a white wall seen from the camera's pivot; every object is a flat
shape on it, placed by its direction (azimuth, elevation in degrees from the
camera's home position) and its angular size. The camera has a 63° horizontal
field of view (the Bumblebee of §7.4.2) and renders 320 × 240 RGB frames with
square pixels (63°/320 per pixel both ways, so the vertical field is 47.25°)
for its current pan and tilt. Directions map linearly to pixels (the
small-angle model that §7.4.2's ∠A = FV/WFV · D also assumes).

Each frame gets a small illumination change (a gain drawn per frame), pixel
noise, and, with a small probability, a glare stripe: a bright vertical band
that can cut an object in two, the kind of noisy perception that distracted
attention in Fig. 7.9(d) and 7.11(e). Everything random comes from the
``numpy.random.Generator`` passed in, so a seed fixes every frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import FDESTypeError, FDESValueError
from ._checks import real

__all__ = ["Camera", "CameraSpec", "SceneObject", "render"]

SHAPES = ("disc", "box")
TEXTURES = ("none", "stripes", "checker")


@dataclass(frozen=True)
class SceneObject:
    """A flat coloured shape on the white wall.

    Parameters
    ----------
    name
        A stable identifier, e.g. ``"red box"``.
    shape
        ``"disc"`` (an ellipse of the given width and height) or ``"box"``.
    az_deg, el_deg
        Direction of its centre from the camera's home position (right, up).
    width_deg, height_deg
        Angular size.
    rgb
        Colour, three integers 0…255.
    texture, texture_period_deg, texture_depth
        ``"stripes"`` (vertical bars) or ``"checker"`` darkening the colour by
        up to ``texture_depth`` (a fraction) with the given period.
    appears_at
        The first decision cycle (0-based) at which it is in the scene.
    """

    name: str
    shape: str
    az_deg: float
    el_deg: float
    width_deg: float
    height_deg: float
    rgb: tuple
    texture: str = "none"
    texture_period_deg: float = 2.0
    texture_depth: float = 0.0
    appears_at: int = 0

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise FDESTypeError(f"name: expected a non-empty string, got {self.name!r}")
        if self.shape not in SHAPES:
            raise FDESValueError(f"shape: expected one of {SHAPES}, got {self.shape!r}")
        if self.texture not in TEXTURES:
            raise FDESValueError(f"texture: expected one of {TEXTURES}, got {self.texture!r}")
        real(self.az_deg, "az_deg")
        real(self.el_deg, "el_deg")
        real(self.width_deg, "width_deg", low=0, strict_low=True)
        real(self.height_deg, "height_deg", low=0, strict_low=True)
        real(self.texture_period_deg, "texture_period_deg", low=0, strict_low=True)
        real(self.texture_depth, "texture_depth", low=0, high=1)
        rgb = tuple(self.rgb) if isinstance(self.rgb, tuple | list) else None
        if rgb is None or len(rgb) != 3 or not all(
                isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 255 for v in rgb):
            raise FDESValueError(f"rgb: expected three integers 0…255, got {self.rgb!r}")
        if not isinstance(self.appears_at, int) or self.appears_at < 0:
            raise FDESValueError(f"appears_at: expected a whole number ≥ 0, "
                                 f"got {self.appears_at!r}")


@dataclass(frozen=True)
class CameraSpec:
    """The camera of §7.4.2 and its imperfections (the latter chosen, not printed)."""

    fov_deg: float = 63.0
    width_px: int = 320
    height_px: int = 240
    pan_limits_deg: tuple = (-90.0, 90.0)
    tilt_limits_deg: tuple = (-30.0, 30.0)
    noise_sd: float = 0.02          # pixel noise, standard deviation on the 0…1 scale
    illumination_sd: float = 0.02   # per-frame gain 1 + N(0, sd)
    glare_probability: float = 0.03
    glare_width_px: int = 6

    def __post_init__(self):
        real(self.fov_deg, "fov_deg", low=0, strict_low=True, high=180)
        for name in ("width_px", "height_px", "glare_width_px"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise FDESValueError(f"{name}: expected a whole number ≥ 1, got {v!r}")
        if self.glare_width_px >= self.width_px:
            raise FDESValueError(f"glare_width_px: expected fewer than width_px = "
                                 f"{self.width_px}, got {self.glare_width_px}")
        for name in ("pan_limits_deg", "tilt_limits_deg"):
            lim = getattr(self, name)
            if not (isinstance(lim, tuple) and len(lim) == 2 and
                    real(lim[0], name) <= real(lim[1], name)):
                raise FDESValueError(f"{name}: expected (low, high) in degrees, got {lim!r}")
        real(self.noise_sd, "noise_sd", low=0)
        real(self.illumination_sd, "illumination_sd", low=0)
        real(self.glare_probability, "glare_probability", low=0, high=1)

    @property
    def deg_per_px(self) -> float:
        return self.fov_deg / self.width_px


class Camera:
    """A pan–tilt camera: its pose and the frames it renders.

    Examples
    --------
    >>> cam = Camera(); obj = SceneObject("red disc", "disc", 0, 0, 10, 10, (220, 30, 30))
    >>> frame = cam.render([obj], np.random.default_rng(0))
    >>> frame.shape, frame.dtype.name, (frame[120, 160] < 128).tolist()
    ((240, 320, 3), 'uint8', [False, True, True])
    """

    def __init__(self, spec: CameraSpec = CameraSpec(), *, pan_deg: float = 0.0,
                 tilt_deg: float = 0.0):
        if not isinstance(spec, CameraSpec):
            raise FDESTypeError(f"spec: expected a CameraSpec, got {type(spec).__name__}")
        self.spec = spec
        self.pan_deg = 0.0
        self.tilt_deg = 0.0
        self.move_to(pan_deg, tilt_deg)

    def move_to(self, pan_deg: float, tilt_deg: float) -> None:
        """Point the camera (clamped to the pan-tilt unit's limits)."""
        lo, hi = self.spec.pan_limits_deg
        self.pan_deg = float(np.clip(real(pan_deg, "pan_deg"), lo, hi))
        lo, hi = self.spec.tilt_limits_deg
        self.tilt_deg = float(np.clip(real(tilt_deg, "tilt_deg"), lo, hi))

    def move_by(self, d_pan_deg: float, d_tilt_deg: float) -> None:
        """Apply relative pan and tilt commands (eq. 7.3–7.4 are relative moves)."""
        self.move_to(self.pan_deg + real(d_pan_deg, "d_pan_deg"),
                     self.tilt_deg + real(d_tilt_deg, "d_tilt_deg"))

    def render(self, objects, rng: np.random.Generator) -> np.ndarray:
        """The RGB uint8 frame for the current pose (see :func:`render`)."""
        return render(objects, self.pan_deg, self.tilt_deg, rng, spec=self.spec)

    def direction_of(self, x_px: float, y_px: float) -> tuple[float, float]:
        """The (azimuth, elevation) seen at pixel (x, y) of the current frame."""
        s = self.spec
        return (self.pan_deg + (x_px - (s.width_px - 1) / 2) * s.deg_per_px,
                self.tilt_deg - (y_px - (s.height_px - 1) / 2) * s.deg_per_px)


def render(objects, pan_deg: float, tilt_deg: float, rng: np.random.Generator, *,
           spec: CameraSpec = CameraSpec()) -> np.ndarray:
    """One frame: the objects on white, with illumination change, noise and maybe glare.

    Objects are painted in the order given (a later one covers an earlier one).
    """
    if not isinstance(rng, np.random.Generator):
        raise FDESTypeError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
    objs = tuple(objects)
    for k, o in enumerate(objs):
        if not isinstance(o, SceneObject):
            raise FDESTypeError(f"objects[{k}]: expected a SceneObject, got {type(o).__name__}")
    h, w, k = spec.height_px, spec.width_px, spec.deg_per_px
    az = pan_deg + (np.arange(w) - (w - 1) / 2) * k            # (W,)
    el = tilt_deg - (np.arange(h) - (h - 1) / 2) * k           # (H,)
    img = np.ones((h, w, 3))
    for o in objs:
        # paint only the object's bounding box (the columns and rows it can cover)
        cols = np.flatnonzero(np.abs(az - o.az_deg) <= o.width_deg / 2)
        rows = np.flatnonzero(np.abs(el - o.el_deg) <= o.height_deg / 2)
        if cols.size == 0 or rows.size == 0:
            continue
        c0, c1, r0, r1 = cols[0], cols[-1] + 1, rows[0], rows[-1] + 1
        a, e = az[c0:c1], el[r0:r1]
        dx = (a[None, :] - o.az_deg) / (o.width_deg / 2)
        dy = (e[:, None] - o.el_deg) / (o.height_deg / 2)
        if o.shape == "disc":
            inside = dx ** 2 + dy ** 2 <= 1.0
        else:
            inside = (np.abs(dx) <= 1.0) & (np.abs(dy) <= 1.0)
        colour = np.broadcast_to(np.asarray(o.rgb, float) / 255.0, (*inside.shape, 3))
        if o.texture != "none" and o.texture_depth > 0:
            phase_x = np.floor((a[None, :] - o.az_deg) / (o.texture_period_deg / 2))
            if o.texture == "stripes":
                dark = (phase_x % 2 == 1) & np.ones((inside.shape[0], 1), bool)
            else:
                phase_y = np.floor((e[:, None] - o.el_deg) / (o.texture_period_deg / 2))
                dark = (phase_x + phase_y) % 2 == 1
            colour = colour * np.where(dark, 1.0 - o.texture_depth, 1.0)[..., None]
        box = img[r0:r1, c0:c1]
        box[inside] = colour[inside]
    gain = 1.0 + spec.illumination_sd * rng.standard_normal()
    img = img * gain + spec.noise_sd * rng.standard_normal(img.shape)
    if rng.random() < spec.glare_probability:
        x0 = int(rng.integers(0, w - spec.glare_width_px))
        img[:, x0:x0 + spec.glare_width_px] = 1.0
    return np.round(np.clip(img, 0.0, 1.0) * 255.0).astype(np.uint8)
