//! The IR sensors that lead a robot's sensor list, read in one pass when each updates every
//! step and has a sight bit of its own: a robot with eight of them (the e-puck) then pays the
//! per-sensor dispatch once, casts only for the sensors with an edge in sight, and adds the
//! noise in one tight loop.

use super::ir::{IrNoiseKind, IrSensor};
use super::kind::Surroundings;
use crate::noise_streams::NoiseDraws;

/// The leading IR sensors, the i-th with sight bit 1 << i. Reads exactly what reading them one
/// by one through [`super::Sensor`] reads, with the same noise draws in the same order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct IrBank {
    sensors: Vec<IrSensor>,
    /// Each sensor's noise standard deviation (0: none), copied out of the configurations so
    /// that the noise loop reads them side by side (through `IrSensor::add_noise` the noisy
    /// e-puck costs 58 Ir more per step).
    sigmas: Vec<f64>,
    /// Every sensor has additive noise of a positive sigma: the noise loop needs no tests.
    all_additive: bool,
    /// The bits of all of them.
    bits: u64,
}

impl IrBank {
    /// The bank of `sensors` (in the robot's order), if there are at least two; the caller
    /// vouches that each updates every step and that the i-th has sight bit 1 << i.
    pub(crate) fn new(sensors: Vec<IrSensor>) -> Option<Self> {
        if sensors.len() < 2 || sensors.len() > 63 {
            return None;
        }
        let sigmas: Vec<f64> = sensors.iter().map(|s| s.config().noise).collect();
        let all_additive = sensors
            .iter()
            .all(|s| s.config().noise_kind == IrNoiseKind::Additive && s.config().noise > 0.0);
        Some(Self {
            bits: (1 << sensors.len()) - 1,
            sensors,
            sigmas,
            all_additive,
        })
    }

    /// How many sensors (and brain inputs) it holds.
    pub(crate) fn len(&self) -> usize {
        self.sensors.len()
    }

    /// How many noise draws a reading of all of them takes (one per sensor with noise).
    pub(crate) fn draws(&self) -> usize {
        self.sigmas.iter().filter(|&&sigma| sigma > 0.0).count()
    }

    /// Writes every sensor's reading into `out` (one slot each), drawing the noise from `noise`,
    /// the IR sensors' stream.
    #[inline]
    pub(crate) fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        let out = &mut out[..self.sensors.len()];
        if at.robots.is_empty() {
            // Only the sensors with an edge in sight read anything but 0.
            out.fill(0.0);
            let mut seen = at.in_sight & self.bits;
            while seen != 0 {
                let i = seen.trailing_zeros() as usize;
                seen &= seen - 1;
                out[i] = self.sensors[i].reading_in_sight(at, 1 << i);
            }
        } else {
            for (i, (o, s)) in out.iter_mut().zip(&self.sensors).enumerate() {
                *o = s.clean_reading(at, 1 << i);
            }
        }

        if self.all_additive {
            let normals = noise.batch(out.len());
            for ((o, &sigma), &n) in out.iter_mut().zip(&self.sigmas).zip(normals) {
                *o = (*o + sigma * n).clamp(0.0, 1.0);
            }
        } else {
            for (o, s) in out.iter_mut().zip(&self.sensors) {
                if s.config().noise > 0.0 {
                    *o = s.add_noise(*o, noise.normal());
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::benchmark::Workload;
    use crate::brain::Brain;
    use crate::geometry::Pose;
    use crate::rng::RngKey;
    use crate::sensors::{IrNoiseKind, SensorTiming};
    use crate::world::World;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// A world reading its IR sensors in one pass reads what it reads one by one, bit for
        /// bit, with the same noise: the e-puck's eight sensors with random noise levels (some
        /// none), kinds and ranges, or additive noise on all, random start poses, and some sensors updating every other
        /// step (the bank then ends before the first of them).
        #[test]
        fn the_bank_reads_what_one_by_one_reads(
            noise in prop::collection::vec((0usize..3, 0.0f64..0.05, 0.05f64..0.3, 0usize..8), 8),
            start in (0.1f64..0.9, 0.1f64..0.9, -3.1f64..3.1),
            seed in 0u64..1000,
            enki in any::<bool>(),
        ) {
            let mut config = Workload::EpuckNoise.world_config();
            for (ir, &(kind, sigma, range, period)) in config.robot.ir_sensors.iter_mut().zip(&noise) {
                // Half the cases have additive noise on every sensor, as Enki's e-puck.
                ir.noise = if kind == 0 && !enki { 0.0 } else { sigma + 1e-3 };
                ir.noise_kind = if kind == 1 || enki { IrNoiseKind::Additive } else { IrNoiseKind::Multiplicative };
                ir.range = range;
                if period == 0 {
                    ir.timing = SensorTiming { period: Some(0.02), ..SensorTiming::default() };
                }
            }
            let key = RngKey::from_seed(seed);
            let banked = World::new(&config, &key);
            let leading = noise.iter().take_while(|n| n.3 != 0).count();
            prop_assert_eq!(banked.has_ir_bank(), leading >= 2);
            let mut worlds = [banked.clone(), banked.without_ir_bank()];
            let pose = Pose { x: start.0, y: start.1, heading: start.2 };
            for w in &mut worlds {
                w.reset(pose, &key);
            }
            let mut brains = [Workload::EpuckNoise.brain(), Workload::EpuckNoise.brain()];
            let mut seen = 0;
            for step in 0..1500 {
                for (w, b) in worlds.iter_mut().zip(&mut brains) {
                    w.step(b as &mut dyn Brain);
                }
                let [a, b] = &worlds;
                for (i, (x, y)) in a.readings().iter().zip(b.readings()).enumerate() {
                    prop_assert_eq!(x.to_bits(), y.to_bits(), "step {}, input {}: {} vs {}", step, i, x, y);
                }
                prop_assert_eq!(a.state().pose, b.state().pose);
                seen += a.readings().iter().filter(|&&r| r > 0.05).count();
            }
            // Only cases whose sensors saw walls count (short-ranged sensors may see none).
            prop_assume!(seen > 20, "{}", seen);
        }
    }
}
