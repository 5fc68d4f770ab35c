//! The brains built into the simulator, and their scenario-file form.

mod constant;
mod linear;
mod random_walk;

pub use constant::ConstantBrain;
pub use linear::LinearBrain;
pub use random_walk::{RandomWalkBrain, RandomWalkConfig};

use crate::brain::Brain;
use serde::{Deserialize, Serialize};

/// The `[brain]` table of a scenario file, chosen by `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum BrainConfig {
    /// `kind = "linear"`: `signal_m = clamp(bias_m + sum_i weights[m][i] input_i, -1, 1)`.
    Linear(LinearBrainConfig),
    /// `kind = "random-walk"`: ARSim's default brain.
    RandomWalk(RandomWalkConfig),
    /// `kind = "constant"`: fixed signals, as in the ARSim reference runs.
    Constant(ConstantBrainConfig),
}

impl Default for BrainConfig {
    fn default() -> Self {
        BrainConfig::RandomWalk(RandomWalkConfig::default())
    }
}

/// Parameters of the linear brain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinearBrainConfig {
    /// Biases of the left and right motor signals (two numbers). Default [0, 0].
    pub bias: Vec<f64>,
    /// Two rows (left, right motor), each with one weight per brain input. Omitted: all zero.
    pub weights: Vec<Vec<f64>>,
}

impl Default for LinearBrainConfig {
    fn default() -> Self {
        Self {
            bias: vec![0.0; 2],
            weights: Vec::new(),
        }
    }
}

/// Parameters of the constant brain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConstantBrainConfig {
    /// The left and right motor signals (two numbers). Default [0, 0].
    pub signals: Vec<f64>,
}

impl Default for ConstantBrainConfig {
    fn default() -> Self {
        Self {
            signals: vec![0.0; 2],
        }
    }
}

/// The first two numbers of `values`, missing ones 0 (the scenario check demands exactly two).
fn pair(values: &[f64]) -> [f64; 2] {
    [0, 1].map(|i| values.get(i).copied().unwrap_or(0.0))
}

impl BrainConfig {
    /// Builds the brain for `inputs` brain inputs. Missing linear weights count as zero.
    pub fn build(&self, inputs: usize) -> Box<dyn Brain + Send> {
        match self {
            BrainConfig::Linear(c) => Box::new(LinearBrain::new(pair(&c.bias), &c.weights, inputs)),
            BrainConfig::RandomWalk(c) => Box::new(RandomWalkBrain::new(*c)),
            BrainConfig::Constant(c) => Box::new(ConstantBrain(pair(&c.signals))),
        }
    }

    /// The name used in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            BrainConfig::Linear(_) => "linear",
            BrainConfig::RandomWalk(_) => "random-walk",
            BrainConfig::Constant(_) => "constant",
        }
    }
}
