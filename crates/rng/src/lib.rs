//! # ares-rng: seeded, named random streams
//!
//! Every random draw in ares comes from a [`ChaCha8Rng`] whose key and stream are a pure
//! function of (master seed, generation, individual, trial) and a [`Purpose`]. A world draws each
//! noise source from its own stream, so adding noise to one sensor never changes the draws of
//! another, and results never depend on threads or scheduling.
//!
//! ```
//! use ares_rng::{Purpose, RngKey};
//! use rand::RngExt;
//!
//! let key = RngKey { seed: 7, generation: 3, individual: 11, trial: 0, robot: 0 };
//! let a: f64 = key.stream(Purpose::Breeding).random();
//! let b: f64 = key.stream(Purpose::Breeding).random();
//! assert_eq!(a, b);
//! ```
//!
//! It also holds the one atomic file writer of ares ([`atomic`]) and the opening of the files
//! written in place ([`in_place`]), the one reader of input files ([`input`]), and the escaping and cutting of values in error messages
//! ([`shown`]), here because it is the crate below both the simulator and
//! the optimisers.

pub mod atomic;
pub mod in_place;
pub mod input;
pub mod shown;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// What a random stream is used for; each purpose has its own ChaCha stream number.
///
/// The noise of a robot's sensors and motors is not listed here: each noise source declares
/// its own stream number beside the sensor it perturbs (ares-sim's `Noise::stream`), drawn
/// with [`RngKey::numbered`]. The numbers those sources hold, and that no purpose here may
/// take, are 1 (IR), 2 (odometer), 3 (compass), 4 (motor torque), 5 (light), 6 (laser) and
/// 15 (range and bearing); ares-sim tests that no two streams share a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u64)]
#[non_exhaustive]
pub enum Purpose {
    /// A stochastic brain (the random walk).
    Brain = 7,
    /// Start poses and other per-trial set-up.
    StartPose = 8,
    /// Genetic operators (selection, crossover, mutation).
    Breeding = 9,
    /// Initial population.
    Initialisation = 10,
    /// Samples of a search distribution (CMA-ES, OpenAI-ES).
    Sampling = 11,
    /// A restart of a search (IPOP-CMA-ES's new start point).
    Restart = 12,
    /// Validation trials (fresh start poses and noise draws that evolution never uses).
    Validation = 13,
    /// Per-trial perturbations of a robot's constants (a reality that differs from the model).
    Perturbation = 14,
    /// Resampling for bootstrap intervals of statistics (`ares compare`, `validate --matrix`).
    Bootstrap = 16,
}

impl Purpose {
    /// Every purpose, in number order.
    pub const ALL: [Purpose; 9] = [
        Purpose::Brain,
        Purpose::StartPose,
        Purpose::Breeding,
        Purpose::Initialisation,
        Purpose::Sampling,
        Purpose::Restart,
        Purpose::Validation,
        Purpose::Perturbation,
        Purpose::Bootstrap,
    ];

    /// Its ChaCha stream number (the low 32 bits of the stream).
    pub const fn number(self) -> u32 {
        self as u32
    }
}

/// The coordinates of one unit of work: a master seed and where in a run the work sits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RngKey {
    /// The run's master seed.
    pub seed: u64,
    /// Generation number (0 outside evolution).
    pub generation: u64,
    /// Individual index in the population (0 outside evolution).
    pub individual: u64,
    /// Trial index within an evaluation (0 for a single simulation).
    pub trial: u64,
    /// Which robot of a team the stream is for (0 for a lone robot, whose streams are
    /// therefore those of every run before teams existed). Written only when not 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub robot: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

impl RngKey {
    /// The key of a single simulation with this master seed.
    pub fn from_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }

    /// The key of individual `individual` of generation `generation` under master seed
    /// `seed` (trial and robot 0): an optimiser's draws for that individual.
    pub fn individual(seed: u64, generation: u64, individual: u64) -> Self {
        Self {
            seed,
            generation,
            individual,
            trial: 0,
            robot: 0,
        }
    }

    /// The same key for robot `robot` of a team.
    pub fn for_robot(&self, robot: u64) -> Self {
        Self { robot, ..*self }
    }

    /// The stream for `purpose`: [`RngKey::numbered`] with the purpose's number.
    pub fn stream(&self, purpose: Purpose) -> ChaCha8Rng {
        self.numbered(purpose.number())
    }

    /// The stream numbered `number`: the ChaCha key is the four coordinates (little endian),
    /// the stream number `number` in its low 32 bits and the robot in its high 32 (so robot 0
    /// draws what a lone robot always drew). Portable and stable across platforms. Each
    /// [`Purpose`] and each noise source has its own number.
    pub fn numbered(&self, number: u32) -> ChaCha8Rng {
        let mut key = [0u8; 32];
        for (chunk, word) in
            key.chunks_exact_mut(8)
                .zip([self.seed, self.generation, self.individual, self.trial])
        {
            chunk.copy_from_slice(&word.to_le_bytes());
        }
        let mut rng = ChaCha8Rng::from_seed(key);
        rng.set_stream(u64::from(number) | self.robot << 32);
        rng
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn streams_are_pure_functions_of_key_and_purpose() {
        let k = RngKey {
            seed: 7,
            generation: 3,
            individual: 11,
            trial: 2,
            robot: 0,
        };
        let a: u64 = k.numbered(1).random();
        let b: u64 = k.numbered(1).random();
        let c: u64 = k.numbered(2).random();
        let d: u64 = RngKey { trial: 3, ..k }.numbered(1).random();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
        let e: u64 = k.for_robot(1).numbered(1).random();
        assert_ne!(a, e);
        assert_eq!(a, k.for_robot(0).numbered(1).random::<u64>());
    }

    #[test]
    fn stream_values_are_stable() {
        // A golden value: if this changes, every recorded run changes too.
        let v: u64 = RngKey::from_seed(1).numbered(1).random();
        assert_eq!(v, GOLDEN);
    }

    #[test]
    fn a_purposes_stream_is_its_numbered_stream_and_no_two_share_one() {
        let k = RngKey::individual(3, 1, 4).for_robot(2);
        for p in Purpose::ALL {
            let a: u64 = k.stream(p).random();
            assert_eq!(a, k.numbered(p.number()).random::<u64>(), "{p:?}");
            assert_eq!(
                Purpose::ALL
                    .iter()
                    .filter(|q| q.number() == p.number())
                    .count(),
                1
            );
        }
        assert_eq!(Purpose::Breeding.number(), 9);
        assert_eq!(Purpose::Bootstrap.number(), 16);
    }

    const GOLDEN: u64 = 1_909_849_311_801_240_084;
}
