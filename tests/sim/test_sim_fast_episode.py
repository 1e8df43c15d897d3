"""The quick paths of an episode give the numbers of the straightforward ones, exactly.

World.clearances computes D_obs for a whole log at once; World.sonar, sonar_points and
step skip pymunk's Python objects and re-validation of the World's own arrays. None of
this may change a single digit: same seed, same numbers (DESIGN: determinism).
"""

import numpy as np
import pytest

from fdes_theory.apps import nav_episode
from fdes_theory.apps.cases import ch5_case
from fdes_theory.errors import FDESValueError
from fdes_theory.sim import world as world_module
from fdes_theory.sim.robot import RobotSpec, corrupt_ranges, sonar_points
from fdes_theory.sim.world import Map, MovingObstacle, World, box, path_position, u_shape


def random_poses(w: World, k: int, seed: int) -> np.ndarray:
    """Poses over the map and on and next to the obstacle vertices (some overlap)."""
    rng = np.random.default_rng(seed)
    out = [(rng.uniform(0, w.map.width_mm), rng.uniform(0, w.map.height_mm),
            rng.uniform(-180, 180)) for _ in range(k)]
    for p in w.obstacle_outlines():
        out += [(x + dx, y + dy, rng.uniform(-180, 180))
                for x, y in p[:3] for dx, dy in rng.normal(0, 300, (2, 2))]
    return np.array(out)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_clearances_are_clearance_at_each_pose(n):
    scenario = ch5_case(n)
    w = World(scenario.world, scenario.start, seed=0)
    poses = random_poses(w, 30, n)
    rng = np.random.default_rng(n)
    moving = rng.uniform(0, 9000, (len(poses), len(w.map.moving), 2))
    one_by_one = []
    for (x, y, theta), at in zip(poses, moving):
        w._body.position, w._body.angle = (x, y), np.radians(theta)
        for (body, _), p in zip(w._moving, at):
            body.position = tuple(p)
        one_by_one.append(w.clearance())
    # clearance() reads the pose back from pymunk: the batch gets the same numbers
    poses = np.array([w.pose for w._body.position, w._body.angle in
                      ((tuple(p[:2]), np.radians(p[2])) for p in poses)])
    got = w.clearances(poses, moving if len(w.map.moving) else None)
    assert np.array_equal(got, one_by_one)
    assert (got == 0).any() and (got > 0).any()


def test_clearances_cover_more_poses_than_one_block():
    scenario = ch5_case(2)
    w = World(scenario.world, scenario.start, seed=0)
    poses = random_poses(w, world_module._CHUNK + 7, 5)
    whole = w.clearances(poses)
    parts = np.concatenate([w.clearances(poses[:3]), w.clearances(poses[3:])])
    assert np.array_equal(whole, parts) and len(whole) == len(poses)


def test_clearances_default_to_the_moving_obstacles_where_they_are():
    scenario = ch5_case(4)
    w = World(scenario.world, scenario.start, seed=0)
    w.step(100.0, 20.0, 7.0)
    assert w.clearances([w.pose])[0] == w.clearance()
    here = w.clearances([w.pose], w.moving_positions[None])[0]
    on_the_robot = w.clearances([w.pose], np.array(w.pose[:2])[None, None])[0]
    assert here == w.clearance() > 0 and on_the_robot == 0


@pytest.mark.parametrize("args, name", [
    (([1.0, 2.0],), "poses"),
    (([[1.0, 2.0, np.nan]],), "poses"),
    (([[4500, 3000, 0]], np.zeros((1, 2, 2))), "moving_positions"),
])
def test_clearances_name_bad_arguments(args, name):
    w = World(ch5_case(4).world, ch5_case(4).start, seed=0)
    with pytest.raises(FDESValueError, match=f"^{name}:"):
        w.clearances(*args)


@pytest.mark.parametrize("n", [1, 4])
def test_the_episode_log_has_clearance_of_every_cycle(n, monkeypatch):
    """run_episode computes D_obs after the loop; the old way asked at every cycle."""
    asked = []
    step = World.step

    def step_and_ask(self, *args):
        asked.append(self.clearance())           # the pose the cycle was logged at
        step(self, *args)

    monkeypatch.setattr(World, "step", step_and_ask)
    ep = nav_episode.run(5, n, "fdes", 3, time_limit_s=4.0)
    assert len(ep.clearance) == len(ep.pose) > 10
    assert ep.clearance == asked
    assert ep.metrics["D_obs_mm"] == float(np.mean(asked))


def test_sonar_points_take_any_valid_input_with_the_same_result():
    spec = RobotSpec()
    r = np.full(16, spec.sonar_range_mm)
    r[[1, 4, 9]] = [300.0, 1000.0, 2500.5]
    pose = (1234.5, 876.25, 33.3)
    fast = sonar_points(spec, r, pose)
    assert np.array_equal(fast, sonar_points(spec, r.tolist(), list(pose)))
    assert np.array_equal(fast, sonar_points(spec, r.astype(np.float32).astype(float), pose))
    w = World(Map(), (2000, 2000, 0), seed=1)
    assert np.array_equal(w.sonar_points(r, pose), fast)
    with pytest.raises(FDESValueError, match="^ranges:"):
        w.sonar_points(np.where(r > 400, r, np.nan), pose)
    with pytest.raises(FDESValueError, match="^pose:"):
        w.sonar_points(r, (1.0, 2.0, float("inf")))


def test_corrupt_ranges_draws_four_numbers_per_sonar_in_order():
    """The noise is the documented recipe on normal, spurious, length, dropout draws."""
    spec = RobotSpec(spurious_prob=0.3, dropout_prob=0.3)
    true = np.linspace(0, spec.sonar_range_mm, 16)
    got = corrupt_ranges(spec, true, np.random.default_rng(11))
    g = np.random.default_rng(11)
    gauss, spur, length, drop = g.standard_normal(16), g.random(16), g.random(16), g.random(16)
    out = np.where(true < spec.sonar_range_mm, true + spec.range_sd_mm * gauss, true)
    out = np.where(spur < spec.spurious_prob, length * np.clip(out, 0, None), out)
    out = np.where(drop < spec.dropout_prob, spec.sonar_range_mm, out)
    assert np.array_equal(got, np.clip(out, 0.0, spec.sonar_range_mm))


def test_step_and_pose_without_the_direct_chipmunk_calls_are_the_same(monkeypatch):
    scenario = ch5_case(4)
    fast = World(scenario.world, scenario.start, seed=2)
    plain = World(scenario.world, scenario.start, seed=2)
    for k in range(6):
        fast.step(200.0, 25.0 - 10 * k, 0.3)
        with monkeypatch.context() as m:
            m.setattr(world_module, "_CP", None)
            plain.step(200.0, 25.0 - 10 * k, 0.3)
            plain_pose = plain.pose
        assert fast.pose == plain_pose and fast.odometry() == plain.odometry()


def test_a_scripted_run_gives_the_numbers_it_gave_before_the_quick_paths():
    """Recorded with the straightforward code (before World.clearances and the direct
    chipmunk calls): a moving obstacle, a U-shape, noise on; to the last digit. The
    vectorised ray cast (sim.raycast) kept every number; the echo points, now the sonar
    axes' unit vectors turned by the heading instead of cos/sin of the summed angle,
    moved in the last digit of their sum (5835776.911769258 before)."""
    lab = Map(obstacles=(box(4500, 6000, 1500, 400), u_shape(2000, 3000, 1500, 1200, 150, 0)),
              moving=(MovingObstacle(box(0, 0, 400, 400), ((6500, 2000), (6500, 9000)), 300,
                                     "pingpong"),))
    w = World(lab, (4500, 1500, 90), seed=7)
    cmds = np.random.default_rng(99).uniform([-50, -60, 0.02], [400, 60, 0.2], size=(60, 3))
    sonar, clear, pts = [], [], []
    for v, omega, t in cmds:
        r = w.sonar()
        sonar.append(r)
        clear.append(w.clearance())
        pts.append(w.sonar_points(r, w.odometry()).sum())
        w.step(v, omega, t)
    assert w.pose == (4384.621685529754, 2654.417796813193, 119.85984878614185)
    assert w.odometry() == (4348.351220994658, 2663.399191628811, 122.17051518029898)
    assert float(np.sum(sonar)) == 2622838.8930011354
    assert float(np.sum(clear)) == 91734.6417852012
    assert float(np.sum(pts)) == 5835776.911769259


@pytest.mark.parametrize("mode", ["loop", "pingpong"])
def test_path_position_is_the_same_with_its_path_worked_out_once(mode):
    """A tuple of waypoints (a MovingObstacle's) is cached; a list is worked out each call."""
    wp = ((4383.8, 5515.5), (5269.1, 4304.6), (6000.0, 5000.0))
    for t in np.random.default_rng(4).uniform(-5, 200, 50):
        cached = path_position(wp, 300.0, mode, float(t))
        assert np.array_equal(cached, path_position([list(p) for p in wp], 300.0, mode, float(t)))
    cached[0] = -1.0                                 # the answer is the caller's to keep
    assert path_position(wp, 300.0, mode, 0.0)[0] == wp[0][0]
