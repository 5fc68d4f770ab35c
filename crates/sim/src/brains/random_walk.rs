//! ARSim's default brain: straight runs interrupted by random turns on the spot.

use crate::brain::Brain;
use crate::rng::{Purpose, RngKey};
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Parameters of the random walk. Defaults are ARSim's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RandomWalkConfig {
    /// Signal to both motors when going straight. Default 0.5.
    pub forward: f64,
    /// Signal magnitude while turning (one motor +turn, the other -turn). Default 0.7.
    pub turn: f64,
    /// Probability per step of starting a turn. Default 0.01.
    pub turn_probability: f64,
    /// Probability per step of ending a turn. Default 0.03.
    pub stop_turn_probability: f64,
}

impl Default for RandomWalkConfig {
    fn default() -> Self {
        Self {
            forward: 0.5,
            turn: 0.7,
            turn_probability: 0.01,
            stop_turn_probability: 0.03,
        }
    }
}

/// The three-state machine of ARSim's BrainStep: 0 sets both signals forward and goes to 1;
/// 1 starts a turn (either way with probability 0.5) with the turn probability and goes to 2;
/// 2 returns to 0 with the stop-turn probability.
#[derive(Clone, Debug)]
pub struct RandomWalkBrain {
    config: RandomWalkConfig,
    state: u8,
    signals: [f64; 2],
    rng: ChaCha8Rng,
}

impl RandomWalkBrain {
    /// A random walk; its stream is set by [`Brain::reset`].
    pub fn new(config: RandomWalkConfig) -> Self {
        Self {
            config,
            state: 0,
            signals: [0.0, 0.0],
            rng: ChaCha8Rng::seed_from_u64(0),
        }
    }
}

impl Brain for RandomWalkBrain {
    fn reset(&mut self, key: &RngKey) {
        self.state = 0;
        self.signals = [0.0, 0.0];
        self.rng = key.stream(Purpose::Brain);
    }

    fn step(&mut self, _inputs: &[f64], _dt: f64) -> [f64; 2] {
        let c = self.config;
        match self.state {
            0 => {
                self.signals = [c.forward, c.forward];
                self.state = 1;
            }
            1 => {
                if self.rng.random::<f64>() < c.turn_probability {
                    self.signals = if self.rng.random::<f64>() < 0.5 {
                        [c.turn, -c.turn]
                    } else {
                        [-c.turn, c.turn]
                    };
                    self.state = 2;
                }
            }
            _ => {
                if self.rng.random::<f64>() < c.stop_turn_probability {
                    self.state = 0;
                }
            }
        }
        self.signals
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_walk_goes_straight_and_turns_sometimes() {
        let mut b = RandomWalkBrain::new(RandomWalkConfig::default());
        b.reset(&RngKey::from_seed(3));
        let signals: Vec<[f64; 2]> = (0..5000).map(|_| b.step(&[], 0.01)).collect();
        assert_eq!(signals[0], [0.5, 0.5]);
        let turning = signals.iter().filter(|s| s[0] != s[1]).count() as f64 / 5000.0;
        // Expected share of turning steps: (1/0.03) / (1/0.01 + 1/0.03 + 1) = 0.249.
        assert!((0.15..0.35).contains(&turning), "{turning}");
        b.reset(&RngKey::from_seed(3));
        let again: Vec<[f64; 2]> = (0..5000).map(|_| b.step(&[], 0.01)).collect();
        assert_eq!(signals, again);
    }
}
