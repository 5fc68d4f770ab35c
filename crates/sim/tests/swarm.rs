//! Teams of robots: a team of one is a lone robot, bodies see each other at the analytic IR
//! reading and touch at the analytic step, and the order of the robots changes nothing.

use ares_sim::arena::Arena;
use ares_sim::benchmark::Workload;
use ares_sim::brains::{ConstantBrain, LinearBrain, RandomWalkBrain, RandomWalkConfig};
use ares_sim::sensors::IrSensorConfig;
use ares_sim::{Brain, Pose, RngKey, Swarm, World, WorldConfig};

fn pose(x: f64, y: f64, heading: f64) -> Pose {
    Pose { x, y, heading }
}

/// Everything a step changes, as bits, for exact comparisons.
fn snapshot(w: &World) -> Vec<u64> {
    let s = w.state();
    let mut bits = vec![
        s.pose.x.to_bits(),
        s.pose.y.to_bits(),
        s.pose.heading.to_bits(),
        s.v.to_bits(),
        s.phidot.to_bits(),
        u64::from(w.collided()),
    ];
    bits.extend(w.readings().iter().map(|r| r.to_bits()));
    bits.extend(w.torques().iter().map(|t| t.to_bits()));
    bits
}

/// Makes a fresh brain of one kind.
type MakeBrain = Box<dyn Fn() -> Box<dyn Brain>>;

#[test]
fn a_team_of_one_steps_exactly_as_a_lone_robot() {
    // ARSim's robot with its random walk and noise, stopping at its first collision, and the
    // noisy e-puck, which stops at walls and drives on.
    let mut arsim = Workload::ArsimDefault.world_config();
    for s in &mut arsim.robot.ir_sensors {
        s.noise = 0.05;
    }
    arsim.robot.motors.torque_noise = 0.001;
    let cases: [(WorldConfig, MakeBrain); 2] = [
        (
            arsim,
            Box::new(|| Box::new(RandomWalkBrain::new(RandomWalkConfig::default()))),
        ),
        (
            Workload::EpuckNoise.world_config(),
            Box::new(|| Box::new(Workload::EpuckNoise.brain())),
        ),
    ];
    for (config, brain) in cases {
        for seed in 0..4 {
            let key = RngKey::from_seed(seed);
            let start = pose(config.robot.x, config.robot.y, 0.3 * seed as f64);
            let mut lone = World::new(&config, &key);
            lone.reset(start, &key);
            let mut lone_brain = brain();
            lone_brain.reset(&key);
            let mut team = Swarm::new(&config, &[start], &key);
            let mut team_brains = [brain()];
            team_brains[0].reset(&key);
            for step in 0..3000 {
                let a = lone.step(&mut lone_brain);
                let b = team.step(&mut team_brains);
                assert_eq!(
                    snapshot(&lone),
                    snapshot(&team.robots()[0]),
                    "seed {seed}, step {step}"
                );
                assert_eq!(a.terminated, b.terminated);
                assert_eq!(usize::from(a.collided), b.collided);
                if a.terminated {
                    break;
                }
            }
        }
    }
}

/// Two robots of radius 0.2 without walls, each with one IR sensor straight ahead.
fn facing_pair(rays: u32, stop_on_collision: bool) -> WorldConfig {
    let mut config = Workload::ArsimDefault.world_config();
    config.arena = Arena::new(Vec::new(), Vec::new());
    config.stop_on_collision = stop_on_collision;
    config.robot.ir_sensors = vec![IrSensorConfig {
        angle: 0.0,
        rays,
        ..IrSensorConfig::default()
    }];
    config
}

#[test]
fn robots_facing_each_other_read_the_analytic_ir_value() {
    let config = facing_pair(1, true);
    let r = config.robot.body.radius;
    let gap = 0.5; // between the two rims
    let starts = [
        pose(0.0, 0.0, 0.0),
        pose(2.0 * r + gap, 0.0, std::f64::consts::PI),
    ];
    let mut team = Swarm::new(&config, &starts, &RngKey::default());
    let mut still = [ConstantBrain([0.0, 0.0]), ConstantBrain([0.0, 0.0])];
    team.step(&mut still);
    // eq. 1.50 with kappa = 0: a / d^2 + b, the ray from one rim to the other.
    let expected = 0.03 / (gap * gap) + 0.1;
    for robot in team.robots() {
        let reading = robot.readings()[0];
        assert!(
            (reading - expected).abs() < 1e-12,
            "{reading} vs {expected}"
        );
    }
    // Three rays at 0 and +-0.25 rad: the side rays meet the other disc where the quadratic
    // gives, each weighted by cos(kappa) (eq. 1.50), the mean of the three (eq. 1.52).
    let config = facing_pair(3, true);
    let mut team = Swarm::new(&config, &starts, &RngKey::default());
    team.step(&mut still);
    let side = {
        let (k, centre) = (0.25f64, 2.0 * r + gap - r); // from the sensor on the rim
        let b = centre * k.cos();
        let c = centre * centre - r * r;
        let d = b - (b * b - c).sqrt();
        k.cos() * (0.03 / (d * d) + 0.1)
    };
    let expected3 = (expected + 2.0 * side) / 3.0;
    let reading = team.robots()[0].readings()[0];
    assert!(
        (reading - expected3).abs() < 1e-12,
        "{reading} vs {expected3}"
    );
    assert!(side < expected && side > 0.0);
    // Beyond the range (1 m), nothing.
    let far = [
        pose(0.0, 0.0, 0.0),
        pose(2.0 * r + 1.1, 0.0, std::f64::consts::PI),
    ];
    let mut team = Swarm::new(&config, &far, &RngKey::default());
    team.step(&mut still);
    assert_eq!(team.robots()[0].readings()[0], 0.0);
}

/// The first step after which two robots driving at each other, `gap` apart, would overlap:
/// from a lone robot's motion in open space (both move alike, mirrored).
fn analytic_contact_step(config: &WorldConfig, gap: f64, signal: f64) -> u64 {
    let mut lone = World::new(config, &RngKey::default());
    lone.reset(pose(0.0, 0.0, 0.0), &RngKey::default());
    let mut brain = ConstantBrain([signal, signal]);
    for step in 1..100_000 {
        lone.step(&mut brain);
        if 2.0 * lone.state().pose.x > gap {
            return step;
        }
    }
    panic!("never met");
}

#[test]
fn robots_driving_at_each_other_collide_at_the_analytic_step() {
    for stop in [true, false] {
        let mut config = facing_pair(1, stop);
        config.robot.ir_sensors.clear();
        let r = config.robot.body.radius;
        let gap = 0.3;
        let expected = analytic_contact_step(&config, gap, 0.5);
        let starts = [
            pose(0.0, 0.0, 0.0),
            pose(2.0 * r + gap, 0.0, std::f64::consts::PI),
        ];
        let mut team = Swarm::new(&config, &starts, &RngKey::default());
        let mut brains = [ConstantBrain([0.5, 0.5]), ConstantBrain([0.5, 0.5])];
        let mut met = None;
        for step in 1..=expected + 5 {
            let outcome = team.step(&mut brains);
            if outcome.robot_contacts > 0 {
                met = Some((step, outcome));
                break;
            }
        }
        let (step, outcome) = met.expect("the robots met");
        assert_eq!(step, expected, "stop_on_collision {stop}");
        assert_eq!(outcome.collided, 2);
        assert!(team.robots().iter().all(World::collided));
        if stop {
            assert!(outcome.terminated && team.halted(0) && team.halted(1));
        } else {
            // Both went back to where they stood before the step, at rest, apart.
            assert!(!outcome.terminated);
            let [a, b] = [&team.robots()[0], &team.robots()[1]].map(|w| w.state().pose);
            assert!(b.x - a.x >= 2.0 * r, "{a:?} {b:?}");
            assert!(team.robots().iter().all(|w| w.state().v == 0.0));
        }
    }
}

fn crowd(n: usize, seed: u64) -> Vec<Pose> {
    // Free poses a body apart, so that the robots start clear of each other.
    let config = Workload::Epuck.world_config();
    let r = config.robot.body.radius;
    let mut poses: Vec<Pose> = Vec::new();
    for p in Workload::Epuck.start_poses(20 * n, seed) {
        let clear = poses.iter().all(|q| (q.x - p.x).hypot(q.y - p.y) > 3.0 * r);
        if clear && poses.len() < n {
            poses.push(p);
        }
    }
    assert_eq!(poses.len(), n);
    poses
}

/// A brain that ignores its 8 IR inputs and drives in circles, so that the robots meet.
fn circling() -> LinearBrain {
    LinearBrain::new([0.6, 0.35], &[vec![0.0; 8], vec![0.0; 8]], 8)
}

fn run_team(
    config: &WorldConfig,
    starts: &[Pose],
    brain: fn() -> LinearBrain,
    steps: usize,
) -> (Vec<Vec<u64>>, usize) {
    let mut team = Swarm::new(config, starts, &RngKey::default());
    let mut brains: Vec<LinearBrain> = starts.iter().map(|_| brain()).collect();
    let mut contacts = 0;
    let r = config.robot.body.radius;
    for _ in 0..steps {
        contacts += team.step(&mut brains).robot_contacts;
        if !config.stop_on_collision {
            let bodies: Vec<_> = team.robots().iter().map(World::body_disc).collect();
            for (i, a) in bodies.iter().enumerate() {
                for b in &bodies[i + 1..] {
                    let d = (a.centre - b.centre).norm_sq().sqrt();
                    assert!(d >= 2.0 * r, "bodies overlap after a step: {d}");
                }
            }
        }
    }
    (team.robots().iter().map(snapshot).collect(), contacts)
}

#[test]
fn the_order_of_the_robots_changes_nothing_and_bodies_never_stay_overlapped() {
    // No noise: the streams differ per robot index, so only then may the order not matter.
    let mut config = Workload::Epuck.world_config();
    let avoiding: fn() -> LinearBrain = || Workload::Epuck.brain();
    for (brain, stop, meet) in [
        (avoiding, false, false),
        (circling, false, true),
        (circling, true, true),
    ] {
        config.stop_on_collision = stop;
        for seed in 0..3 {
            let starts = crowd(20, seed);
            let (forward, contacts) = run_team(&config, &starts, brain, 2000);
            let reversed: Vec<Pose> = starts.iter().rev().copied().collect();
            let (mut backward, _) = run_team(&config, &reversed, brain, 2000);
            backward.reverse();
            assert_eq!(forward, backward, "seed {seed}");
            if meet {
                assert!(contacts > 0, "seed {seed}: the circling robots never met");
            }
        }
    }
}
