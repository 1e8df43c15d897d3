"""The quick forms of one Chapter 5 decision cycle against their straightforward forms.

Every quick form (one batched numpy call where there were several, plain floats where
numpy handled one number, a pruned search) must give the same numbers to the last bit;
these tests compare them on random situations with exact equality. The references use
only operations whose results do not depend on the CPU (no numpy SIMD transcendentals).
"""

import math

import numpy as np
import pytest

from fdes_theory.apps import navigation as nav
from fdes_theory.apps.cases import case
from fdes_theory.sim import world as world_mod
from fdes_theory.sim.geometry import hypot, libm
from fdes_theory.sim.world import World


def _schemas_reference(pose, nearest, second, points):
    """schemas() and the subgoal distances in numpy arrays (§5.2), with the operations
    that give the same bits on every CPU: atan2 by the C library (geometry.libm),
    distances √(dx² + dy²), |r − o|³ as a product, the force summed in order (cumsum)."""
    x, y, th = pose
    goals = np.array([second, nearest], dtype=float) - (x, y)
    v1, v2 = np.degrees(libm(math.atan2, goals[:, 1], goals[:, 0])).tolist()
    dist = np.array([nearest, second], dtype=float) - (x, y)
    d1, d2 = hypot(dist[:, 0], dist[:, 1]).tolist()
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return (v1, v2, float(nav.wrap(th))), d1, d2
    d = (x, y) - pts
    r = hypot(d[:, 0], d[:, 1])
    if not r.all():
        d, r = d[r > 0], r[r > 0]
    force = np.cumsum(np.vstack([np.zeros(2), d / (r * r * r)[:, None]]), axis=0)[-1]  # 0 + …
    away = math.degrees(math.atan2(force[1], force[0]))
    normals = nav.wrap(np.array([away + 90.0, away - 90.0]))
    v3 = normals[np.argmin(np.abs(nav.wrap(normals - th)))]
    return (v1, v2, float(v3)), d1, d2


@pytest.mark.parametrize("seed", range(4))
def test_situation_is_the_straightforward_form(seed):
    rng = np.random.default_rng(seed)
    for _ in range(300):
        pose = tuple(rng.uniform([0, 0, -180], [9000, 12000, 180]).tolist())
        nearest, second = rng.uniform(0, 9000, (2, 2))
        k = int(rng.integers(0, 17))
        points = rng.uniform(0, 9000, (k, 2))
        if k and rng.random() < 0.2:
            points[0] = pose[:2]                     # an echo at the robot: r = 0
        got = nav._situation(pose, nearest, second, points)
        assert got == _schemas_reference(pose, nearest, second, points)
        angles = got[0]
        z = nav._readings(angles, 800.0, got[1], got[2])
        assert z == nav.inputs(nav.Schemas(*angles), 800.0, got[1], got[2])


def test_heading_and_oc_in_floats():
    rng = np.random.default_rng(7)
    for _ in range(2000):
        beta = rng.uniform(0, 1, 3) * (rng.random(3) < 0.8)
        angles = tuple(rng.uniform(-180, 180, 3).tolist())
        if beta.any():  # eq. 5.1 in numpy arrays: cos, sin and atan2 of the C library
            t = np.radians(angles)
            re = np.cumsum(beta * libm(math.cos, t))[-1]
            im = np.cumsum(beta * libm(math.sin, t))[-1]
            assert nav.heading(beta, nav.Schemas(*angles)) == math.degrees(math.atan2(im, re))
        o, c = rng.uniform(0, 1, (2, 3))
        assert nav._oc(o, c) == float(np.mean(o) * np.mean(c))
        e = float(rng.uniform(-720, 720))
        omega = 0.7 * nav.CH5.kappa * float(nav.wrap(np.float64(e)))   # wrap() in numpy
        assert nav.velocity_command(e, 0.7)[1] == omega
        assert nav.velocity_command(np.float64(e), 0.7)[1] == omega


def test_sonar_with_points_is_sonar_then_sonar_points():
    sc = case(5, 1)
    a, b = World(sc.world, sc.start, seed=3), World(sc.world, sc.start, seed=3)
    for k in range(30):
        est = a.odometry()
        ranges, points = a._sonar(est)
        expected = b.sonar()
        assert np.array_equal(ranges, expected)
        assert np.array_equal(points, b.sonar_points(expected, est))
        for w in (a, b):
            w.step(150.0, 20.0 * np.sin(k), 0.05)


def test_clearances_over_the_near_segments_only():
    rng = np.random.default_rng(11)
    w = World(case(5, 3).world, case(5, 3).start, seed=0)
    p = np.column_stack([rng.uniform(-300, 9300, 3000), rng.uniform(-300, 12300, 3000),
                         rng.uniform(-180, 180, 3000)])
    x, y = p[:, :1], p[:, 1:2]
    a = np.radians(p[:, 2:])
    c, s = np.cos(a), np.sin(a)
    lx, ly = w._body_local
    body = world_mod._outline(c * lx - s * ly + x, s * lx + c * ly + y)
    near = world_mod._least_distances_near(body, w._static_segs, x, y, w._body_radius)
    every = world_mod._least_distances(body, w._static_segs)
    assert np.array_equal(near, every)
    assert (every == 0).any() and (every > 0).any()      # touching and clear poses both


@pytest.mark.parametrize("where", ["moving", "wall"])
def test_direct_physics_step_is_space_step(where):
    if where == "moving":                                # a moving obstacle
        lab, start = case(5, 4).world, case(5, 4).start
    else:                                                # straight into a wall and along it
        lab, start = world_mod.Map(), (1000.0, 600.0, -80.0)
    a, b = World(lab, start, seed=1), World(lab, start, seed=1)
    b._physics = b.space.step                            # pymunk's own Space.step
    for k in range(60):
        v, omega = 300.0, 10.0 * np.cos(0.3 * k)
        for w in (a, b):
            w.step(v, omega, 0.1)
        assert a.pose == b.pose and a.odometry() == b.odometry()
        assert a.collisions == b.collisions
    assert where == "moving" or a.collisions > 0


def test_reading_distances_in_floats():
    from fdes_theory.sim.robot import RobotSpec

    rng = np.random.default_rng(5)
    spec = RobotSpec()
    for _ in range(500):
        r = rng.uniform(0, spec.sonar_range_mm, spec.n_sonars)
        r[rng.random(spec.n_sonars) < 0.3] = spec.sonar_range_mm
        assert (nav._reading_distances(nav._mount_lists(spec), r)
                == nav.reading_distances(spec, r).tolist())


@pytest.mark.parametrize("name", ["fdes", "des", "arbitration"])
def test_step_is_decide(name):
    """nav.step (the packed cycle's raw results, its array as the memory) against decide()
    and its Decision, cycle after cycle, and against the reference cycle."""
    from fdes_theory.behavior import ModulatorState, decide

    coord = nav.coordinator(name)
    rng = np.random.default_rng(3)
    memory = state = ref = nav.start(coord)
    for _ in range(60):
        angles = tuple(rng.uniform(-180, 180, 3).tolist())
        z = nav._readings(angles, float(rng.uniform(0, 3000)), *sorted(rng.uniform(0, 3000, 2)))
        beta, oc, memory, winner = nav.step(coord, memory, angles, z)
        d = decide(coord, state, z, angles)
        r = decide(coord, ref, z, angles, form="reference")
        for x in (d, r):
            assert beta.tolist() == x.beta.tolist() and winner == x.winner
            assert oc == float(np.mean(x.observability) * np.mean(x.controllability))
        as_state = nav.memory_state(coord, memory)
        assert type(as_state) is ModulatorState
        for a, b in ((as_state, d.state), (as_state, r.state)):
            assert np.array_equal(a.behaviors, b.behaviors)
            assert all(np.array_equal(u, v) for u, v in zip(a.sensors, b.sensors, strict=True))
        state, ref = d.state, r.state
