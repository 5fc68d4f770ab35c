//! The survey keeps its lists of edges (and the marks of which sensor may see which) for several
//! steps, until the robot has moved or turned as far as their skin. This checks the outcome
//! against the definition, on random arenas: at every step each IR reading equals the reference
//! reading, every ray cast against every edge of the arena, bit for bit, and the step reports a
//! collision exactly when some edge is nearer the centre than the radius.

use ares_sim::geometry::Vec2;
use ares_sim::sensors::{IrSensor, IrSensorConfig};
use ares_sim::{Arena, PhysicsProfile, RngKey, RobotConfig, World, WorldConfig};
use proptest::prelude::*;

/// The e-puck's eight sensors of 0.12 m (enough for marks) or ARSim's two of 1 m (each tests
/// the edges against its own sight disc).
fn sensors(epuck: bool) -> Vec<IrSensorConfig> {
    if epuck {
        [0.314, -0.314, 0.785, -0.785, 1.571, -1.571, 2.478, -2.478]
            .iter()
            .map(|&angle| IrSensorConfig {
                angle,
                opening: 0.524,
                range: 0.12,
                a: 0.0002,
                b: 0.0,
                ..IrSensorConfig::default()
            })
            .collect()
    } else {
        vec![
            IrSensorConfig {
                angle: 0.5,
                ..IrSensorConfig::default()
            },
            IrSensorConfig {
                angle: -0.5,
                range: 0.3,
                ..IrSensorConfig::default()
            },
        ]
    }
}

/// Runs the robot (`epuck` or ARSim's sensors) from the origin at `heading` with constant
/// `signals` among `boxes` inside a room, checking every step; returns how many readings were
/// above 0 and how many steps touched a wall.
fn check(
    boxes: &[((f64, f64), f64, f64)],
    epuck: bool,
    heading: f64,
    signals: (f64, f64),
) -> Result<(u32, u32), TestCaseError> {
    let polygons: Vec<Vec<Vec2>> = boxes
        .iter()
        .map(|&((x, y), w, h)| ares_sim::arena::rectangle(x, y, x + w, y + h))
        .chain([
            // A room around it all, so that the robot keeps meeting walls.
            ares_sim::arena::rectangle(-1.0, -1.0, 1.0, -0.95),
            ares_sim::arena::rectangle(-1.0, 0.95, 1.0, 1.0),
            ares_sim::arena::rectangle(-1.0, -1.0, -0.95, 1.0),
            ares_sim::arena::rectangle(0.95, -1.0, 1.0, 1.0),
        ])
        .collect();
    let radius = if epuck { 0.037 } else { 0.2 };
    let mut robot = RobotConfig {
        x: 0.0,
        y: 0.0,
        heading,
        ir_sensors: sensors(epuck),
        ..RobotConfig::default()
    };
    robot.body.radius = radius;
    let config = WorldConfig::new(
        0.01,
        PhysicsProfile::Textbook,
        false,
        Arena::new(polygons, Vec::new()),
        robot,
    )
    .expect("a checked world");
    let reference: Vec<IrSensor> = config
        .robot
        .ir_sensors
        .iter()
        .map(|&c| IrSensor::new(c, radius))
        .collect();
    let edges = config.arena.edges();
    let mut world = World::new(&config, &RngKey::from_seed(5));
    let mut brain = ares_sim::brains::ConstantBrain([signals.0, signals.1]);
    let (mut contacts, mut seen) = (0, 0);
    let touching = |p: Vec2| edges.iter().any(|e| e.distance_sq(p) < radius * radius);
    for step in 0..1500 {
        // The readings a step takes are those of the pose it starts from.
        let before = world.state().pose;
        let (sin_h, cos_h) = ares_sim::math::sin_cos(before.heading);
        let expected: Vec<f64> = reference
            .iter()
            .map(|s| s.read(Vec2::new(before.x, before.y), cos_h, sin_h, edges, &[]))
            .collect();
        let outcome = world.step(&mut brain);
        for (i, (&got, &want)) in world.readings().iter().zip(&expected).enumerate() {
            prop_assert_eq!(got.to_bits(), want.to_bits(), "step {}, sensor {}", step, i);
            seen += u32::from(want > 0.0);
        }
        // A step that reports no collision keeps the pose it reached, which touches nothing.
        if !outcome.collided {
            let pose = world.state().pose;
            let reached = Vec2::new(pose.x, pose.y);
            prop_assert!(!touching(reached), "step {}", step);
        } else {
            contacts += 1;
        }
    }
    // Where a collision ends the run, the pose that ends it touches an edge, and none before.
    let mut stopping = config.clone();
    stopping.stop_on_collision = true;
    let mut world = World::new(&stopping, &RngKey::from_seed(5));
    for step in 0..1500 {
        let outcome = world.step(&mut brain);
        let pose = world.state().pose;
        prop_assert_eq!(
            outcome.terminated,
            touching(Vec2::new(pose.x, pose.y)),
            "step {}",
            step
        );
        if outcome.terminated {
            break;
        }
    }
    Ok((seen, contacts))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn kept_lists_give_the_readings_and_collisions_of_every_edge(
        boxes in prop::collection::vec(
            ((-0.6..0.6f64, -0.6..0.6f64), 0.02..0.4f64, 0.02..0.4f64), 1..12),
        epuck in any::<bool>(),
        heading in -3.1..3.1f64,
        signals in (-1.0..1.0f64, -1.0..1.0f64),
    ) {
        check(&boxes, epuck, heading, signals)?;
    }
}

/// The cases do what they are for: a robot driving into the boxes sees them and meets them.
#[test]
fn the_robots_see_and_meet_walls() {
    let boxes = [((0.3, -0.2), 0.1, 0.4), ((-0.5, 0.4), 0.3, 0.05)];
    for epuck in [true, false] {
        let (seen, contacts) = check(&boxes, epuck, 0.1, (0.9, 0.8)).unwrap();
        assert!(
            seen > 100 && contacts > 0,
            "{seen} readings, {contacts} contacts"
        );
    }
}
