//! The deceptive maze of Lehman and Stanley (2011) as shipped in
//! `experiments/scenarios/deceptive-maze.toml`: its bounds, its start and goal, its deception
//! (walls between start and goal), its narrowest passages against the robot's diameter, and the
//! goal radar's slices at known poses in it.

use ares_sim::brains::ConstantBrain;
use ares_sim::geometry::Edge;
use ares_sim::sensors::GoalRadarConfig;
use ares_sim::{Pose, RngKey, Scenario, Vec2};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// Metres per maze unit.
const UNIT: f64 = 0.025;

fn maze() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments/scenarios/deceptive-maze.toml");
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A maze point given in the paper's units (y down) in metres (y up).
fn at(x: f64, y: f64) -> Vec2 {
    Vec2::new(UNIT * x, UNIT * (205.0 - y))
}

fn close(a: Vec2, b: Vec2) -> bool {
    (a - b).norm_sq() < 1e-18
}

#[test]
fn the_maze_is_the_papers_scaled_and_flipped() {
    let s = maze();
    let arena = &s.world.arena;
    // Eleven walls, each a four-cornered box.
    assert_eq!(arena.polygons().len(), 11);
    assert!(arena.polygons().iter().all(|p| p.len() == 4));
    // Bounds: the boundary (the first four boxes) spans 5 to 200 units, and half a wall's
    // thickness (0.01 m) beyond; the walls that end on it poke into it, not out of the maze.
    let bounds = |polys: &[Vec<Vec2>]| {
        let (mut lo, mut hi) = (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN));
        for p in polys.iter().flatten() {
            lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        (lo, hi)
    };
    let (lo, hi) = bounds(&arena.polygons()[..4]);
    for (got, want) in [(lo.x, 0.115), (lo.y, 0.115), (hi.x, 5.01), (hi.y, 5.01)] {
        assert!((got - want).abs() < 1e-9, "bounds {lo:?} {hi:?}");
    }
    let (lo, hi) = bounds(arena.polygons());
    assert!(
        lo.x > 0.11 && lo.y > 0.11 && hi.x < 5.015 && hi.y < 5.015,
        "{lo:?} {hi:?}"
    );
    // Start (36, 184) heading +x; goal (31, 20).
    let start = s.starts()[0];
    assert!(
        close(Vec2::new(start.x, start.y), at(36.0, 184.0)),
        "{start:?}"
    );
    assert_eq!(start.heading, 0.0);
    let radar = s.world.robot.goal_radar.expect("a goal radar");
    assert!(close(radar.goal(), at(31.0, 20.0)), "{:?}", radar.goal);
    // The robot is ARSim's, radius 0.2 m: the paper's 8 units.
    assert_eq!(s.world.robot.body.radius, 8.0 * UNIT);
    // Its inputs: six rangefinders and the radar's four slices.
    let names: Vec<String> = (1..=6)
        .map(|i| format!("laser{i}"))
        .chain((1..=4).map(|i| format!("radar{i}")))
        .collect();
    assert_eq!(s.world.robot.input_names(), names);
}

#[test]
fn the_start_is_clear_and_the_straight_line_to_the_goal_is_walled() {
    let s = maze();
    let arena = &s.world.arena;
    let start = s.starts()[0];
    let start = Vec2::new(start.x, start.y);
    // 16 units above the bottom wall, less half its thickness: 0.39 m, more than the radius.
    let clearance = arena.clearance(start);
    assert!((clearance - 0.39).abs() < 1e-9, "{clearance}");
    assert!(clearance > s.world.robot.body.radius);
    assert_eq!(arena.polygon_containing(start), None);
    let goal = s.world.robot.goal_radar.unwrap().goal();
    assert!(arena.clearance(goal) > s.world.robot.body.radius);
    // The deception: the straight line from start to goal crosses wall 5, (5, 49)-(57, 53),
    // the wall below the goal that closes the dead end (it also passes a unit from the end of
    // wall 9, (5, 80)-(33, 121), where no robot fits).
    let crossing: Vec<usize> = arena
        .polygons()
        .iter()
        .enumerate()
        .filter(|(_, poly)| {
            (0..poly.len())
                .any(|i| Edge::new(poly[i], poly[(i + 1) % poly.len()]).blocks_segment(start, goal))
        })
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(crossing, [5], "walls crossed (numbered from 1)");
}

#[test]
fn the_narrowest_passages_are_wider_than_the_robot() {
    let s = maze();
    let arena = &s.world.arena;
    let diameter = 2.0 * s.world.robot.body.radius;
    // The two narrowest gaps of the paper's maze (in units, between the wall segments), each
    // 1.4 to 1.6 robot diameters wide there as here: a robot at the gap's middle is clear of
    // every wall, with at most half the gap (less the walls' boxes) of clearance.
    for (a, b, gap) in [
        // From wall 9's end (33, 121) to the vertical wall x = 56: 23 units.
        (at(33.0, 121.0), at(56.0, 121.0), 23.0),
        // From wall 11's end (133, 30) to the top boundary y = 5: 25 units.
        (at(133.0, 30.0), at(133.0, 5.0), 25.0),
    ] {
        assert!(gap / 16.0 > 1.4 && gap / 16.0 < 1.6);
        let mid = (a + b) * 0.5;
        let clearance = arena.clearance(mid);
        let half = 0.5 * gap * UNIT - 0.01;
        assert!(
            clearance <= half + 1e-12,
            "{gap} units: {clearance} > {half}"
        );
        assert!(clearance > 0.5 * diameter, "{gap} units: {clearance}");
    }
}

/// The radar's slice for a robot at `centre` heading `heading`.
fn lit(radar: &GoalRadarConfig, centre: Vec2, heading: f64) -> usize {
    let mut out = [f64::NAN; 4];
    let (sin_h, cos_h) = ares_sim::math::sin_cos(heading);
    radar.read_at(centre, cos_h, sin_h, &mut out);
    let on: Vec<usize> = (0..4).filter(|&i| out[i] == 1.0).collect();
    assert_eq!(on.len(), 1, "{out:?}");
    assert!(out.iter().all(|&r| r == 0.0 || r == 1.0), "{out:?}");
    on[0]
}

#[test]
fn the_radar_lights_the_goals_quarter() {
    let s = maze();
    let radar = s.world.robot.goal_radar.unwrap();
    let goal = radar.goal();
    let (front, left, back, right) = (0, 1, 2, 3);
    // From the start the goal is nearly straight up (bearing 91.7 degrees): left while heading
    // +x, ahead while heading +y, right while heading -x, behind while heading -y.
    let start = Vec2::new(s.starts()[0].x, s.starts()[0].y);
    assert_eq!(lit(&radar, start, 0.0), left);
    assert_eq!(lit(&radar, start, FRAC_PI_2), front);
    assert_eq!(lit(&radar, start, PI), right);
    assert_eq!(lit(&radar, start, -FRAC_PI_2), back);
    // On the borders ahead (the goal 0.5 m off on both axes, exactly), the slice anticlockwise
    // of the border lights: +45 degrees is left, -45 front. (The borders behind, +135 back and
    // -135 right, cannot be met exactly with this goal, whose x is not a binary fraction: the
    // radar's unit tests show them.)
    let d = 0.5;
    for (centre, slice) in [
        (Vec2::new(goal.x - d, goal.y - d), left),
        (Vec2::new(goal.x - d, goal.y + d), front),
    ] {
        let offset = goal - centre;
        assert_eq!(offset.x.abs(), offset.y.abs(), "an exact border");
        assert_eq!(lit(&radar, centre, 0.0), slice, "{offset:?}");
    }
    // Just off a border, the bearing decides.
    assert_eq!(
        lit(&radar, Vec2::new(goal.x - d, goal.y - d + 1e-6), 0.0),
        front
    );
    assert_eq!(
        lit(&radar, Vec2::new(goal.x - d + 1e-6, goal.y - d), 0.0),
        left
    );
}

/// The world reads the radar where the brain's inputs say, at the pose before the step.
#[test]
fn the_world_reads_the_radar_into_its_inputs() {
    let s = maze();
    let mut world = s.world();
    let first = world
        .input_names()
        .iter()
        .position(|n| n == "radar1")
        .unwrap();
    let mut still = ConstantBrain([0.0, 0.0]);
    let start = s.starts()[0];
    for (heading, slice) in [(0.0, 1), (FRAC_PI_2, 0), (PI, 3), (-FRAC_PI_2, 2)] {
        world.reset(Pose { heading, ..start }, &RngKey::default());
        world.step(&mut still);
        let mut want = [0.0; 4];
        want[slice] = 1.0;
        assert_eq!(
            world.readings()[first..first + 4],
            want,
            "heading {heading}"
        );
    }
    // The rangefinders at the start, heading +x: the bottom wall 0.39 m to the right (-90
    // degrees), the left boundary 0.765 m behind (180 degrees).
    world.reset(start, &RngKey::default());
    world.step(&mut still);
    let r = world.readings();
    assert!((r[0] - 0.39).abs() < 1e-9, "{r:?}");
    assert!((r[5] - 0.765).abs() < 1e-9, "{r:?}");
    assert!(r[..6].iter().all(|&d| d > 0.0 && d <= 2.5), "{r:?}");
}
