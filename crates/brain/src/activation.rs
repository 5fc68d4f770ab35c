//! The neurons' activation functions, and how an output neuron's activation becomes a motor
//! signal.

use ares_sim::math;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A neuron's activation function (the squashing function σ of the chapter's networks).
///
/// In a file: `"tanh"`, `"logistic"`, `"linear"` or `"clamp"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Activation {
    /// tanh(x), in (-1, 1). The default.
    #[default]
    Tanh,
    /// The logistic sigmoid 1 / (1 + e^-x), in (0, 1).
    Logistic,
    /// x itself (unbounded).
    Linear,
    /// x clamped to [-1, 1] (a piecewise-linear tanh).
    Clamp,
}

impl Activation {
    /// Every activation, in declaration order.
    pub const ALL: [Activation; 4] = [
        Activation::Tanh,
        Activation::Logistic,
        Activation::Linear,
        Activation::Clamp,
    ];

    /// The function applied to a neuron's net input `x`. A NaN input gives NaN (the network
    /// never feeds it one).
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Activation::Tanh => math::tanh(x),
            Activation::Logistic => 1.0 / (1.0 + math::exp(-x)),
            Activation::Linear => x,
            Activation::Clamp => x.clamp(-1.0, 1.0),
        }
    }

    /// The motor signal, in [-1, 1], of an output neuron with this activation and activation
    /// value `y`: tanh and clamp give `y` as it is, logistic maps (0, 1) onto (-1, 1) by
    /// 2y - 1, and linear clamps `y` to [-1, 1]. A non-finite `y` gives 0.
    #[inline]
    pub fn to_motor(self, y: f64) -> f64 {
        if !y.is_finite() {
            return 0.0;
        }
        match self {
            Activation::Tanh | Activation::Clamp => y,
            Activation::Logistic => 2.0 * y - 1.0,
            Activation::Linear => y.clamp(-1.0, 1.0),
        }
    }

    /// The name used in files: `tanh`, `logistic`, `linear` or `clamp`.
    pub fn name(self) -> &'static str {
        match self {
            Activation::Tanh => "tanh",
            Activation::Logistic => "logistic",
            Activation::Linear => "linear",
            Activation::Clamp => "clamp",
        }
    }
}

impl fmt::Display for Activation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn functions_take_their_textbook_values() {
        assert!((Activation::Tanh.apply(0.5) - 0.46211715726000974).abs() < 1e-16);
        assert_eq!(Activation::Logistic.apply(0.0), 0.5);
        assert!((Activation::Logistic.apply(3f64.ln()) - 0.75).abs() < 1e-15);
        assert_eq!(Activation::Logistic.apply(-1000.0), 0.0);
        assert_eq!(Activation::Logistic.apply(1000.0), 1.0);
        assert_eq!(Activation::Linear.apply(-7.25), -7.25);
        assert_eq!(Activation::Clamp.apply(0.3), 0.3);
        assert_eq!(Activation::Clamp.apply(-4.0), -1.0);
        assert_eq!(Activation::Clamp.apply(2.0), 1.0);
    }

    #[test]
    fn motor_signals_lie_in_minus_one_to_one() {
        assert_eq!(Activation::Tanh.to_motor(-0.4), -0.4);
        assert_eq!(Activation::Clamp.to_motor(1.0), 1.0);
        assert_eq!(Activation::Logistic.to_motor(0.75), 0.5);
        assert_eq!(Activation::Logistic.to_motor(0.0), -1.0);
        assert_eq!(Activation::Logistic.to_motor(0.5), 0.0);
        assert_eq!(Activation::Linear.to_motor(3.5), 1.0);
        assert_eq!(Activation::Linear.to_motor(-0.125), -0.125);
        assert_eq!(Activation::Linear.to_motor(f64::INFINITY), 0.0);
        assert_eq!(Activation::Tanh.to_motor(f64::NAN), 0.0);
    }

    #[test]
    fn names_are_the_file_names() {
        for a in Activation::ALL {
            let json = serde_json::to_string(&a).unwrap();
            assert_eq!(json, format!("\"{}\"", a.name()));
            assert_eq!(serde_json::from_str::<Activation>(&json).unwrap(), a);
        }
    }
}
