//! Validation of a scenario: every number in range, every part consistent with the others.

use super::polygon::{check_coordinate, check_polygons};
use super::values::{Check, count, finite, non_negative, positive, problem, within};
use super::{MAX_STEPS, Scenario, ScenarioConfig};
use crate::brains::BrainConfig;
use crate::geometry::Vec2;
use crate::sensors::schedule::whole_steps;
use crate::sensors::{SensorTiming, UpdateSchedule};
use crate::timing::{TimedEvent, busiest_step};
use crate::world::WorldConfig;

/// The first thing wrong with a scenario: the key path and what is allowed there.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Key path, e.g. `robot.ir_sensors[1].rays`.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
    /// A key to point at instead when `key` is not written in the file.
    pub fallback: Option<String>,
}

impl Problem {
    /// A problem at `key` with no fallback key.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
            fallback: None,
        }
    }
}

/// ``key `task.light`: light 1 does not exist ...``: how a problem reads without its file.
impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "key `{}`: {}", self.key, self.message)
    }
}

/// Two finite numbers, one per motor (left, right).
fn pair(key: &str, values: &[f64]) -> Check {
    if values.len() != 2 {
        return Err(problem(
            key,
            format!(
                "an array of length {} is not allowed: give exactly 2 numbers, [left, right]",
                values.len()
            ),
        ));
    }
    values.iter().try_for_each(|&v| finite(key, v))
}

/// Checks a sensor's timing against dt and returns its schedule.
fn timing(key: &str, t: &SensorTiming, dt: f64) -> Result<UpdateSchedule, Problem> {
    let period_steps = match t.period {
        None => 1,
        Some(p) => {
            positive(&format!("{key}.timing.period"), p)?;
            whole_steps(p, dt).filter(|&n| n >= 1).ok_or_else(|| {
                problem(
                    format!("{key}.timing.period"),
                    format!(
                        "{p} s is not allowed: the period must be a whole multiple of dt = {dt} s"
                    ),
                )
            })?
        }
    };
    non_negative(&format!("{key}.timing.phase"), t.phase)?;
    let phase_steps = whole_steps(t.phase, dt)
        .filter(|&n| n < period_steps)
        .ok_or_else(|| {
            problem(
                format!("{key}.timing.phase"),
                format!(
                    "{} s is not allowed: the phase must be a whole multiple of dt = {dt} s below the period",
                    t.phase
                ),
            )
        })?;
    non_negative(&format!("{key}.timing.read_time"), t.read_time)?;
    Ok(UpdateSchedule {
        period_steps,
        phase_steps,
    })
}

impl ScenarioConfig {
    /// Validates every value and the consistency of the parts; returns the first problem found.
    pub fn check(&self) -> Result<Scenario, Problem> {
        let mut world = self.check_world()?;
        self.check_brain()?;
        match &self.team {
            None => self.check_start(&world)?,
            Some(team) => {
                team.check(&world)?;
                // The world a caller builds alone is robot 0's.
                let [x, y, heading] = team.poses[0];
                (world.robot.x, world.robot.y, world.robot.heading) = (x, y, heading);
            }
        }
        Ok(Scenario {
            config: self.resolved(),
            world,
        })
    }

    /// Validates what the world is built from (steps, dt, arena, robot, timing), but neither the
    /// brain nor the start pose: an experiment draws its own start poses and brains.
    pub fn check_world(&self) -> Result<WorldConfig, Problem> {
        count("steps", self.steps, 1, MAX_STEPS)?;
        within(
            "dt",
            self.dt,
            f64::MIN_POSITIVE,
            1.0,
            "finite numbers > 0 and <= 1 (s)",
        )?;
        self.check_arena()?;
        let events = self.check_robot()?;
        self.check_timing(events)?;
        let world = WorldConfig {
            dt: self.dt,
            physics: self.physics,
            stop_on_collision: self.stop_on_collision,
            arena: self.arena.build(),
            robot: self.robot.clone(),
        };
        super::dynamics::check_dynamics(&world, self.steps)?;
        Ok(world)
    }

    /// This configuration with every implicit default written out: the arena preset and each
    /// sensor's update period.
    pub fn resolved(&self) -> ScenarioConfig {
        let mut c = self.clone();
        if c.arena.preset.is_none() && c.arena.polygons.is_empty() {
            c.arena.preset = Some(crate::arena::ArenaPreset::ArsimDefault);
        }
        let dt = Some(c.dt);
        let r = &mut c.robot;
        // Every check passed or not, each table's timing gets its period.
        let _ = r.declared_sensors(|d| {
            d.timing.period = d.timing.period.or(dt);
            Ok(())
        });
        c
    }

    fn check_arena(&self) -> Check {
        check_polygons(&self.arena.polygons)?;
        for (i, l) in self.arena.lights.iter().enumerate() {
            check_coordinate(&format!("arena.lights[{i}].x"), l.x)?;
            check_coordinate(&format!("arena.lights[{i}].y"), l.y)?;
            non_negative(&format!("arena.lights[{i}].intensity"), l.intensity)?;
        }
        Ok(())
    }

    /// Checks the robot and returns its timed events (sensor reads).
    pub(crate) fn check_robot(&self) -> Result<Vec<TimedEvent>, Problem> {
        let r = &self.robot;
        let dt = self.dt;
        check_coordinate("robot.x", r.x)?;
        check_coordinate("robot.y", r.y)?;
        finite("robot.heading", r.heading)?;
        let b = &r.body;
        positive("robot.body.mass", b.mass)?;
        positive("robot.body.inertia", b.inertia)?;
        positive("robot.body.radius", b.radius)?;
        positive("robot.body.wheel_radius", b.wheel_radius)?;
        non_negative("robot.body.wheel_mass", b.wheel_mass)?;
        non_negative("robot.body.wheel_inertia", b.wheel_inertia)?;
        non_negative("robot.body.alpha", b.alpha)?;
        non_negative("robot.body.beta", b.beta)?;
        let m = &r.motors;
        non_negative("robot.motors.max_voltage", m.max_voltage)?;
        non_negative("robot.motors.torque_constant", m.torque_constant)?;
        non_negative("robot.motors.emf_constant", m.emf_constant)?;
        positive("robot.motors.resistance", m.resistance)?;
        non_negative("robot.motors.coulomb_friction", m.coulomb_friction)?;
        non_negative("robot.motors.viscous_friction", m.viscous_friction)?;
        positive("robot.motors.gear_ratio", m.gear_ratio)?;
        within(
            "robot.motors.gear_efficiency",
            m.gear_efficiency,
            f64::MIN_POSITIVE,
            1.0,
            "numbers > 0 and <= 1",
        )?;
        positive("robot.motors.max_wheel_torque", m.max_wheel_torque)?;
        non_negative("robot.motors.torque_noise", m.torque_noise)?;

        let mut events = Vec::new();
        let mut event = |name: String, key: &str, t: &SensorTiming, schedule| {
            events.push(TimedEvent {
                name,
                key: format!("{key}.timing.read_time"),
                duration: t.read_time,
                schedule: Some(schedule),
            });
        };
        // Each kind checks its own values (beside its reading, in its own file); the timing
        // of every read is checked here, against dt and the step's budget.
        r.clone().declared_sensors(|d| {
            d.check?;
            let sched = timing(&d.key, d.timing, dt)?;
            event(d.event, &d.key, d.timing, sched);
            Ok(())
        })?;
        Ok(events)
    }

    pub(crate) fn check_timing(&self, mut events: Vec<TimedEvent>) -> Check {
        let t = &self.timing;
        non_negative("timing.brain", t.brain)?;
        non_negative("timing.motor_transfer", t.motor_transfer)?;
        for (name, key, duration) in [
            ("brain", "timing.brain", t.brain),
            ("motor transfer", "timing.motor_transfer", t.motor_transfer),
        ] {
            events.push(TimedEvent {
                name: name.into(),
                key: key.into(),
                duration,
                schedule: None,
            });
        }
        let busiest = busiest_step(&events);
        if busiest.total > self.dt * (1.0 + 1e-9) && !t.accept_unrealistic {
            let list: Vec<String> = busiest
                .events
                .iter()
                .map(|(name, _, d)| format!("{name} {d} s"))
                .collect();
            let first = busiest.events.first().map(|(_, key, _)| key.clone());
            return Err(Problem {
                fallback: first,
                ..problem(
                    "timing",
                    format!(
                        "unrealistic timing: the events of step {} take {:.6} s on the robot ({}), more than dt = {} s; \
                     spread the sensor updates (timing.period and timing.phase of each sensor), \
                     lengthen dt, or set timing.accept_unrealistic = true",
                        busiest.step,
                        busiest.total,
                        ares_rng::shown::cut_list(&list),
                        self.dt
                    ),
                )
            });
        }
        Ok(())
    }

    fn check_brain(&self) -> Check {
        let inputs = self.robot.input_names().len();
        match &self.brain {
            BrainConfig::Linear(c) => {
                pair("brain.bias", &c.bias)?;
                let shape: Vec<usize> = c.weights.iter().map(Vec::len).collect();
                let all_zero = c.weights.is_empty();
                if !all_zero && (c.weights.len() != 2 || shape.iter().any(|&n| n != inputs)) {
                    return Err(problem(
                        "brain.weights",
                        format!(
                            "rows of lengths {shape} do not match the sensors: give 2 rows (left, right motor) \
                             of {inputs} weights each, one per brain input ({names})",
                            shape = ares_rng::shown::cut_brackets(&shape),
                            names = ares_rng::shown::cut_list(&self.robot.input_names()),
                        ),
                    ));
                }
                for (m, row) in c.weights.iter().enumerate() {
                    for (i, &w) in row.iter().enumerate() {
                        finite(&format!("brain.weights[{m}][{i}]"), w)?;
                    }
                }
            }
            BrainConfig::RandomWalk(c) => {
                finite("brain.forward", c.forward)?;
                finite("brain.turn", c.turn)?;
                within(
                    "brain.turn_probability",
                    c.turn_probability,
                    0.0,
                    1.0,
                    "numbers from 0 to 1",
                )?;
                within(
                    "brain.stop_turn_probability",
                    c.stop_turn_probability,
                    0.0,
                    1.0,
                    "numbers from 0 to 1",
                )?;
            }
            BrainConfig::Constant(c) => {
                pair("brain.signals", &c.signals)?;
            }
        }
        Ok(())
    }

    /// Refuses a start pose that overlaps an edge or lies inside a polygon.
    pub fn check_start(&self, world: &WorldConfig) -> Check {
        let start = Vec2::new(self.robot.x, self.robot.y);
        let radius = self.robot.body.radius;
        let clearance = world.arena.clearance(start);
        // Where the start is not written, the arena that makes it a bad start is.
        let at_arena = |p: Problem| Problem {
            fallback: Some("arena".into()),
            ..p
        };
        if clearance < radius {
            return Err(at_arena(problem(
                "robot.x",
                format!(
                    "the robot starts overlapping an edge: its centre ({}, {}) is {clearance:.4} m from the nearest edge, \
                     less than its radius {radius} m; move it (robot.x, robot.y) to where it is clear of every wall",
                    self.robot.x, self.robot.y
                ),
            )));
        }
        if let Some(i) = world.arena.polygon_containing(start) {
            return Err(at_arena(problem(
                "robot.x",
                format!(
                    "the robot starts inside arena polygon {i} at ({}, {}); start it (robot.x, robot.y) in free space",
                    self.robot.x, self.robot.y
                ),
            )));
        }
        Ok(())
    }
}
