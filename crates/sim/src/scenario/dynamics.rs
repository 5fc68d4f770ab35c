//! Whether the motion stays finite, checked at load time so that every command can rely on it
//! (every fitness would be NaN otherwise): the drag terms' Euler step must not grow, and a short
//! trial run in open space catches constants for which the motion is not finite (an inertia of
//! 1e-300, a torque noise of 1e300), with the parameters named.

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
/// state, its sensor readings or its motor torques stop being finite; then refuses a dt for which
/// the drag terms' Euler step grows.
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
    // After the probes, so that constants far off (an inertia of 1e-300) are named as such.
    check_drag_step(world)
}

/// Refuses a dt for which the explicit Euler step of the drag terms grows: V is multiplied by
/// 1 - alpha dt / mass each step (and phi-dot by 1 - beta dt / inertia), which grows without
/// bound once it falls below -1, however the torques are clamped. A probe of a few hundred
/// steps can miss that (a factor of -4 overflows only after 512), a long trial does not.
fn check_drag_step(world: &WorldConfig) -> Result<(), Problem> {
    let b = &world.robot.body;
    let limits = [
        ("robot.body.alpha / robot.body.mass", b.alpha, b.mass),
        ("robot.body.beta / robot.body.inertia", b.beta, b.inertia),
    ];
    for (rate, drag, mass) in limits {
        if drag * world.dt > 2.0 * mass {
            let most = limits
                .iter()
                .filter(|l| l.1 > 0.0)
                .map(|l| 2.0 * l.2 / l.1)
                .fold(f64::INFINITY, f64::min);
            return Err(Problem {
                key: "dt".into(),
                message: format!(
                    "dt = {} s is not allowed for this robot: with {rate} = {} per s the Euler \
                     step multiplies the motion by {} each step and it grows without bound; \
                     allowed are dt <= {} s for this body (2 mass / alpha, and 2 inertia / beta \
                     for the turn), or a body with less drag or more mass or inertia",
                    number(world.dt),
                    number(drag / mass),
                    number(1.0 - drag * world.dt / mass),
                    number(most)
                ),
                fallback: Some("robot.body".into()),
            });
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
