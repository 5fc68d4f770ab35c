//! A linear (Braitenberg-style) brain: each motor signal a clamped weighted sum of the inputs.

use crate::brain::Brain;

/// `signal_m = clamp(bias_m + sum_i w[m][i] input_i, -1, 1)` for m = left, right.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearBrain {
    bias: [f64; 2],
    /// Left row then right row, `inputs` weights each.
    weights: Vec<f64>,
    inputs: usize,
}

impl LinearBrain {
    /// A brain for `inputs` inputs; rows shorter than that are padded with zeros, longer rows are
    /// cut (the scenario check refuses both).
    pub fn new(bias: [f64; 2], rows: &[Vec<f64>], inputs: usize) -> Self {
        let mut weights = vec![0.0; 2 * inputs];
        for (m, row) in rows.iter().take(2).enumerate() {
            for (i, &w) in row.iter().take(inputs).enumerate() {
                weights[m * inputs + i] = w;
            }
        }
        Self {
            bias,
            weights,
            inputs,
        }
    }
}

impl Brain for LinearBrain {
    #[inline]
    fn step(&mut self, inputs: &[f64], _dt: f64) -> [f64; 2] {
        let (left, right) = self.weights.split_at(self.inputs);
        let mut out = self.bias;
        for ((&x, &wl), &wr) in inputs.iter().zip(left).zip(right) {
            out[0] += wl * x;
            out[1] += wr * x;
        }
        [out[0].clamp(-1.0, 1.0), out[1].clamp(-1.0, 1.0)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_sum_is_clamped() {
        let mut b = LinearBrain::new([0.5, 0.3], &[vec![1.0, -2.0], vec![0.0, 3.0]], 2);
        assert_eq!(
            b.step(&[0.1, 0.2], 0.01),
            [0.5 + 0.1 - 0.4, 0.3 + 0.6000000000000001]
        );
        assert_eq!(b.step(&[1.0, 1.0], 0.01), [-0.5, 1.0]);
        assert_eq!(b.step(&[0.0, -1.0], 0.01), [1.0, -1.0]);
    }
}
