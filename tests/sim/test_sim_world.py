"""The simulated lab: sonar geometry and noise, odometry, collisions, moving obstacles,
determinism, and argument validation.

Oracles are independent of the code under test where possible: ray–rectangle
intersection by hand for the sonar, the analytic path for moving obstacles.
"""

import dataclasses

import numpy as np
import pytest

from fdes_theory.errors import FDESTypeError, FDESValueError
from fdes_theory.sim.robot import RobotSpec, sonar_rays
from fdes_theory.sim.world import Map, MovingObstacle, Polygon, World, box, path_position, u_shape

EXACT = RobotSpec().without_noise()


def room_ray_ranges(spec, pose, width=9000.0, height=12000.0):
    """Sonar readings in an empty room: each ray's exit through the walls, by hand."""
    origins, dirs = sonar_rays(spec, pose)
    out = []
    for o, ds in zip(origins, dirs):
        best = np.inf
        for dx, dy in ds:
            tx = (width - o[0]) / dx if dx > 1e-12 else (-o[0] / dx if dx < -1e-12 else np.inf)
            ty = (height - o[1]) / dy if dy > 1e-12 else (-o[1] / dy if dy < -1e-12 else np.inf)
            best = min(best, tx, ty)
        out.append(min(best, spec.sonar_range_mm))
    return np.array(out)


# ----------------------------------------------------------------------------- sonar

def test_front_sonars_read_the_distance_to_a_facing_wall():
    w = World(Map(), (4500, 11000, 90), seed=0, robot=EXACT)   # front face 750 mm from the wall
    r = w.sonar()
    # ±10° sonars: the ray nearest the wall normal is 2.5° off it (5 rays over ±15°)
    np.testing.assert_allclose(r[[3, 4]], 750 / np.cos(np.radians(2.5)), rtol=1e-9)
    assert np.all(np.abs(r[[3, 4]] - 750) < 1.0)


@pytest.mark.parametrize("pose", [(4500, 11000, 90), (1200, 800, 0), (3000, 7000, 137.5),
                                  (8000, 2000, -60), (600, 11400, 180)])
def test_sonar_matches_ray_geometry_in_an_empty_room(pose):
    w = World(Map(), pose, seed=0, robot=EXACT)
    np.testing.assert_allclose(w.sonar(), room_ray_ranges(EXACT, pose), rtol=1e-9, atol=1e-6)


def test_sonar_sees_an_obstacle_and_ignores_the_robot():
    lab = Map(obstacles=(box(4500, 6000, 2000, 200),))          # near face at y = 5900
    w = World(lab, (4500, 5000, 90), seed=0, robot=EXACT)       # front face at y = 5250
    r = w.sonar()
    assert r[3] == pytest.approx(650 / np.cos(np.radians(2.5)))
    assert r[12] == pytest.approx(room_ray_ranges(EXACT, w.pose)[12])  # rear: sees past itself


def test_sonar_sees_inside_a_u_shape():
    u = u_shape(4500, 6000, width=1600, depth=1400, thickness=150, opening_deg=-90)
    w = World(Map(obstacles=(u,)), (4500, 5600, 90), seed=0, robot=EXACT)
    # base inner face at y = 6000 + 700 - 150 = 6550; front face at 5850
    assert w.sonar()[3] == pytest.approx(700 / np.cos(np.radians(2.5)))


def test_dropout_one_reads_max_range_everywhere():
    spec = dataclasses.replace(EXACT, dropout_prob=1.0)
    w = World(Map(), (4500, 11000, 90), seed=0, robot=spec)
    np.testing.assert_array_equal(w.sonar(), np.full(16, spec.sonar_range_mm))
    assert w.sonar_points(w.sonar()).shape == (0, 2)


def test_spurious_echoes_are_short_and_noise_has_the_set_spread():
    pose = (4500, 11000, 90)
    truth = room_ray_ranges(EXACT, pose)
    spur = World(Map(), pose, seed=1, robot=dataclasses.replace(EXACT, spurious_prob=1.0))
    reads = np.array([spur.sonar() for _ in range(50)])
    assert np.all(reads <= truth + 1e-9) and reads.std() > 100
    noisy = World(Map(), pose, seed=1, robot=dataclasses.replace(EXACT, range_sd_mm=20.0))
    err = np.array([noisy.sonar() for _ in range(400)])[:, [3, 4]] - truth[[3, 4]]
    assert abs(err.mean()) < 3 and 17 < err.std() < 23


def test_sonar_points_lie_on_the_wall_ahead():
    w = World(Map(), (4500, 11000, 90), seed=0, robot=EXACT)
    pts = w.sonar_points(w.sonar())
    front = pts[np.abs(pts[:, 0] - 4500) < 300]
    assert len(front) >= 2 and np.all(np.abs(front[:, 1] - 12000) < 20)


# ----------------------------------------------------------------------------- clearance

def test_clearance_is_the_gap_between_body_and_obstacles():
    assert World(Map(), (4500, 11000, 90), seed=0).clearance() == pytest.approx(750)
    turned = World(Map(), (4500, 11000, 45), seed=0).clearance()
    assert turned == pytest.approx(1000 - 250 * np.sqrt(2))      # a corner points at the wall
    lab = Map(obstacles=(box(3000, 3000, 400, 400, angle_deg=45),))
    w = World(lab, (3000 + 200 * np.sqrt(2) + 250 + 120, 3000, 0), seed=0)
    assert w.clearance() == pytest.approx(120)                 # diamond tip to the body's face
    mover = MovingObstacle(box(0, 0, 200, 200), ((5000, 5000),), 0)
    assert World(Map(moving=(mover,)), (5000, 5600, 0), seed=0).clearance() == pytest.approx(250)


# ----------------------------------------------------------------------------- motion, odometry

def test_commands_are_followed_in_free_space():
    w = World(Map(), (2000, 2000, 0), seed=0, robot=EXACT)
    w.step(400, 0, 2.0)
    x, y, theta = w.pose
    assert x == pytest.approx(2000 + 400 * 2.0, abs=400 * w.dt + 1e-6)   # at most one step's lag
    assert y == pytest.approx(2000) and theta == pytest.approx(0)
    w.step(0, 45, 2.0)
    assert w.pose[2] == pytest.approx(90, abs=45 * w.dt + 1e-6)
    assert w.time_s == pytest.approx(4.0) and w.collisions == 0


def test_step_rounds_to_whole_physics_steps():
    w = World(Map(), (2000, 2000, 0), seed=0)
    w.step(100, 0, 0.037)            # 3.7 dt -> 4 steps
    w.step(100, 0, 0.001)            # at least one step
    assert w.time_s == pytest.approx(0.05)


def test_odometry_equals_truth_without_noise():
    w = World(Map(), (2000, 2000, 30), seed=0, robot=EXACT)
    for v, omega in [(300, 0), (200, 40), (0, -90), (250, -15), (-100, 0)]:
        w.step(v, omega, 1.5)
    np.testing.assert_allclose(w.odometry(), w.pose, atol=1e-6)


def test_odometry_drifts_with_noise():
    w = World(Map(), (1000, 1000, 45), seed=3)
    for _ in range(10):
        w.step(500, 0, 1.0)
    x, y, theta = w.pose
    ox, oy, otheta = w.odometry()
    drift = np.hypot(ox - x, oy - y)
    assert drift > 1.0                      # 5 m driven: several mm at least
    # a default P3-AT drifts slowly: heading bias 0.2°/m over 5 m is about 1°
    assert abs(otheta - theta) == pytest.approx(1.0, abs=0.5)


# ----------------------------------------------------------------------------- collisions

def test_driving_into_a_wall_stops_and_counts_one_collision():
    w = World(Map(), (4500, 11000, 90), seed=0, robot=EXACT)
    w.step(300, 0, 4.0)                     # reaches the wall after 2.5 s
    assert w.pose[1] == pytest.approx(12000 - 250, abs=3)
    assert w.collisions == 1 and w.in_contact and w.clearance() == 0
    w.step(300, 0, 2.0)                     # keeps pushing: still one
    assert w.collisions == 1 and w.pose[1] < 12000 - 247
    w.step(-200, 0, 1.0)                    # backs off, then hits again
    assert w.collisions == 1 and not w.in_contact and w.clearance() > 150
    w.step(300, 0, 2.0)
    assert w.collisions == 2


def test_collision_with_a_u_shape_and_a_moving_obstacle():
    u = u_shape(4500, 6000, width=1600, depth=1400, thickness=150, opening_deg=-90)
    w = World(Map(obstacles=(u,)), (4500, 5600, 90), seed=0, robot=EXACT)
    w.step(300, 0, 4.0)
    assert w.collisions == 1 and w.pose[1] == pytest.approx(6550 - 250, abs=3)
    mover = MovingObstacle(box(0, 0, 400, 400), ((4500, 9000), (4500, 3000)), 500, "pingpong")
    w = World(Map(moving=(mover,)), (4500, 5000, 0), seed=0, robot=EXACT)
    w.step(0, 0, 8.0)                       # it runs the robot over: the robot is pushed
    assert w.collisions >= 1 and w.pose[1] < 5000 - 100


# ----------------------------------------------------------------------------- moving obstacles

@pytest.mark.parametrize("mode", ["loop", "pingpong"])
def test_moving_obstacle_follows_its_waypoints(mode):
    wp = ((1000, 1000), (3000, 1000), (3000, 4000))
    m = MovingObstacle(box(0, 0, 300, 300), wp, 250.0, mode, start_delay_s=0.5)
    w = World(Map(moving=(m,)), (7000, 9000, 0), seed=0)
    seen = []
    for _ in range(100):
        w.step(0, 0, 0.25)
        seen.append(w.moving_positions[0])
        np.testing.assert_allclose(seen[-1], m.position_at(w.time_s), atol=1e-6)
    seen = np.array(seen)
    for p in wp:                            # 25 s at 250 mm/s: it passes every waypoint
        assert np.hypot(*(seen - p).T).min() < 250 * 0.25
    assert np.all(seen[:1] == wp[0])        # still waiting at 0.25 s


def test_path_position_loop_pingpong_and_delay():
    wp = [(0, 0), (100, 0)]
    assert path_position(wp, 10, "loop", 15).tolist() == [50, 0]   # on the way back
    assert path_position(wp, 10, "pingpong", 25).tolist() == [50, 0]
    assert path_position(wp, 10, "pingpong", -3).tolist() == [0, 0]
    assert path_position([(5, 5)], 10, "loop", 7).tolist() == [5, 5]
    m = MovingObstacle(box(0, 0, 10, 10), wp, 10, "loop", start_delay_s=2)
    assert m.position_at(3).tolist() == [10, 0]


# ----------------------------------------------------------------------------- determinism

def run(seed, n=60):
    lab = Map(obstacles=(box(4500, 6000, 1500, 400), u_shape(2000, 3000, 1500, 1200, 150, 0)),
              moving=(MovingObstacle(box(0, 0, 400, 400), ((6500, 2000), (6500, 9000)), 300,
                                     "pingpong"),))
    w = World(lab, (4500, 1500, 90), seed=seed)
    cmds = np.random.default_rng(99).uniform([-50, -60, 0.02], [400, 60, 0.2], size=(n, 3))
    poses, sonar, odo = [], [], []
    for v, omega, t in cmds:
        sonar.append(w.sonar())
        w.step(v, omega, t)
        poses.append(w.pose)
        odo.append(w.odometry())
    return np.array(poses), np.array(sonar), np.array(odo), w.collisions


def test_same_seed_same_commands_are_bit_identical():
    a, b = run(7), run(7)
    for x, y in zip(a[:3], b[:3]):
        np.testing.assert_array_equal(x, y)
    assert a[3] == b[3]


def test_different_seed_gives_different_sonar():
    a, b = run(7, n=5), run(8, n=5)
    assert not np.array_equal(a[1], b[1])


def test_random_streams_are_separate():
    # reading the sonar more often must not change the odometry's drift
    w1, w2 = (World(Map(), (2000, 2000, 0), seed=5) for _ in range(2))
    for k in range(20):
        w1.sonar()
        if k % 2:
            w2.sonar()
            w2.sonar()
        w1.step(300, 10, 0.1)
        w2.step(300, 10, 0.1)
    assert w1.odometry() == w2.odometry() and w1.pose == w2.pose


# ----------------------------------------------------------------------------- validation

@pytest.mark.parametrize("make, error, match", [
    (lambda: Polygon([(0, 0), (1, 0)]), FDESValueError, "points: expected at least 3"),
    (lambda: Polygon([(0, 0), (4, 0), (0, 3), (1, 3)]), FDESValueError, "points: the outline"),
    (lambda: Polygon([(0, 0), (1, 0), (2, 0)]), FDESValueError, "points: the polygon has no area"),
    (lambda: Polygon([(0, 0), (1, 0), (1, 0), (0, 1)]), FDESValueError, "points: vertices 1 and 2"),
    (lambda: Polygon("abc"), FDESTypeError, "points"),
    (lambda: box(0, 0, -1, 1), FDESValueError, "w: expected a number > 0"),
    (lambda: u_shape(0, 0, 1000, 800, 600), FDESValueError, "thickness"),
    (lambda: MovingObstacle(box(0, 0, 1, 1), ((0, 0),), 10, "bounce"), FDESValueError, "mode"),
    (lambda: MovingObstacle(box(0, 0, 1, 1), ((0, 0),), -1), FDESValueError, "speed_mm_s"),
    (lambda: MovingObstacle((0, 0), ((0, 0),), 1), FDESTypeError, "shape"),
    (lambda: Map(obstacles=(1,)), FDESTypeError, r"obstacles\[0\]"),
    (lambda: Map(width_mm=0), FDESValueError, "width_mm"),
    (lambda: RobotSpec(spurious_prob=-0.1), FDESValueError, "spurious_prob"),
    (lambda: RobotSpec(rays_per_beam=0), FDESValueError, "rays_per_beam"),
    (lambda: RobotSpec(sonar_mounts=((0, 0),)), FDESValueError, "sonar_mounts"),
    (lambda: World(Map(), (100, 100, 0), seed=0), FDESValueError, "start_pose"),
    (lambda: World(Map(obstacles=(box(2000, 2000, 300, 300),)), (2000, 2000, 0), seed=0),
     FDESValueError, "start_pose"),
    (lambda: World(Map(), (2000, 2000), seed=0), FDESValueError, "start_pose"),
    (lambda: World(Map(), (2000, 2000, 0), seed=1.5), FDESTypeError, "seed"),
    (lambda: World("lab", (2000, 2000, 0), seed=1), FDESTypeError, "map"),
    (lambda: World(Map(), (2000, 2000, 0), seed=1, dt=0), FDESValueError, "dt"),
    (lambda: World(Map(), (2000, 2000, 0), seed=1).step(float("nan"), 0, 1), FDESValueError,
     "v_mm_s"),
    (lambda: World(Map(), (2000, 2000, 0), seed=1).step(0, "fast", 1), FDESTypeError,
     "omega_deg_s"),
    (lambda: World(Map(), (2000, 2000, 0), seed=1).step(0, 0, 0), FDESValueError, "duration_s"),
    (lambda: World(Map(), (2000, 2000, 0), seed=1).sonar_points(np.zeros(3)), FDESValueError,
     "ranges"),
])
def test_bad_arguments_are_named(make, error, match):
    with pytest.raises(error, match=match):
        make()
