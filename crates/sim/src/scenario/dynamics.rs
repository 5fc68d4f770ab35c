//! A short trial run at load time in open space, so that constants for which the motion is
//! not finite (an inertia of 1e-300, a torque noise of 1e300) are refused with the parameters
//! named, before any command relies on them (every fitness would be NaN).

use super::check::Problem;
use super::quote::number;
use crate::arena::Arena;
use crate::brains::ConstantBrain;
use crate::rng::RngKey;
use crate::world::{World, WorldConfig};

/// Steps of each probe (fewer if the scenario is shorter).
const PROBE_STEPS: u64 = 500;

/// The motor signals probed: full ahead, turning on the spot, full astern.
const PROBES: [[f64; 2]; 3] = [[1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]];

/// Runs the robot of `world` with each of [`PROBES`] for up to `steps` steps in an arena
/// without walls (its lights kept, for the light sensors) and refuses its constants if its
/// state, its sensor readings or its motor torques stop being finite.
pub fn check_dynamics(world: &WorldConfig, steps: u64) -> Result<(), Problem> {
    let open = WorldConfig {
        arena: Arena::new(Vec::new(), world.arena.lights().to_vec()),
        stop_on_collision: false,
        robot: crate::robot::RobotConfig {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
            ..world.robot.clone()
        },
        ..world.clone()
    };
    for signals in PROBES {
        let mut w = World::new(&open, &RngKey::default());
        let mut brain = ConstantBrain(signals);
        for step in 1..=steps.min(PROBE_STEPS) {
            w.step(&mut brain);
            let s = w.state();
            let finite = [s.pose.x, s.pose.y, s.pose.heading, s.v, s.phidot]
                .iter()
                .chain(&s.wheel_speeds)
                .chain(&w.torques())
                .chain(w.readings())
                .all(|v| v.is_finite());
            if !finite {
                return Err(diverged(world, signals, step));
            }
        }
    }
    Ok(())
}

fn diverged(world: &WorldConfig, signals: [f64; 2], step: u64) -> Problem {
    let b = &world.robot.body;
    let m = &world.robot.motors;
    let constants = [
        ("body.mass", b.mass),
        ("body.inertia", b.inertia),
        ("body.radius", b.radius),
        ("body.wheel_radius", b.wheel_radius),
        ("body.wheel_mass", b.wheel_mass),
        ("body.wheel_inertia", b.wheel_inertia),
        ("motors.torque_constant", m.torque_constant),
        ("motors.resistance", m.resistance),
        ("motors.max_wheel_torque", m.max_wheel_torque),
        ("motors.torque_noise", m.torque_noise),
    ]
    .map(|(k, v)| format!("{k} = {}", number(v)));
    Problem {
        key: "robot.body".into(),
        message: format!(
            "the motion is not finite: with motor signals [{}, {}] in open space the robot's state, \
             readings or torques are NaN or infinite after {step} step(s) of dt = {} s; the robot's \
             constants ({}) or the sensors' make the simulation unstable: give constants of a real \
             robot (a larger inertia or mass, a smaller torque or noise, or a shorter dt)",
            signals[0],
            signals[1],
            number(world.dt),
            constants.join(", ")
        ),
        fallback: Some("dt".into()),
    }
}
