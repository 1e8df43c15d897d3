"""Object detection and the six features of §7.4.1 (coloured objects on white).

- :func:`rgb_to_hsi`: hue, saturation and intensity in [0, 1];
- :func:`foreground`: the white background removed by an RGB threshold;
- :func:`segment`: connected components (:func:`scipy.ndimage.label`) as objects;
- :func:`features`: z_i1 … z_i6 of one object (saturation, intensity, hue,
  intensity contrast with the background, texture as mean gradient strength,
  area over 10 000 px);
- :func:`detect`: all of it for one frame, one :class:`Detection` per object.

Images are ``(H, W, 3)`` arrays of uint8 (0…255) or floats in [0, 1].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .errors import FDESTypeError, FDESValueError, count, real_number
from .sim.geometry import hypot, libm

__all__ = [
    "FEATURE_NAMES",
    "REFERENCE_AREA_PX",
    "Detection",
    "detect",
    "features",
    "foreground",
    "gradient_strength",
    "rgb_to_hsi",
    "segment",
]

FEATURE_NAMES = ("saturation", "intensity", "hue", "contrast", "texture", "area")
REFERENCE_AREA_PX = 10_000  # §7.4.1: z_i6 is the area over a reference of 10 000 pixels


def _image(image, name="image") -> np.ndarray:
    """An RGB image as floats in [0, 1], shape (H, W, 3)."""
    if not isinstance(image, np.ndarray):
        raise FDESTypeError(f"{name}: expected an (H, W, 3) numpy array, "
                            f"got {type(image).__name__}")
    if image.ndim != 3 or image.shape[-1] != 3 or 0 in image.shape:
        raise FDESValueError(f"{name}: expected an (H, W, 3) RGB array, got shape {image.shape}")
    if image.dtype == np.uint8:
        return image.astype(float) / 255.0
    if image.dtype.kind != "f":
        raise FDESTypeError(f"{name}: expected uint8 or float pixels, got dtype {image.dtype}")
    if not np.isfinite(image).all() or image.min() < 0 or image.max() > 1:
        raise FDESValueError(f"{name}: expected float pixels in [0, 1]")
    return image.astype(float, copy=False)


def rgb_to_hsi(image) -> np.ndarray:
    """HSI of an RGB image, each channel in [0, 1] (shape (H, W, 3): H, S, I).

    ``I = (R + G + B)/3``, ``S = 1 − 3 min(R, G, B)/(R + G + B)`` (0 for black),
    ``H = atan2(√3/2 (G − B), (2R − G − B)/2) / 2π`` taken modulo 1, so hue runs
    from red (0) through yellow (1/6), green (1/3), cyan, blue (2/3) and
    magenta, as §7.4.1 describes. Grey pixels (S = 0) get hue 0.

    Examples
    --------
    >>> px = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 0]]], np.uint8)
    >>> rgb_to_hsi(px)[0].round(4).tolist()
    [[0.0, 1.0, 0.3333], [0.3333, 1.0, 0.3333], [0.6667, 1.0, 0.3333], [0.1667, 1.0, 0.6667]]
    """
    rgb = _image(image)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    total = r + g + b
    intensity = total / 3.0
    with np.errstate(invalid="ignore", divide="ignore"):
        sat = np.where(total > 0, 1.0 - 3.0 * rgb.min(axis=-1) / total, 0.0)
    sat = np.clip(sat, 0.0, 1.0)
    # atan2 by the C library (math), pixel by pixel where the hue is used: numpy's own
    # arctan2 runs SIMD code chosen by the CPU, whose last bits differ between CPUs
    coloured = sat > 1e-12
    hue = np.zeros_like(sat)
    hue[coloured] = libm(math.atan2, (np.sqrt(3.0) / 2.0 * (g - b))[coloured],
                         ((2.0 * r - g - b) / 2.0)[coloured]) / (2.0 * np.pi)
    hue = np.where(coloured, np.mod(hue, 1.0), 0.0)
    hue = np.where(hue >= 1.0, 0.0, hue)  # mod of a tiny negative number can round to 1.0
    return np.stack([hue, sat, intensity], axis=-1)


def foreground(image, *, threshold: float = 0.75) -> np.ndarray:
    """Mask of non-background pixels: any of R, G, B below ``threshold`` (§7.4.1).

    The background is white, so a pixel whose three channels all reach the
    threshold (a fraction of full scale) is background.

    Examples
    --------
    >>> img = np.full((2, 2, 3), 255, np.uint8); img[0, 0] = (200, 30, 30)
    >>> foreground(img).astype(int).tolist()
    [[1, 0], [0, 0]]
    """
    rgb = _image(image)
    t = real_number(threshold, "threshold", "a number in (0, 1]")
    if not 0 < t <= 1:
        raise FDESValueError(f"threshold: expected a number in (0, 1], got {threshold!r}")
    return (rgb < t).any(axis=-1)


def segment(mask, *, min_area: int = 50) -> tuple[np.ndarray, int]:
    """Connected components of a mask (8-connected), dropping those under ``min_area`` px.

    Returns ``(labels, n)``: labels 1…n, 0 for the background, numbered in
    scan order of each component's first pixel.

    Examples
    --------
    >>> m = np.zeros((5, 7), bool); m[1:4, 1:3] = True; m[2, 5] = True
    >>> labels, n = segment(m, min_area=2)
    >>> n, int((labels == 1).sum())
    (1, 6)
    """
    if not (isinstance(mask, np.ndarray) and mask.dtype == bool and mask.ndim == 2):
        raise FDESTypeError("mask: expected a 2-D boolean numpy array")
    min_area = count(min_area, "min_area", least=1)
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), bool))
    if n == 0:
        return labels, 0
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    keep = sizes >= min_area
    keep[0] = False
    new_id = np.zeros(n + 1, dtype=labels.dtype)
    new_id[keep] = np.arange(1, int(keep.sum()) + 1)
    return new_id[labels], int(keep.sum())


def gradient_strength(intensity: np.ndarray) -> np.ndarray:
    """|∇I| from Sobel derivatives, scaled to [0, 1] (a unit step gives 1).

    Examples
    --------
    >>> step = np.zeros((3, 4)); step[:, 2:] = 1.0
    >>> gradient_strength(step)[1].tolist()
    [0.0, 1.0, 1.0, 0.0]
    """
    if not (isinstance(intensity, np.ndarray) and intensity.ndim == 2):
        raise FDESTypeError("intensity: expected a 2-D numpy array")
    gx = ndimage.sobel(intensity, axis=1, mode="nearest") / 4.0
    gy = ndimage.sobel(intensity, axis=0, mode="nearest") / 4.0
    return np.clip(hypot(gx, gy), 0.0, 1.0)


def _circular_mean(h: np.ndarray) -> float:
    """Mean of hues on the colour circle, in [0, 1) (red at 0 and 1 averages to red)."""
    ang = 2.0 * np.pi * h
    m = math.atan2(libm(math.sin, ang).mean(), libm(math.cos, ang).mean()) / (2.0 * np.pi)
    m = float(np.mod(m, 1.0))
    return 0.0 if m >= 1.0 else m


def features(hsi: np.ndarray, gradient: np.ndarray, object_mask: np.ndarray,
             background_mask: np.ndarray) -> np.ndarray:
    """z_1 … z_6 of one object (§7.4.1) from the HSI image and its gradient strength.

    1. mean saturation; 2. mean intensity; 3. mean hue (circular mean, so
    reds on both sides of 0 average to red); 4. |mean intensity of the
    background − mean intensity of the object|; 5. mean gradient strength
    over the object (texture); 6. area / 10 000 px.

    Examples
    --------
    A uniform pure-red 50×50 square on white:

    >>> img = np.full((60, 60, 3), 255, np.uint8); img[5:55, 5:55] = (255, 0, 0)
    >>> hsi = rgb_to_hsi(img); obj = foreground(img)
    >>> features(hsi, gradient_strength(hsi[..., 2]), obj, ~obj).round(4).tolist()
    [1.0, 0.3333, 0.0, 0.6667, 0.0, 0.25]
    """
    obj = object_mask
    if not obj.any():
        raise FDESValueError("object_mask: expected at least one object pixel")
    h, s, i = hsi[..., 0][obj], hsi[..., 1][obj], hsi[..., 2][obj]
    inner = ndimage.binary_erosion(obj, structure=np.ones((3, 3), bool))
    if not inner.any():
        inner = obj
    bg_i = float(hsi[..., 2][background_mask].mean()) if background_mask.any() else 1.0
    return np.array([
        float(s.mean()),
        float(i.mean()),
        _circular_mean(h),
        abs(bg_i - float(i.mean())),
        float(gradient[inner].mean()),
        float(obj.sum()) / REFERENCE_AREA_PX,
    ])


@dataclass(frozen=True)
class Detection:
    """One object found in a frame."""

    label: int
    """Its label in the frame's label image (1…n)."""
    centroid: tuple
    """(x, y) in pixels, x to the right and y downwards from the top-left corner."""
    area_px: int
    features: np.ndarray
    """z_1 … z_6 (§7.4.1)."""


def detect(image, *, threshold: float = 0.75, min_area: int = 50) -> tuple[Detection, ...]:
    """Every object in an RGB frame with its centroid and features (§7.4.1).

    Examples
    --------
    >>> img = np.full((120, 160, 3), 255, np.uint8)
    >>> img[10:30, 10:40] = (255, 220, 0); img[60:100, 100:150] = (20, 150, 20)
    >>> [(d.centroid, d.area_px) for d in detect(img)]
    [((24.5, 19.5), 600), ((124.5, 79.5), 2000)]
    """
    rgb = _image(image)
    mask = foreground(rgb, threshold=threshold)
    labels, n = segment(mask, min_area=min_area)
    if n == 0:
        return ()
    # HSI where it is needed: hue and saturation on the object pixels, intensity everywhere
    hsi = np.zeros(rgb.shape)
    hsi[..., 2] = rgb.sum(axis=-1) / 3.0
    hsi[mask] = rgb_to_hsi(rgb[mask][:, None, :])[:, 0, :]
    grad = gradient_strength(hsi[..., 2])
    background = ~mask
    out = []
    for k, sl in enumerate(ndimage.find_objects(labels), start=1):
        obj = labels == k
        ys, xs = np.nonzero(obj[sl])
        cy, cx = ys.mean() + sl[0].start, xs.mean() + sl[1].start
        out.append(Detection(k, (float(cx), float(cy)), int(obj.sum()),
                             features(hsi, grad, obj, background)))
    return tuple(out)
