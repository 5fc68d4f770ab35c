//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use ares_evo::{EvalContext, GenerationStats, Population};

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

/// The population with its history's wall times zeroed.
pub fn timeless_population(p: &Population) -> Population {
    Population {
        history: timeless(&p.history),
        ..p.clone()
    }
}

/// Bit patterns of every float a history holds (except wall times).
pub fn history_bits(history: &[GenerationStats]) -> Vec<[u64; 5]> {
    history
        .iter()
        .map(|s| {
            [
                s.best.to_bits(),
                s.mean.to_bits(),
                s.median.to_bits(),
                s.min.to_bits(),
                s.std.to_bits(),
            ]
        })
        .collect()
}
