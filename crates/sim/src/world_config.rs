//! Building a [`WorldConfig`] outside a scenario file, through the same checks: the struct is
//! `#[non_exhaustive]`, so a caller outside this crate gets one from a checked scenario
//! ([`crate::ScenarioConfig::check_world`]) or from [`WorldConfig::new`], never by hand; and the
//! robot-model figures every experiment needs, such as the top speed.

use crate::arena::Arena;
use crate::brains::ConstantBrain;
use crate::profile::PhysicsProfile;
use crate::rng::RngKey;
use crate::robot::RobotConfig;
use crate::scenario::check::Problem;
use crate::scenario::values::within;
use crate::scenario::{ScenarioConfig, dynamics::check_dynamics};
use crate::world::{World, WorldConfig};

impl WorldConfig {
    /// The world of `robot` in `arena` with time step `dt`, checked as a scenario's is (the
    /// time step, the robot's constants and sensors, their timing against `dt`, and a short
    /// probe that its motion stays finite). The arena is taken as built.
    pub fn new(
        dt: f64,
        physics: PhysicsProfile,
        stop_on_collision: bool,
        arena: Arena,
        robot: RobotConfig,
    ) -> Result<Self, Problem> {
        within(
            "dt",
            dt,
            f64::MIN_POSITIVE,
            1.0,
            "finite numbers > 0 and <= 1 (s)",
        )?;
        let scenario = ScenarioConfig {
            dt,
            physics,
            stop_on_collision,
            robot,
            ..ScenarioConfig::default()
        };
        let events = scenario.check_robot()?;
        scenario.check_timing(events)?;
        let world = WorldConfig {
            dt,
            physics,
            stop_on_collision,
            arena,
            robot: scenario.robot,
        };
        check_dynamics(&world, 500)?;
        Ok(world)
    }

    /// The robot's top speed: its terminal speed V with both motor signals at 1, in open space
    /// (m/s), after 20 s of simulated time.
    ///
    /// Measured without motor noise, so that experiments that differ only in their noise share
    /// one yardstick of speed. 1 if the speed is not a finite positive number.
    pub fn top_speed(&self) -> f64 {
        let mut motors = self.robot.motors;
        motors.torque_noise = 0.0;
        let open = WorldConfig {
            arena: Arena::new(Vec::new(), Vec::new()),
            robot: RobotConfig {
                ir_sensors: Vec::new(),
                light_sensors: Vec::new(),
                laser: None,
                bumpers: Vec::new(),
                motors,
                ..self.robot.clone()
            },
            ..self.clone()
        };
        let mut w = World::new(&open, &RngKey::default());
        let mut full = ConstantBrain([1.0, 1.0]);
        let steps = (20.0 / open.dt).ceil().min(1e6) as u64;
        for _ in 0..steps {
            w.step(&mut full);
        }
        let v = w.state().v;
        if v.is_finite() && v > 0.0 { v } else { 1.0 }
    }
}
