//! The sensors a robot carries, of every kind, behind one enum: the registration list below is
//! the single place that fixes the order of the brain inputs.

use super::SensorTiming;
use super::kind::{SensorField, SensorKind, Surroundings};
use crate::arena::Arena;
use crate::noise_source::{Noise, NoiseSource};
use crate::noise_streams::NoiseStreams;
use crate::robot::{Declared, RobotConfig};
use crate::scenario::values::Check;

/// Declares [`Sensor`] with one variant per registered kind, and its dispatch.
macro_rules! registered_sensors {
    ($($(#[$doc:meta])* $variant:ident($kind:ty) $field:ident: $table:ty $(= $default:expr)?,)*) => {
        /// One fitted sensor of any registered kind.
        // An explicit tag: the step's dispatch is then one byte load and a jump, where the
        // niche in a variant's fields would cost a dozen instructions per sensor per step.
        #[derive(Clone, Debug, PartialEq)]
        #[repr(u8)]
        pub enum Sensor {
            $($(#[$doc])* $variant($kind),)*
        }

        /// The noise source each registered kind declares, in registration order (None for a
        /// kind without noise): with the odometer's and the motors', the list that
        /// [`NoiseSource::ALL`] is made from.
        pub(crate) const SENSOR_NOISE: &[Option<&Noise>] = &[$(<$kind as SensorKind>::NOISE,)*];

        impl Sensor {
            /// Every sensor `robot` carries: the kinds in registration order, each kind's
            /// sensors in declared order.
            pub fn fitted(robot: &RobotConfig) -> Vec<Sensor> {
                let mut all = Vec::new();
                $(all.extend(<$kind as SensorKind>::fitted(robot).map(Sensor::$variant));)*
                all
            }

            /// Hands the tables of every registered kind on `robot` to `f`, kind by kind in
            /// registration order (see [`super::kind::Tables`]).
            pub(crate) fn tables(
                robot: &mut RobotConfig,
                f: &mut dyn FnMut(Declared<'_>) -> Check,
            ) -> Check {
                $(robot.$field.tables(stringify!($field), f)?;)*
                Ok(())
            }

            /// When it updates.
            pub fn timing(&self) -> &SensorTiming {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::timing(s),)*
                }
            }

            /// How many brain inputs it gives.
            pub fn inputs(&self) -> usize {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::inputs(s),)*
                }
            }

            /// Appends its inputs' names; `nth` counts the sensors of its kind before it.
            pub fn input_names(&self, nth: usize, names: &mut Vec<String>) {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::input_names(s, nth, names),)*
                }
            }

            /// The noise source its noise is drawn from, if any.
            pub fn noise_source(&self) -> Option<NoiseSource> {
                match self {
                    $(Sensor::$variant(_) => <$kind as SensorKind>::SOURCE,)*
                }
            }

            /// How far from the centre an edge can change its reading (m).
            pub fn reach(&self, body_radius: f64) -> f64 {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::reach(s, body_radius),)*
                }
            }

            /// How far from the centre another robot's rim can change its reading (m).
            pub fn robot_reach(&self, body_radius: f64) -> f64 {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::robot_reach(s, body_radius),)*
                }
            }

            /// Its sight disc in the body frame, if it declares one.
            pub fn sight(&self) -> Option<crate::geometry::Disc> {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::sight(s),)*
                }
            }

            /// Builds what it needs from `arena` ahead of the first step.
            pub fn prepare(&self, arena: &Arena) {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::prepare(s, arena),)*
                }
            }

            /// Writes its readings into `out`, with noise from its source's stream.
            ///
            /// Inlined into the world's sensor loop, each arm with its kind's `read`, so that
            /// the IR sensors (the step's hot path) cost no call. Kinds that run a loop of their
            /// own (the laser's rays, the lights) mark their `read` `#[inline(never)]`: the call
            /// is small next to that loop, and the sensor loop keeps its registers.
            #[inline]
            pub(crate) fn read(
                &self,
                at: &Surroundings<'_>,
                streams: &mut NoiseStreams,
                out: &mut [f64],
            ) {
                match self {
                    $(Sensor::$variant(s) => {
                        <$kind as SensorKind>::read(s, at, &mut streams.draws(<$kind as SensorKind>::SOURCE), out)
                    })*
                }
            }
        }
    };
}

/// The registration list, the one place that names every sensor kind: per kind its variant of
/// [`Sensor`] with its runtime type, then its field of [`RobotConfig`] (its `[robot]` table)
/// with the field's type and, if not the type's default, its default. The brain inputs come in
/// this order; a new kind goes last, so that robots without it keep every input's slot and
/// every recorded trace. `sensor_registry!(m)` hands the list to the macro `m`: the [`Sensor`]
/// enum here and [`RobotConfig`] (in `robot.rs`) are made from it.
macro_rules! sensor_registry {
    ($callback:ident) => {
        $callback! {
            /// IR proximity sensors. Default: ARSim's two, at +0.7854 and -0.7854 rad.
            Ir(crate::sensors::ir::IrSensor) ir_sensors: Vec<crate::sensors::ir::IrSensorConfig> = crate::sensors::ir::arsim_pair(),
            /// Light (homing) sensors, photocells. Default none.
            Light(crate::sensors::light::LightSensor) light_sensors: Vec<crate::sensors::light::LightSensorConfig>,
            /// A laser range finder, if fitted. Default none.
            Laser(crate::sensors::laser::Laser) laser: Option<crate::sensors::laser::LaserConfig>,
            /// A compass, if fitted. Default none.
            Compass(crate::sensors::compass::CompassConfig) compass: Option<crate::sensors::compass::CompassConfig>,
            /// Bumpers. Default none.
            Bumper(crate::sensors::bumper::BumperConfig) bumpers: Vec<crate::sensors::bumper::BumperConfig>,
            /// A range-and-bearing sensor (the other robots of a team, sector by sector), if fitted.
            /// Default none.
            RangeAndBearing(crate::sensors::range_bearing::RangeAndBearing) range_and_bearing: Option<crate::sensors::range_bearing::RangeAndBearingConfig>,
            /// A goal radar (four slices, one lit where the goal lies), if fitted. Default none.
            GoalRadar(crate::sensors::goal_radar::GoalRadarConfig) goal_radar: Option<crate::sensors::goal_radar::GoalRadarConfig>,
        }
    };
}
pub(crate) use sensor_registry;

sensor_registry!(registered_sensors);

/// The names of the inputs of `sensors`, in order: each kind's sensors numbered from 1.
pub fn input_names(sensors: &[Sensor]) -> Vec<String> {
    let mut names = Vec::new();
    let mut nth = 0;
    let mut previous = None;
    for s in sensors {
        let kind = std::mem::discriminant(s);
        nth = if previous == Some(kind) { nth + 1 } else { 0 };
        previous = Some(kind);
        s.input_names(nth, &mut names);
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::{
        BumperConfig, CompassConfig, GoalRadarConfig, LaserConfig, LightSensorConfig,
        RangeAndBearingConfig,
    };

    fn every_kind() -> RobotConfig {
        RobotConfig {
            light_sensors: vec![LightSensorConfig::default()],
            laser: Some(LaserConfig {
                rays: 3,
                ..LaserConfig::default()
            }),
            compass: Some(CompassConfig::default()),
            bumpers: vec![BumperConfig::default(); 2],
            range_and_bearing: Some(RangeAndBearingConfig {
                sectors: 2,
                ..RangeAndBearingConfig::default()
            }),
            goal_radar: Some(GoalRadarConfig::new([1.0, 0.0])),
            ..RobotConfig::default()
        }
    }

    #[test]
    fn inputs_come_in_registration_order_numbered_per_kind() {
        let robot = every_kind();
        let sensors = Sensor::fitted(&robot);
        let names = input_names(&sensors);
        assert_eq!(
            names,
            [
                "ir1", "ir2", "light1", "laser1", "laser2", "laser3", "compass", "bumper1",
                "bumper2", "rab1", "rab2", "radar1", "radar2", "radar3", "radar4"
            ]
        );
        assert_eq!(
            sensors.iter().map(Sensor::inputs).sum::<usize>(),
            names.len()
        );
        assert_eq!(robot.input_names()[..names.len()], names[..]);
    }

    #[test]
    fn each_noisy_kind_is_fitted_for_its_noise_source() {
        let robot = every_kind();
        let sources: Vec<_> = Sensor::fitted(&robot)
            .iter()
            .map(Sensor::noise_source)
            .collect();
        let [ir, compass, light, laser, rab] =
            ["ir", "compass", "light", "laser", "range_and_bearing"].map(NoiseSource::from_key);
        let expected = [ir, ir, light, laser, compass];
        assert_eq!(sources[..5], expected);
        assert_eq!(sources[5..], [None, None, rab, None]);
        for source in sources.into_iter().flatten() {
            assert!(source.fitted(&robot), "{source:?}");
        }
    }
}
