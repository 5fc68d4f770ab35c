//! A brain written by hand against the library API: a wall follower that keeps the right-hand
//! IR reading near a set point with a proportional controller, in ARSim's default arena.
//!
//! ```text
//! cargo run --release -p ares-sim --example hand_written_brain
//! ```

use ares_sim::sensors::IrSensorConfig;
use ares_sim::{Arena, ArenaPreset, Brain, MotionRecord, PhysicsProfile, RngKey, RobotConfig};
use ares_sim::{World, WorldConfig, run};

/// Follows a wall on its right: turns left when the right sensor reads more than the set point,
/// right when it reads less, and slows down when something is straight ahead.
struct WallFollower {
    set_point: f64,
    gain: f64,
}

impl Brain for WallFollower {
    fn step(&mut self, inputs: &[f64], _dt: f64) -> [f64; 2] {
        let (front, right) = (inputs[0], inputs[1]);
        let turn = (self.gain * (right - self.set_point)).clamp(-0.4, 0.4);
        let speed = 0.4 * (1.0 - front).max(0.0);
        [speed - turn - front, speed + turn + front]
    }
}

fn main() {
    let robot = RobotConfig {
        x: 0.0,
        y: -1.3,
        heading: 0.0,
        ir_sensors: vec![
            IrSensorConfig {
                angle: 0.0,
                ..IrSensorConfig::default()
            },
            IrSensorConfig {
                angle: -1.2,
                ..IrSensorConfig::default()
            },
        ],
        ..RobotConfig::default()
    };
    let config = WorldConfig::new(
        0.01,
        PhysicsProfile::Textbook,
        true,
        Arena::preset(ArenaPreset::ArsimDefault),
        robot,
    )
    .expect("a checked world");
    let mut world = World::new(&config, &RngKey::from_seed(1));
    let mut brain = WallFollower {
        set_point: 0.35,
        gain: 2.0,
    };
    let mut record = MotionRecord::new(&world, 3001);
    let summary = run(&mut world, &mut brain, 3000, Some(&mut record));
    let pose = world.state().pose;
    println!(
        "{} steps, {:.2} m travelled, collided: {}, final pose ({:.3}, {:.3}, {:.3})",
        summary.steps, summary.distance, summary.collided, pose.x, pose.y, pose.heading
    );
}
