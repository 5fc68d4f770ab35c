//! The robot's sensors. Each has a scenario-file configuration (serde, with defaults) and, where
//! it needs precomputation, a checked runtime form.
//!
//! The world reads them all through one enum, [`Sensor`], whose registration list in
//! [`fitted`] fixes the order of the brain inputs (and of [`crate::RobotConfig::input_names`]).
//! The odometer stands apart: it integrates every step, and its estimate is the last three
//! inputs when it is a brain input. One shortcut sits beside the enum: a robot's leading IR
//! sensors, when each updates every step, are read in one pass (`ir_bank`), with the same
//! readings and draws (tested), so that the e-puck's eight pay the dispatch once.
//!
//! # Adding a sensor
//!
//! Write one file here with its configuration (serde, `deny_unknown_fields`, defaults) and its
//! runtime form, and implement [`SensorKind`] for the runtime form: which sensors of the kind a
//! robot carries, their timing, their inputs' count and names, their noise source, how far
//! they look for edges and for other robots (a sensor that sees only robots, like
//! [`range_bearing`], has an edge reach of 0 and a robot reach of its range), and their
//! reading; and `Tables` (in [`kind`]) for its configuration: the name of its read, its own
//! checks and its timing, which the scenario's checks and its written-out timing go through. Its
//! configuration checks its own values (`fn check(&self, key)`, with the helpers of
//! `scenario/values.rs`). Then add its `pub mod` line here and one line to the registration
//! list in [`fitted`] (`sensor_registry!`), where its inputs are to come among the others (a
//! new kind goes last, so that robots without it keep every input's slot and every recorded
//! trace): its [`Sensor`] variant with its runtime type, and its [`crate::RobotConfig`] field
//! with the field's type and, if not the type's, its default.
//!
//! A sensor with noise declares its source in the same file: a [`crate::Noise`] (its `[noise]`
//! key, a sentence with its unit, its random-stream number, the level it is validated at, and
//! how a level is written into a robot), given as its [`SensorKind::NOISE`]. Every list of
//! noise sources is made from those declarations: [`crate::NoiseSource::ALL`] and the world's
//! streams here, the experiment's `[noise]` table, the validator's grids, the schema's
//! `[noise]` keys. Its stream number is the next above every other's (never renumber one): the
//! build stops when two sources share one, or one takes a [`crate::Purpose`]'s. A sensor
//! without noise ([`goal_radar`]) declares none.

pub mod bumper;
pub mod compass;
pub mod fitted;
pub mod goal_radar;
pub mod ir;
mod ir_bank;
pub mod kind;
pub mod laser;
pub mod light;
pub mod odometer;
pub mod range_bearing;
pub mod ray;
pub mod schedule;

pub use bumper::BumperConfig;
pub use compass::CompassConfig;
pub use fitted::Sensor;
pub use goal_radar::GoalRadarConfig;
pub use ir::{IrNoiseKind, IrSensor, IrSensorConfig};
pub(crate) use ir_bank::IrBank;
pub use kind::{SensorKind, Surroundings};
pub use laser::{Laser, LaserConfig, RayAngles};
pub use light::{LightSensor, LightSensorConfig};
pub use odometer::{Odometer, OdometerConfig};
pub use range_bearing::{RangeAndBearing, RangeAndBearingConfig};
pub use schedule::{SensorTiming, UpdateSchedule};
