//! The random-stream keys of validation and replay trials.
//!
//! Evolution uses generations 0, 1, 2, ... and the selection set `u64::MAX`; validation and
//! fresh replays use generations no run reaches, so their start poses and noise draws are never
//! those evolution saw.

use ares_rng::RngKey;

/// The generation number of validation trials.
pub const VALIDATION_GENERATION: u64 = u64::MAX - 1;
/// The generation number of fresh replays (`ares replay --seed`).
pub const REPLAY_GENERATION: u64 = u64::MAX - 2;

/// The key of validation trial `trial` of a champion evolved with `seed`. It does not depend on
/// the noise level: trial i starts from the same pose and draws the same normal deviates at
/// every level (common random numbers), so levels differ by the noise's size only.
pub fn validation_key(seed: u64, trial: u64) -> RngKey {
    RngKey {
        seed,
        generation: VALIDATION_GENERATION,
        individual: 0,
        trial,
        robot: 0,
    }
}

/// The key of a fresh replay of trial `trial` with seed `seed`.
pub fn replay_key(seed: u64, trial: u64) -> RngKey {
    RngKey {
        seed,
        generation: REPLAY_GENERATION,
        individual: 0,
        trial,
        robot: 0,
    }
}
