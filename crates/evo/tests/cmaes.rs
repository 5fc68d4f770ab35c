//! CMA-ES optimises: fixed-seed runs on standard 10-D test functions reach documented targets
//! within fixed evaluation budgets.

mod common;

use ares_evo::{CmaEs, CmaesParams, Optimizer};
use common::sphere;

/// The ellipsoid with condition 1e6: `sum 1e6^((i - 1) / (n - 1)) x_i^2`.
fn ellipsoid(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    x.iter()
        .enumerate()
        .map(|(i, x)| 1e6f64.powf(i as f64 / (n - 1.0)) * x * x)
        .sum()
}

/// Rosenbrock's function: minimum 0 at (1, ..., 1).
fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

/// Minimises `f` (by maximising `-f`) with ask/evaluate/tell until the best value is below
/// `target` or the next generation would exceed `budget` evaluations; returns the
/// evaluations used when the target was reached, or `None`.
fn evaluations_to(cmaes: &CmaEs, f: fn(&[f64]) -> f64, target: f64, budget: u64) -> Option<u64> {
    let mut state = cmaes.init();
    let mut generation = 0;
    while state.evaluations + state.population as u64 <= budget {
        let genomes = cmaes.ask(&state, generation);
        let fitness: Vec<f64> = genomes.iter().map(|x| -f(x)).collect();
        state = cmaes.tell(state, generation, &genomes, &fitness);
        generation += 1;
        if fitness.iter().any(|&v| -v < target) {
            return Some(state.evaluations);
        }
    }
    None
}

fn full(bounds: (f64, f64), seed: u64) -> CmaEs {
    CmaEs::new(CmaesParams::default(), vec![bounds; 10], seed).unwrap()
}

fn separable(bounds: (f64, f64), seed: u64) -> CmaEs {
    CmaEs::separable(CmaesParams::default(), vec![bounds; 10], seed).unwrap()
}

/// Sphere 10-D on [-5, 5]^10, default parameters, seeds 1 to 3: below 1e-10 within 3,000
/// evaluations (seeds 1 to 10 need 1,590 to 2,040).
#[test]
fn sphere_10d_full() {
    for seed in 1..=3 {
        let used = evaluations_to(&full((-5.0, 5.0), seed), sphere, 1e-10, 3_000);
        assert!(used.is_some(), "seed {seed}");
    }
}

/// Sphere 10-D with sep-CMA-ES: below 1e-10 within 2,500 evaluations (seeds 1 to 10 need
/// 1,420 to 1,600: the faster diagonal learning pays on a separable function).
#[test]
fn sphere_10d_separable() {
    for seed in 1..=3 {
        let used = evaluations_to(&separable((-5.0, 5.0), seed), sphere, 1e-10, 2_500);
        assert!(used.is_some(), "seed {seed}");
    }
}

/// Ellipsoid 10-D, condition 1e6, on [-5, 5]^10: below 1e-8 within 8,000 evaluations (seeds
/// 1 to 10 need 5,290 to 5,890); the covariance has to learn the 1e3 ratio of the axes.
#[test]
fn ellipsoid_10d_full() {
    for seed in 1..=3 {
        let used = evaluations_to(&full((-5.0, 5.0), seed), ellipsoid, 1e-8, 8_000);
        assert!(used.is_some(), "seed {seed}");
    }
}

/// Rosenbrock 10-D on [-5, 10]^10 with IPOP: at least 9 of seeds 1 to 10 below 1e-8 within
/// 25,000 evaluations (all 10 do, with 4,250 to 15,840; a run caught by the local optimum
/// near x_1 = -1 restarts with a larger population).
#[test]
fn rosenbrock_10d_ipop() {
    let used: Vec<Option<u64>> = (1..=10)
        .map(|seed| evaluations_to(&full((-5.0, 10.0), seed), rosenbrock, 1e-8, 25_000))
        .collect();
    let solved = used.iter().filter(|u| u.is_some()).count();
    assert!(solved >= 9, "{used:?}");
}
