//! What every kind of fitted sensor brings to the world: how many brain inputs it has and
//! their names, its noise source, how far it looks for edges, and its reading.

use super::schedule::SensorTiming;
use crate::arena::Arena;
use crate::geometry::{Disc, Edge, Vec2};
use crate::noise_source::{Noise, NoiseSource};
use crate::noise_streams::NoiseDraws;
use crate::robot::{Declared, RobotConfig};
use crate::scenario::values::Check;

/// Where the robot is when its sensors are read, and what they can see from there.
#[derive(Clone, Copy, Debug)]
pub struct Surroundings<'a> {
    /// The body's centre.
    pub centre: Vec2,
    /// Cosine of the heading.
    pub cos_h: f64,
    /// Sine of the heading.
    pub sin_h: f64,
    /// The heading (rad).
    pub heading: f64,
    /// The body's radius (m).
    pub body_radius: f64,
    /// Every edge within every sensor's reach of the centre (see [`SensorKind::reach`]), and
    /// maybe some beyond it: the survey keeps its list for a few steps (see
    /// [`crate::World`]'s step 7), so a reading must not change for an edge out of its reach.
    pub near: &'a [Edge],
    /// For each of the `near` edges, the bits of the sensors whose sight it meets (see
    /// [`crate::sight`]).
    pub near_sight: &'a [u64],
    /// The bits of every sensor that has an edge in sight.
    pub in_sight: u64,
    /// The bit of the sensor being read (0 if it has none: no marks for it, every edge within
    /// reach is shown to it).
    pub sight_bit: u64,
    /// The whole arena, for sensors that see beyond that reach (lights).
    pub arena: &'a Arena,
    /// The bodies of the other robots of the team whose rims come within the sensors' reach
    /// of the centre (see [`SensorKind::robot_reach`]), in robot order; empty for a lone robot.
    pub robots: &'a [Disc],
}

/// A kind of sensor the robot can carry, in its checked runtime form.
///
/// The world reads every fitted sensor through [`super::Sensor`], in the order the kinds are
/// registered there; each sensor's inputs take consecutive brain-input slots.
pub trait SensorKind: Sized {
    /// The noise source its noise is drawn from, if it has noise: declared beside the kind
    /// (its key, stream and how a level is written), and so known to `[noise]` tables,
    /// validation grids and the schema without a word elsewhere.
    const NOISE: Option<&'static Noise>;

    /// The [`NoiseSource`] of [`SensorKind::NOISE`] (not to be overridden).
    const SOURCE: Option<NoiseSource> = match Self::NOISE {
        Some(noise) => Some(NoiseSource::of(noise)),
        None => None,
    };

    /// Every sensor of this kind that `robot` carries, in declared order.
    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self>;

    /// When it updates.
    fn timing(&self) -> &SensorTiming;

    /// How many brain inputs it gives.
    fn inputs(&self) -> usize {
        1
    }

    /// Appends the names of its inputs; `nth` counts the sensors of this kind before it.
    fn input_names(&self, nth: usize, names: &mut Vec<String>);

    /// How far from the robot's centre an edge can change its reading (m); the world copies
    /// out the edges within the largest reach before reading. 0 if it ignores edges.
    fn reach(&self, _body_radius: f64) -> f64 {
        0.0
    }

    /// How far from the robot's centre another robot's rim can change its reading (m); by
    /// default the same as for edges. The world lists the robots within the largest.
    fn robot_reach(&self, body_radius: f64) -> f64 {
        self.reach(body_radius)
    }

    /// A disc in the body frame holding every point where an edge can change its reading, if
    /// it is small enough to be worth telling. The world's survey then marks which edges meet
    /// it ([`Surroundings::near_sight`], [`Surroundings::sight_bit`]). None (the default): no
    /// disc, and the sensor is shown every edge within reach.
    fn sight(&self) -> Option<Disc> {
        None
    }

    /// Builds whatever it needs from the arena once, before any step, so that no step
    /// allocates.
    fn prepare(&self, _arena: &Arena) {}

    /// Writes its [`SensorKind::inputs`] readings into `out`, drawing any noise from `noise`,
    /// the stream of its [`SensorKind::NOISE`] source (the draws' order is part of every
    /// recorded run: keep it when changing a sensor).
    fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]);
}

/// One sensor table of a scenario's `[robot]` (a kind's configuration), as the scenario's
/// checks, its timing against dt and its written-out timing see it: implemented beside the
/// kind, so that the robot's list of tables ([`RobotConfig`]'s `declared_sensors`) names no
/// kind.
pub(crate) trait Tables {
    /// The name of its read in timing reports, before ` read` (and the table's number in a
    /// list): e.g. `laser`, `ir`.
    const EVENT: &'static str;
    /// The outcome of its own value checks; `key` is its key path.
    fn check_table(&self, key: &str) -> Check;
    /// Its timing, checked against dt by the caller (and filled in by `resolved`).
    fn timing(&mut self) -> &mut SensorTiming;
}

/// A `[robot]` sensor field: a list of tables, or one optional table.
pub(crate) trait SensorField {
    /// Whether the field is left out of a written robot: an absent optional table is; a list
    /// is always written, empty or not (as robots have always been written).
    fn unfitted(&self) -> bool;

    /// Hands each of its tables to `f`, in declared order: its key path (`robot.<field>`, or
    /// `robot.<field>[i]` in a list), its read's name, its checks' outcome and its timing;
    /// stops at the first error `f` returns.
    fn tables(&mut self, field: &str, f: &mut dyn FnMut(Declared<'_>) -> Check) -> Check;
}

impl<T: Tables> SensorField for Vec<T> {
    fn unfitted(&self) -> bool {
        false
    }

    fn tables(&mut self, field: &str, f: &mut dyn FnMut(Declared<'_>) -> Check) -> Check {
        for (i, table) in self.iter_mut().enumerate() {
            let key = format!("robot.{field}[{i}]");
            let check = table.check_table(&key);
            let event = format!("{}{} read", T::EVENT, i + 1);
            f(Declared::new(key, event, check, table.timing()))?;
        }
        Ok(())
    }
}

impl<T: Tables> SensorField for Option<T> {
    fn unfitted(&self) -> bool {
        self.is_none()
    }

    fn tables(&mut self, field: &str, f: &mut dyn FnMut(Declared<'_>) -> Check) -> Check {
        let Some(table) = self else {
            return Ok(());
        };
        let key = format!("robot.{field}");
        let check = table.check_table(&key);
        f(Declared::new(
            key,
            format!("{} read", T::EVENT),
            check,
            table.timing(),
        ))
    }
}

/// [`SensorField::unfitted`], for serde's `skip_serializing_if`.
pub(crate) fn unfitted<F: SensorField>(field: &F) -> bool {
    field.unfitted()
}
