"""The navigation measures of §5.5 on hand-made episodes."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fdes_theory.errors import FDESTypeError, FDESValueError
from fdes_theory.sim.metrics import (
    delta_v,
    episode_metrics,
    mean_radius_of_curvature,
    radii_of_curvature,
)


def circle(radius, step_deg, n, centre=(0.0, 0.0), phase_deg=0.0):
    phi = np.radians(phase_deg + step_deg * np.arange(n))
    return np.c_[centre[0] + radius * np.cos(phi), centre[1] + radius * np.sin(phi)]


@pytest.mark.parametrize("radius, step_deg", [(1000, 1.0), (250, 5.0), (4000, 0.2)])
def test_r_cur_of_a_sampled_circle_is_its_radius(radius, step_deg):
    # §5.5 measure 6; for chords of angle φ the formula gives r / cos(φ/2) exactly
    r = mean_radius_of_curvature(circle(radius, step_deg, 200))
    assert r == pytest.approx(radius / np.cos(np.radians(step_deg) / 2), rel=1e-9)
    assert r == pytest.approx(radius, rel=1e-3)


def test_r_cur_excludes_straight_and_standing_cycles():
    line = np.c_[np.arange(10.0), 2 * np.arange(10.0)]
    assert np.isnan(mean_radius_of_curvature(line))              # straight: no finite radius
    arc = circle(500, 2.0, 20)
    waited = np.vstack([np.repeat(arc[:1], 10, axis=0), arc])     # stands still, then drives
    # standing cycles (Δp = 0) drop out, and so does the first moving one (Δ²p ∥ Δp)
    assert np.isnan(radii_of_curvature(waited)[:10]).all()
    assert mean_radius_of_curvature(waited) == pytest.approx(mean_radius_of_curvature(arc))
    # a robot that stops every other cycle has no defined R_cur at all
    assert np.isnan(mean_radius_of_curvature(np.repeat(arc, 2, axis=0)))
    assert np.isnan(mean_radius_of_curvature([[0, 0], [1, 1]]))   # K < 3


@given(st.floats(-np.pi, np.pi), st.floats(-1e4, 1e4), st.floats(-1e4, 1e4),
       st.floats(0.1, 10))
def test_r_cur_is_invariant_under_rigid_motion_and_scales(angle, dx, dy, scale):
    p = circle(800, 3.0, 30) + np.c_[np.zeros(30), np.linspace(0, 300, 30)]  # a helix-like arc
    c, s = np.cos(angle), np.sin(angle)
    q = scale * p @ np.array([[c, s], [-s, c]]) + [dx, dy]
    assert mean_radius_of_curvature(q) == pytest.approx(scale * mean_radius_of_curvature(p),
                                                        rel=1e-6)


def test_delta_v_by_hand():
    # §5.5 measure 5: (|10-0|/0.05 + |10-10|/0.05 + |4-10|/0.1 + |-6-4|/0.02) / 4
    omega = [0, 10, 10, 4, -6]
    t_p = [0.05, 0.05, 0.1, 0.02, 0.05]
    assert delta_v(omega, t_p) == pytest.approx((200 + 0 + 60 + 500) / 4)
    assert np.isnan(delta_v([3.0], [0.05]))


def test_episode_metrics_by_hand():
    pos = [[0, 0], [300, 400], [300, 1400], [1300, 1400]]
    m = episode_metrics(pos, [0, 20, 20, -10], [0.05, 0.05, 0.04, 0.05], [400, 350, 300, 350],
                        collisions=1, reached=False, time_s=12.5)
    assert m["D_obs_mm"] == pytest.approx(350)
    assert m["D_tra_mm"] == pytest.approx(500 + 1000 + 1000)
    assert m["t_nav_ms"] == pytest.approx(12500)
    assert m["COL"] == 1 and m["reached"] is False
    assert m["dv_deg_s2"] == pytest.approx((400 + 0 + 750) / 3)
    # k = 3: Δp = (0, 1000), Δ²p = (-300, 600): R = 1000³ / |0·600 − 1000·(−300)|
    # k = 4: Δp = (1000, 0), Δ²p = (1000, -1000): R = 1000³ / 1000²
    assert m["R_cur_mm"] == pytest.approx((1e9 / 3e5 + 1e3) / 2)
    assert set(m) == {"D_obs_mm", "D_tra_mm", "t_nav_ms", "COL", "dv_deg_s2", "R_cur_mm",
                      "reached"}


@pytest.mark.parametrize("kwargs, error, match", [
    ({"positions": [[0, 0, 0]]}, FDESValueError, "positions: expected shape"),
    ({"positions": np.zeros((0, 2))}, FDESValueError, "positions"),
    ({"omega_deg_s": [0, 1]}, FDESValueError, "omega_deg_s"),
    ({"t_p_s": [0.05, 0, 0.05]}, FDESValueError, "t_p_s"),
    ({"clearance_mm": [1, 2, np.nan]}, FDESValueError, "clearance_mm"),
    ({"collisions": -1}, FDESValueError, "collisions"),
    ({"collisions": 1.5}, FDESTypeError, "collisions"),
    ({"reached": "yes"}, FDESTypeError, "reached"),
    ({"time_s": -1}, FDESValueError, "time_s"),
])
def test_episode_metrics_validates(kwargs, error, match):
    args = dict(positions=[[0, 0], [1, 0], [2, 1]], omega_deg_s=[0, 1, 2],
                t_p_s=[0.05] * 3, clearance_mm=[1, 2, 3], collisions=0, reached=True, time_s=1)
    args.update(kwargs)
    with pytest.raises(error, match=match):
        episode_metrics(**args)
