//! The `[robot]` table: start pose, body, motors and sensors. Omitted keys take ARSim's values.

use crate::body::Body;
use crate::motor::DcMotor;
use crate::scenario::values::Check;
use crate::sensors::fitted::{input_names, sensor_registry};
use crate::sensors::{OdometerConfig, Sensor, SensorTiming};
use serde::{Deserialize, Serialize};

/// A field's default: the registration list's, or its type's.
macro_rules! or_default {
    () => {
        Default::default()
    };
    ($default:expr) => {
        $default
    };
}

/// Declares [`RobotConfig`] with one field per registered sensor kind (the registration list
/// in [`crate::sensors::fitted`]), in its order.
macro_rules! robot_config {
    ($($(#[$doc:meta])* $variant:ident($kind:ty) $field:ident: $table:ty $(= $default:expr)?,)*) => {
        /// A robot as declared in a scenario file.
        ///
        /// The brain's inputs are, in this order: the IR sensors, the light sensors, the laser's
        /// rays, the compass, the bumpers, the range-and-bearing sectors, the goal radar's four
        /// slices (each in declared order; the order of [`crate::sensors::fitted`]'s
        /// registration list), then the odometer's x, y and heading if `odometer.brain_input`
        /// is set.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct RobotConfig {
            /// Start x (m). Default -0.2 (TestRunRobot's).
            pub x: f64,
            /// Start y (m). Default 0.
            pub y: f64,
            /// Start heading (rad, anticlockwise from +x). Default 0.
            pub heading: f64,
            /// Mass, size and damping.
            pub body: Body,
            /// Both DC motors and their gears.
            pub motors: DcMotor,
            $(
                $(#[$doc])*
                #[serde(skip_serializing_if = "crate::sensors::kind::unfitted")]
                pub $field: $table,
            )*
            /// The odometer (always fitted).
            pub odometer: OdometerConfig,
        }

        impl Default for RobotConfig {
            fn default() -> Self {
                Self {
                    x: -0.2,
                    y: 0.0,
                    heading: 0.0,
                    body: Body::default(),
                    motors: DcMotor::default(),
                    $($field: or_default!($($default)?),)*
                    odometer: OdometerConfig::default(),
                }
            }
        }

        /// The `[robot]` keys of the sensor tables, in registration order.
        pub const SENSOR_TABLES: &[&str] = &[$(stringify!($field),)*];
    };
}

sensor_registry!(robot_config);

impl RobotConfig {
    /// Names of the brain's inputs, in order: those of the fitted sensors (ir1.., light1..,
    /// laser1.., compass, bumper1.., rab1.., radar1..radar4, see [`crate::sensors::fitted`]), then odo_x, odo_y,
    /// odo_heading when the odometer is a brain input.
    pub fn input_names(&self) -> Vec<String> {
        let mut names = input_names(&Sensor::fitted(self));
        if self.odometer.brain_input {
            names.extend(["odo_x", "odo_y", "odo_heading"].map(String::from));
        }
        names
    }
}

/// One sensor's table as declared in `[robot]`, as [`RobotConfig::declared_sensors`] hands it
/// over.
pub(crate) struct Declared<'a> {
    /// Its key path, e.g. `robot.ir_sensors[1]`.
    pub key: String,
    /// The name of its read in timing reports, e.g. `ir2 read`.
    pub event: String,
    /// The outcome of its own value checks (beside its reading, in its own file).
    pub check: Check,
    /// Its timing, checked against dt by the caller (and filled in by `resolved`).
    pub timing: &'a mut SensorTiming,
}

impl<'a> Declared<'a> {
    /// The table at `key`, read as `event`, whose own checks gave `check`.
    pub fn new(key: String, event: String, check: Check, timing: &'a mut SensorTiming) -> Self {
        Self {
            key,
            event,
            check,
            timing,
        }
    }
}

impl RobotConfig {
    /// Hands every declared sensor's table to `f`, in the order of the brain inputs (each
    /// field's tables, by `SensorField::tables`), then the odometer's; stops at the first
    /// error `f` returns. The one list of the robot's sensor tables that the scenario's checks and
    /// its written-out defaults go through.
    pub(crate) fn declared_sensors(&mut self, mut f: impl FnMut(Declared<'_>) -> Check) -> Check {
        Sensor::tables(self, &mut f)?;
        let (key, s) = ("robot.odometer", &mut self.odometer);
        f(Declared::new(
            key.into(),
            "odometer read".into(),
            s.check(key),
            &mut s.timing,
        ))
    }
}
