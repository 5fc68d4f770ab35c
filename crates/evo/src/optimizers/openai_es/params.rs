//! [`OpenAiEsParams`]: the parameters of OpenAI-ES, as written in an experiment file's
//! `[optimizer]` table, and their one [`check`](OpenAiEsParams::check).

use serde::{Deserialize, Serialize};

use crate::EvoError;

/// OpenAI-ES parameters as written in an experiment file's `[optimizer]` table.
///
/// Every field has a default (evorobotpy2's where it has one), so an empty table is valid;
/// unknown keys are refused. Values are unchecked until [`OpenAiEsParams::check`] (which
/// [`OpenAiEs::new`](super::OpenAiEs::new) calls).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OpenAiEsParams {
    /// Number of generations of a full run: the executor's budget, ignored by the optimiser.
    /// Default 100; at least 1.
    pub generations: u64,
    /// Number of evaluations of a full run, the executor's other budget (the run stops at
    /// whichever comes first). Default 0, meaning no evaluation budget.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// Evaluations per generation, twice the number of mirrored pairs. Default 40
    /// (evorobotpy2's `sampleSize = 20` pairs); even and at least 2.
    pub population: usize,
    /// Standard deviation of the perturbations, in genome units, fixed for the whole run.
    /// Default 0.02 (evorobotpy2's `noiseStdDev`); finite and above 0.
    pub sigma: f64,
    /// Adam's step size: the first steps move each gene by about this much, in genome units.
    /// Default 0.01 (evorobotpy2's `stepsize`); finite and above 0.
    pub learning_rate: f64,
    /// Coefficient of the centre added to the loss gradient before Adam, pulling the centre
    /// towards 0. Default 0.005 (the coefficient evorobotpy2's `wdecay = 1` switches on);
    /// 0 turns it off; finite and at least 0.
    pub weight_decay: f64,
    /// Adam's decay of the mean gradient. Default 0.9; in \[0, 1).
    pub beta1: f64,
    /// Adam's decay of the mean squared gradient. Default 0.999; in \[0, 1).
    pub beta2: f64,
    /// Adam's guard against division by zero, in gradient units. Default 1e-8; finite and
    /// above 0.
    pub epsilon: f64,
    /// Where the centre starts. Default [`Init::Zero`], for neural-network genomes.
    pub init: Init,
}

/// Where the centre of the search distribution starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Init {
    /// Each gene uniform within its bounds: for genomes whose bounds say where the optimum
    /// may be (test functions, parameter fits).
    Uniform,
    /// Each gene a normal draw of standard deviation [`ZERO_INIT_STD`] around 0, clamped into
    /// its bounds: small random network weights, as evorobotpy2 starts its networks (it scales
    /// them per layer, Xavier or normalised columns, which needs the layer shapes a genome does
    /// not carry). The default, because ares's genomes are network weights: a centre spread
    /// over bounds such as \[-4, 4\] saturates tanh neurons, and an exact 0 stalls mirrored
    /// sampling, whose pairs cancel the second-order effect of a product of two zero weights.
    #[default]
    Zero,
}

/// Standard deviation of the genes of an [`Init::Zero`] centre, in genome units: five times
/// the default `sigma`, so every weight has a first-order effect the perturbations can see,
/// and small enough that the few dozen inputs of an ares neuron stay off saturation.
pub const ZERO_INIT_STD: f64 = 0.1;

impl Default for OpenAiEsParams {
    fn default() -> Self {
        Self {
            generations: 100,
            evaluations: 0,
            robot_steps: 0,
            population: 40,
            sigma: 0.02,
            learning_rate: 0.01,
            weight_decay: 0.005,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
            init: Init::Zero,
        }
    }
}

fn invalid(key: &'static str, value: impl ToString, allowed: impl Into<String>) -> EvoError {
    EvoError::InvalidParameter {
        key,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

fn positive(key: &'static str, x: f64) -> Result<(), EvoError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(key, x, "must be a finite number above 0"))
    }
}

fn decay(key: &'static str, x: f64) -> Result<(), EvoError> {
    if (0.0..1.0).contains(&x) {
        Ok(())
    } else {
        Err(invalid(
            key,
            x,
            "must be a number from 0 up to, not including, 1",
        ))
    }
}

impl OpenAiEsParams {
    /// Checks every parameter for genomes of `genome_len` genes; the error names the first bad
    /// key (`optimizer.population`, ...), its value and what is allowed.
    pub fn check(&self, genome_len: usize) -> Result<(), EvoError> {
        if genome_len == 0 {
            return Err(EvoError::InvalidBounds(
                "genome bounds: a genome needs at least one gene".into(),
            ));
        }
        if self.generations < 1 {
            return Err(invalid(
                "optimizer.generations",
                self.generations,
                "must be at least 1",
            ));
        }
        if self.population < 2 || !self.population.is_multiple_of(2) {
            return Err(invalid(
                "optimizer.population",
                self.population,
                "must be even and at least 2 (mirrored pairs)",
            ));
        }
        positive("optimizer.sigma", self.sigma)?;
        positive("optimizer.learning_rate", self.learning_rate)?;
        if !(self.weight_decay.is_finite() && self.weight_decay >= 0.0) {
            return Err(invalid(
                "optimizer.weight_decay",
                self.weight_decay,
                "must be a finite number, at least 0 (0 turns it off)",
            ));
        }
        decay("optimizer.beta1", self.beta1)?;
        decay("optimizer.beta2", self.beta2)?;
        positive("optimizer.epsilon", self.epsilon)?;
        Ok(())
    }

    /// The number of mirrored pairs per generation, `population / 2`.
    pub fn pairs(&self) -> usize {
        self.population / 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(params: OpenAiEsParams, key: &str) -> String {
        let message = params.check(3).expect_err("should be refused").to_string();
        assert!(message.starts_with(key), "{message:?} should name {key}");
        message
    }

    #[test]
    fn defaults_are_valid_and_as_documented() {
        let p = OpenAiEsParams::default();
        p.check(1).unwrap();
        assert_eq!(p.generations, 100);
        assert_eq!(p.evaluations, 0);
        assert_eq!(p.population, 40);
        assert_eq!(p.pairs(), 20);
        assert_eq!(p.sigma, 0.02);
        assert_eq!(p.learning_rate, 0.01);
        assert_eq!(p.weight_decay, 0.005);
        assert_eq!((p.beta1, p.beta2, p.epsilon), (0.9, 0.999, 1e-8));
        assert_eq!(p.init, Init::Zero);
    }

    #[test]
    fn each_bad_parameter_is_refused_with_its_key() {
        let d = OpenAiEsParams::default;
        for population in [0, 1, 3, 41] {
            let m = refused(OpenAiEsParams { population, ..d() }, "optimizer.population");
            assert!(m.contains("even and at least 2"), "{m}");
        }
        OpenAiEsParams {
            population: 2,
            ..d()
        }
        .check(3)
        .unwrap();
        refused(
            OpenAiEsParams {
                generations: 0,
                ..d()
            },
            "optimizer.generations",
        );
        for bad in [0.0, -0.02, f64::NAN, f64::INFINITY] {
            let m = refused(OpenAiEsParams { sigma: bad, ..d() }, "optimizer.sigma");
            assert!(m.contains("above 0"), "{m}");
            refused(
                OpenAiEsParams {
                    learning_rate: bad,
                    ..d()
                },
                "optimizer.learning_rate",
            );
            refused(
                OpenAiEsParams {
                    epsilon: bad,
                    ..d()
                },
                "optimizer.epsilon",
            );
        }
        for bad in [-0.001, f64::NAN, f64::INFINITY] {
            refused(
                OpenAiEsParams {
                    weight_decay: bad,
                    ..d()
                },
                "optimizer.weight_decay",
            );
        }
        OpenAiEsParams {
            weight_decay: 0.0,
            ..d()
        }
        .check(3)
        .unwrap();
        for bad in [1.0, -0.1, 1.5, f64::NAN] {
            refused(OpenAiEsParams { beta1: bad, ..d() }, "optimizer.beta1");
            refused(OpenAiEsParams { beta2: bad, ..d() }, "optimizer.beta2");
        }
        let e = d().check(0).unwrap_err().to_string();
        assert!(e.contains("at least one gene"), "{e}");
    }

    #[test]
    fn serde_defaults_kebab_case_and_unknown_keys() {
        let p: OpenAiEsParams =
            serde_json::from_str(r#"{"population": 20, "sigma": 0.1, "init": "uniform"}"#).unwrap();
        assert_eq!(p.population, 20);
        assert_eq!(p.sigma, 0.1);
        assert_eq!(p.init, Init::Uniform);
        assert_eq!(p.learning_rate, 0.01);
        let e = serde_json::from_str::<OpenAiEsParams>(r#"{"sigmma": 0.1}"#).unwrap_err();
        assert!(e.to_string().contains("sigmma"), "{e}");
        let e = serde_json::from_str::<OpenAiEsParams>(r#"{"init": "xavier"}"#).unwrap_err();
        assert!(e.to_string().contains("uniform"), "{e}");
        let back: OpenAiEsParams =
            serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
    }
}
