//! The robot's sensors. Each has a scenario-file configuration (serde, with defaults) and, where
//! it needs precomputation, a checked runtime form.

pub mod bumper;
pub mod compass;
pub mod ir;
pub mod laser;
pub mod light;
pub mod odometer;
pub mod ray;
pub mod schedule;

pub use bumper::BumperConfig;
pub use compass::CompassConfig;
pub use ir::{IrNoiseKind, IrSensor, IrSensorConfig};
pub use laser::{Laser, LaserConfig};
pub use light::{LightSensor, LightSensorConfig};
pub use odometer::{Odometer, OdometerConfig};
pub use schedule::{SensorTiming, UpdateSchedule};
