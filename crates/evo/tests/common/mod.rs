//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use ares_evo::{
    CmaesParams, EvalContext, GaParams, GenerationStats, OpenAiEsParams, OptimizerConfig, Progress,
};
use ares_rng::Purpose;
use rand_distr::{Distribution, StandardNormal};

/// Rastrigin's function with A = 10: minimum 0 at the origin.
pub fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64
        + x.iter()
            .map(|x| x * x - 10.0 * (2.0 * std::f64::consts::PI * x).cos())
            .sum::<f64>()
}

/// The sphere function: minimum 0 at the origin.
pub fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|x| x * x).sum()
}

/// Maximise -rastrigin.
pub fn neg_rastrigin(g: &[f64], _: &EvalContext) -> f64 {
    -rastrigin(g)
}

/// A noisy fitness: Rastrigin plus noise drawn from the individual's own stream, so any
/// mix-up of individuals between threads would show.
pub fn noisy(g: &[f64], ctx: &EvalContext) -> f64 {
    let z: f64 = StandardNormal.sample(&mut ctx.rng_key(0).stream(Purpose::StartPose));
    -rastrigin(g) + 0.5 * z
}

/// One small configuration of every optimiser kind, for tests that must hold for each.
pub fn every_optimizer() -> Vec<OptimizerConfig> {
    let cmaes = CmaesParams {
        population: Some(12),
        ..CmaesParams::default()
    };
    vec![
        OptimizerConfig::Ga(GaParams {
            population: 40,
            elites: 2,
            tournament_size: 3,
            ..GaParams::default()
        }),
        OptimizerConfig::Cmaes(cmaes.clone()),
        OptimizerConfig::SepCmaes(cmaes),
        OptimizerConfig::OpenaiEs(OpenAiEsParams {
            population: 10,
            ..OpenAiEsParams::default()
        }),
    ]
}

/// A fresh, empty folder for one test.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ares-evo-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The history without wall times, which legitimately differ between runs.
pub fn timeless(history: &[GenerationStats]) -> Vec<GenerationStats> {
    history
        .iter()
        .map(|s| GenerationStats {
            seconds: 0.0,
            ..s.clone()
        })
        .collect()
}

/// The progress with its history's wall times zeroed.
pub fn timeless_progress(p: &Progress) -> Progress {
    Progress {
        history: timeless(&p.history),
        ..p.clone()
    }
}
