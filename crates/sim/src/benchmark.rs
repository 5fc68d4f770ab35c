//! The two fixed benchmark workloads, shared by `ares bench` and the criterion benches.
//!
//! Each is a loop of fixed-length evaluations from varied start poses, the world reset in
//! between, as evolution does.

use crate::arena::ArenaPreset;
use crate::body::Body;
use crate::brains::LinearBrain;
use crate::geometry::{Pose, Vec2};
use crate::motor::DcMotor;
use crate::profile::PhysicsProfile;
use crate::rng::{Purpose, RngKey};
use crate::robot::RobotConfig;
use crate::run::run;
use crate::sensors::IrSensorConfig;
use crate::world::{World, WorldConfig};
use rand::RngExt;

/// A benchmark workload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Workload {
    /// ARSim's default arena and robot (2 IR sensors of 3 rays) with a linear Braitenberg brain.
    ArsimDefault,
    /// An e-puck-like robot (radius 0.037 m, 8 IR sensors of 3 rays, range 0.12 m) in a walled
    /// 1 m x 1 m arena with two boxes, with a linear obstacle-avoiding brain.
    Epuck,
}

impl Workload {
    /// Every workload.
    pub const ALL: [Workload; 2] = [Workload::ArsimDefault, Workload::Epuck];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Workload::ArsimDefault => "arsim-default",
            Workload::Epuck => "epuck",
        }
    }

    /// The workload called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|w| w.name() == name)
    }

    /// The world of the workload.
    pub fn world_config(self) -> WorldConfig {
        match self {
            Workload::ArsimDefault => WorldConfig {
                dt: 0.01,
                physics: PhysicsProfile::Arsim119,
                stop_on_collision: true,
                arena: crate::arena::Arena::preset(ArenaPreset::ArsimDefault),
                robot: RobotConfig::default(),
            },
            Workload::Epuck => WorldConfig {
                dt: 0.01,
                physics: PhysicsProfile::Textbook,
                stop_on_collision: true,
                arena: crate::arena::Arena::preset(ArenaPreset::Epuck),
                robot: epuck_robot(),
            },
        }
    }

    /// The workload's brain.
    pub fn brain(self) -> LinearBrain {
        match self {
            // ir1 looks left, ir2 right: each slows both motors, the opposite one more, so the
            // robot slows down and turns away.
            Workload::ArsimDefault => {
                LinearBrain::new([0.3, 0.3], &[vec![-1.0, -1.5], vec![-1.5, -1.0]], 2)
            }
            Workload::Epuck => {
                // Sensors at +0.314, -0.314, +0.785, -0.785, +1.571, -1.571, +2.478, -2.478 rad:
                // obstacles on the left (positive angles) slow the right motor, and vice versa.
                let left = vec![2.0, -4.0, 1.5, -3.0, 0.5, -1.0, 0.0, 0.0];
                let right = vec![-4.0, 2.0, -3.0, 1.5, -1.0, 0.5, 0.0, 0.0];
                LinearBrain::new([0.6, 0.6], &[left, right], 8)
            }
        }
    }

    /// `n` start poses in free space, at least a body radius plus 2 cm from every edge,
    /// drawn from a stream of `seed`.
    pub fn start_poses(self, n: usize, seed: u64) -> Vec<Pose> {
        let config = self.world_config();
        let arena = &config.arena;
        let radius = config.robot.body.radius;
        let (lo, hi) = arena.bounds().unwrap_or_default();
        let mut rng = RngKey::from_seed(seed).stream(Purpose::StartPose);
        let mut poses = Vec::with_capacity(n);
        while poses.len() < n {
            let p = Vec2::new(
                lo.x + (hi.x - lo.x) * rng.random::<f64>(),
                lo.y + (hi.y - lo.y) * rng.random::<f64>(),
            );
            let heading = std::f64::consts::PI * (2.0 * rng.random::<f64>() - 1.0);
            if arena.clearance(p) > radius + 0.02 && arena.polygon_containing(p).is_none() {
                poses.push(Pose {
                    x: p.x,
                    y: p.y,
                    heading,
                });
            }
        }
        poses
    }
}

/// The e-puck-like robot of the `epuck` workload.
pub fn epuck_robot() -> RobotConfig {
    let angles = [0.314, -0.314, 0.785, -0.785, 1.571, -1.571, 2.478, -2.478];
    RobotConfig {
        x: 0.5,
        y: 0.5,
        heading: 0.0,
        body: Body {
            mass: 0.16,
            inertia: 0.5 * 0.16 * 0.037 * 0.037,
            radius: 0.037,
            wheel_radius: 0.0205,
            wheel_mass: 0.0,
            wheel_inertia: 0.0,
            alpha: 2.0,
            beta: 0.002,
        },
        motors: DcMotor {
            max_voltage: 6.0,
            max_wheel_torque: 0.05,
            ..DcMotor::default()
        },
        ir_sensors: angles
            .iter()
            .map(|&angle| IrSensorConfig {
                angle,
                rays: 3,
                opening: 0.524,
                range: 0.12,
                a: 0.0002,
                b: 0.0,
                ..IrSensorConfig::default()
            })
            .collect(),
        ..RobotConfig::default()
    }
}

/// The totals of a benchmark loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopTotals {
    /// Robot-steps simulated.
    pub steps: u64,
    /// Evaluations that ended in a collision.
    pub collisions: u64,
    /// Distance travelled, summed over evaluations (m).
    pub distance: f64,
}

/// Runs one evaluation of `steps` steps from each start pose, resetting the world in between.
pub fn evaluate_all(
    world: &mut World,
    brain: &mut LinearBrain,
    poses: &[Pose],
    steps: u64,
) -> LoopTotals {
    let mut totals = LoopTotals::default();
    for (i, &pose) in poses.iter().enumerate() {
        world.reset(
            pose,
            &RngKey {
                trial: i as u64,
                ..RngKey::default()
            },
        );
        let summary = run(world, brain, steps, None);
        totals.steps += summary.steps;
        totals.collisions += u64::from(summary.collided);
        totals.distance += summary.distance;
    }
    totals
}
