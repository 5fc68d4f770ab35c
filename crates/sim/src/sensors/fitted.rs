//! The sensors a robot carries, of every kind, behind one enum: the registration list below is
//! the single place that fixes the order of the brain inputs.

use super::kind::{SensorKind, Surroundings};
use super::{BumperConfig, CompassConfig, IrSensor, Laser, LightSensor, SensorTiming};
use crate::arena::Arena;
use crate::noise_source::NoiseSource;
use crate::noise_streams::NoiseStreams;
use crate::robot::RobotConfig;

/// Declares [`Sensor`] with one variant per registered kind, and its dispatch.
macro_rules! registered_sensors {
    ($($(#[$doc:meta])* $variant:ident($kind:ty),)*) => {
        /// One fitted sensor of any registered kind.
        #[derive(Clone, Debug, PartialEq)]
        pub enum Sensor {
            $($(#[$doc])* $variant($kind),)*
        }

        impl Sensor {
            /// Every sensor `robot` carries: the kinds in registration order, each kind's
            /// sensors in declared order.
            pub fn fitted(robot: &RobotConfig) -> Vec<Sensor> {
                let mut all = Vec::new();
                $(all.extend(<$kind as SensorKind>::fitted(robot).map(Sensor::$variant));)*
                all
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
                    $(Sensor::$variant(_) => <$kind as SensorKind>::NOISE,)*
                }
            }

            /// How far from the centre an edge can change its reading (m).
            pub fn reach(&self, body_radius: f64) -> f64 {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::reach(s, body_radius),)*
                }
            }

            /// Builds what it needs from `arena` ahead of the first step.
            pub fn prepare(&self, arena: &Arena) {
                match self {
                    $(Sensor::$variant(s) => <$kind as SensorKind>::prepare(s, arena),)*
                }
            }

            /// Writes its readings into `out`, with noise from its source's stream.
            #[inline]
            pub(crate) fn read(
                &self,
                at: &Surroundings<'_>,
                streams: &mut NoiseStreams,
                out: &mut [f64],
            ) {
                match self {
                    $(Sensor::$variant(s) => {
                        <$kind as SensorKind>::read(s, at, &mut streams.draws(<$kind as SensorKind>::NOISE), out)
                    })*
                }
            }
        }
    };
}

// The registration list: the brain inputs come in this order.
registered_sensors! {
    /// An IR proximity sensor.
    Ir(IrSensor),
    /// A light sensor (photocell).
    Light(LightSensor),
    /// The laser range finder.
    Laser(Laser),
    /// The compass.
    Compass(CompassConfig),
    /// A bumper.
    Bumper(BumperConfig),
}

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
