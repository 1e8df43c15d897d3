"""HSI conversion, background removal, segmentation and the six features of §7.4.1.

Known answers come from synthetic images whose features follow from the
definitions by hand; the laws (ranges, invariances) are property tests.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fdes_theory.errors import FDESError
from fdes_theory.sim.camera import Camera, CameraSpec, SceneObject
from fdes_theory.vision import (
    REFERENCE_AREA_PX,
    detect,
    features,
    foreground,
    rgb_to_hsi,
    segment,
)
from fdes_theory.vision import gradient_strength as gradient

# §7.4.1: hue runs red (0) → yellow → green → cyan → blue → magenta; S and I in [0, 1].
COLOURS = [  # rgb, (H, S, I)
    ((255, 0, 0), (0.0, 1.0, 1 / 3)),
    ((255, 255, 0), (1 / 6, 1.0, 2 / 3)),
    ((0, 255, 0), (1 / 3, 1.0, 1 / 3)),
    ((0, 255, 255), (1 / 2, 1.0, 2 / 3)),
    ((0, 0, 255), (2 / 3, 1.0, 1 / 3)),
    ((255, 0, 255), (5 / 6, 1.0, 2 / 3)),
    ((128, 128, 128), (0.0, 0.0, 128 / 255)),
    ((255, 255, 255), (0.0, 0.0, 1.0)),
    ((0, 0, 0), (0.0, 0.0, 0.0)),
    ((255, 128, 128), (0.0, 1 - 3 * 128 / 511, 511 / 765)),  # S = 1 − 3·min/(R+G+B)
]


@pytest.mark.parametrize(("rgb", "hsi"), COLOURS)
def test_hsi_of_known_colours(rgb, hsi):
    got = rgb_to_hsi(np.array([[rgb]], np.uint8))[0, 0]
    assert got == pytest.approx(hsi, abs=1e-12)


def test_hsi_of_uint8_and_float_images_agree():
    img = np.random.default_rng(3).integers(0, 256, (8, 9, 3), dtype=np.uint8)
    assert np.allclose(rgb_to_hsi(img), rgb_to_hsi(img / 255.0), atol=1e-12)


@given(arrays(np.uint8, (4, 5, 3)))
def test_hsi_channels_stay_in_range(img):
    hsi = rgb_to_hsi(img)
    assert (hsi >= 0).all() and (hsi[..., 1:] <= 1).all() and (hsi[..., 0] < 1).all()


@given(arrays(np.uint8, (3, 3, 3)), st.floats(0.2, 1.0))
def test_hue_and_saturation_do_not_change_with_brightness(img, k):
    """Scaling R, G, B together changes I only (H and S are ratios)."""
    f = img / 255.0
    a, b = rgb_to_hsi(f), rgb_to_hsi(f * k)
    bright = f.sum(axis=-1) > 0.05
    assert np.allclose(a[..., 1][bright], b[..., 1][bright], atol=1e-9)
    coloured = bright & (a[..., 1] > 1e-3)
    d = np.abs(a[..., 0] - b[..., 0])[coloured]
    assert np.all(np.minimum(d, 1 - d) < 1e-9)
    assert np.allclose(b[..., 2], a[..., 2] * k)


def test_foreground_is_anything_darker_than_the_threshold_in_one_channel():
    img = np.full((1, 4, 3), 255, np.uint8)
    img[0, 1] = (255, 255, 180)   # one channel below 0.75 · 255
    img[0, 2] = (200, 200, 200)   # all three above: background
    img[0, 3] = (0, 0, 0)
    assert foreground(img).tolist() == [[False, True, False, True]]


def test_segment_uses_8_connectivity_and_drops_small_components():
    m = np.zeros((8, 8), bool)
    m[0:2, 0:2] = True
    m[2, 2] = True                 # touches the first block diagonally
    m[5:8, 5:8] = True
    m[0, 7] = True                 # a single noisy pixel
    labels, n = segment(m, min_area=2)
    assert n == 2
    assert np.bincount(labels.ravel()).tolist() == [64 - 14, 5, 9]


def _square(rgb, size=50, shape=(100, 100)):
    img = np.full((*shape, 3), 255, np.uint8)
    img[10:10 + size, 20:20 + size] = rgb
    return img


def _features(img):
    hsi = rgb_to_hsi(img)
    obj = foreground(img)
    return features(hsi, gradient(hsi[..., 2]), obj, ~obj)


def test_features_of_a_uniform_square():
    """z1…z6 of §7.4.1 for a uniform orange 50×50 square on white, from the definitions."""
    rgb = (240, 120, 0)
    h, s, i = rgb_to_hsi(np.array([[rgb]], np.uint8))[0, 0]
    z = _features(_square(rgb))
    assert z == pytest.approx([s, i, h, 1.0 - i, 0.0, 2500 / REFERENCE_AREA_PX], abs=1e-12)


def test_texture_is_the_mean_gradient_strength_of_stripes():
    """Vertical stripes 4 px wide with intensities differing by Δ: every stripe edge gives
    two interior pixels of gradient Δ (Sobel, scaled so a unit step gives 1), so the mean
    over the interior is about 2Δ/4."""
    img = _square((200, 0, 0), size=48)
    cols = np.arange(48)
    img[10:58, 20:68][:, (cols // 4) % 2 == 1] = (100, 0, 0)
    delta = (100 / 255) / 3
    z5 = _features(img)[4]
    assert z5 == pytest.approx(2 * delta / 4, rel=0.06)
    assert z5 > _features(_square((200, 0, 0)))[4]


def test_hue_of_reds_either_side_of_zero_averages_to_red():
    img = _square((255, 0, 20))
    img[10:35, 20:70] = (255, 20, 0)   # half the square at hue ≈ +0.013, half at ≈ −0.013
    h = _features(img)[2]
    assert min(h, 1 - h) < 1e-3


def test_contrast_and_area_of_a_dark_object():
    z = _features(_square((30, 30, 30), size=100, shape=(150, 150)))
    assert z[3] == pytest.approx(1 - 30 / 255)
    assert z[5] == pytest.approx(1.0)


def test_detect_finds_objects_with_their_centroids():
    img = np.full((120, 160, 3), 255, np.uint8)
    img[10:30, 10:40] = (255, 220, 0)
    img[60:100, 100:150] = (20, 150, 20)
    dets = detect(img)
    assert [d.centroid for d in dets] == [(24.5, 19.5), (124.5, 79.5)]
    assert [d.area_px for d in dets] == [600, 2000]
    assert dets[0].features[2] == pytest.approx(rgb_to_hsi(img[10:11, 10:11])[0, 0, 0])


def test_camera_frames_segment_into_the_scene_objects():
    """Without noise a rendered object is found where the camera model puts it."""
    spec = CameraSpec(noise_sd=0.0, illumination_sd=0.0, glare_probability=0.0)
    cam = Camera(spec, pan_deg=5.0, tilt_deg=-2.0)
    obj = SceneObject("box", "box", 10.0, 3.0, 8.0, 6.0, (40, 135, 60))
    (d,) = detect(cam.render([obj], np.random.default_rng(0)))
    assert cam.direction_of(*d.centroid) == pytest.approx((10.0, 3.0), abs=spec.deg_per_px)
    side = np.array([8.0, 6.0]) / spec.deg_per_px
    assert d.area_px == pytest.approx(side.prod(), rel=0.05)


def test_frames_are_seeded_and_glare_is_a_white_band():
    obj = SceneObject("disc", "disc", 0.0, 0.0, 30.0, 30.0, (200, 40, 30))
    a = Camera().render([obj], np.random.default_rng(5))
    b = Camera().render([obj], np.random.default_rng(5))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, Camera().render([obj], np.random.default_rng(6)))
    glare = Camera(CameraSpec(glare_probability=1.0)).render([obj], np.random.default_rng(5))
    white_cols = np.flatnonzero((glare == 255).all(axis=(0, 2)))
    assert len(white_cols) == CameraSpec().glare_width_px
    assert np.ptp(white_cols) == len(white_cols) - 1          # one contiguous band


def test_the_camera_clamps_to_its_limits():
    cam = Camera()
    cam.move_by(500.0, -500.0)
    assert (cam.pan_deg, cam.tilt_deg) == (90.0, -30.0)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: SceneObject("x", "star", 0, 0, 1, 1, (0, 0, 0)), "shape: expected one of"),
    (lambda: SceneObject("x", "box", 0, 0, 0, 1, (0, 0, 0)), "width_deg: expected a number >"),
    (lambda: SceneObject("x", "box", 0, 0, 1, 1, (0, 0, 256)), "rgb: expected three integers"),
    (lambda: CameraSpec(fov_deg=0), "fov_deg: expected a number >"),
    (lambda: CameraSpec(glare_probability=2), "glare_probability: expected a number ≤ 1"),
    (lambda: Camera().render([], rng=0), "rng: expected a numpy.random.Generator"),
    (lambda: Camera().render(["box"], np.random.default_rng(0)), r"objects\[0\]: expected"),
    (lambda: rgb_to_hsi(np.zeros((2, 2))), "image: expected an .H, W, 3. RGB array"),
    (lambda: rgb_to_hsi([[[0, 0, 0]]]), "image: expected an .H, W, 3. numpy array"),
    (lambda: rgb_to_hsi(np.full((1, 1, 3), 2.0)), r"image: expected float pixels in \[0, 1\]"),
    (lambda: rgb_to_hsi(np.zeros((1, 1, 3), np.int64)), "image: expected uint8 or float"),
    (lambda: foreground(np.zeros((1, 1, 3)), threshold=0), "threshold: expected a number in"),
    (lambda: segment(np.zeros((2, 2))), "mask: expected a 2-D boolean"),
    (lambda: segment(np.zeros((2, 2), bool), min_area=0), "min_area: expected a whole number"),
])
def test_bad_input_is_reported_by_name(call, match):
    with pytest.raises(FDESError, match=match):
        call()
