//! Adam (Kingma and Ba 2015), in the form OpenAI's evolution-strategies-starter and
//! evorobotpy2 use: the bias corrections folded into the step size, epsilon added to the
//! uncorrected root mean square.

/// Adam's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Adam {
    /// Step size.
    pub learning_rate: f64,
    /// Decay of the mean gradient.
    pub beta1: f64,
    /// Decay of the mean squared gradient.
    pub beta2: f64,
    /// Added to the root mean square gradient.
    pub epsilon: f64,
}

impl Adam {
    /// Step `step` (counted from 1) of minimising a loss whose gradient at `x` is `gradient`:
    /// updates the moment estimates `m` and `v` and moves `x` against the gradient.
    pub fn step(&self, step: u64, gradient: &[f64], x: &mut [f64], m: &mut [f64], v: &mut [f64]) {
        debug_assert!(step >= 1);
        let t = i32::try_from(step).unwrap_or(i32::MAX);
        let a = self.learning_rate * (1.0 - self.beta2.powi(t)).sqrt() / (1.0 - self.beta1.powi(t));
        for (((x, m), v), &g) in x.iter_mut().zip(m).zip(v).zip(gradient) {
            *m = self.beta1 * *m + (1.0 - self.beta1) * g;
            *v = self.beta2 * *v + (1.0 - self.beta2) * g * g;
            *x -= a * *m / (v.sqrt() + self.epsilon);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_by_hand() {
        let adam = Adam {
            learning_rate: 0.01,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
        };
        let (mut x, mut m, mut v) = ([1.0, -2.0], [0.0; 2], [0.0; 2]);
        adam.step(1, &[-0.5, 0.25], &mut x, &mut m, &mut v);
        // m = 0.1 g, v = 0.001 g^2, a = 0.01 sqrt(0.001) / 0.1.
        assert!(
            (m[0] + 0.05).abs() < 1e-15 && (m[1] - 0.025).abs() < 1e-15,
            "{m:?}"
        );
        assert!(
            (v[0] - 0.00025).abs() < 1e-15 && (v[1] - 0.0000625).abs() < 1e-15,
            "{v:?}"
        );
        let a = 0.1 * 0.001_f64.sqrt();
        let expected = [
            1.0 + a * 0.05 / (0.00025_f64.sqrt() + 1e-8),
            -2.0 - a * 0.025 / (0.0000625_f64.sqrt() + 1e-8),
        ];
        assert!((x[0] - expected[0]).abs() < 1e-12, "{x:?} {expected:?}");
        assert!((x[1] - expected[1]).abs() < 1e-12, "{x:?} {expected:?}");
        // The first step moves every coordinate by the learning rate, against the gradient.
        assert!(
            (x[0] - 1.01).abs() < 1e-7 && (x[1] + 2.01).abs() < 1e-7,
            "{x:?}"
        );
    }
}
