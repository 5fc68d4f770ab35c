//! The genetic algorithm optimises: fixed-seed runs on standard test functions reach
//! documented thresholds.

mod common;

use ares_evo::{
    Crossover, EvalContext, GaParams, GeneticAlgorithm, MutationKind, Selection, thread_pool,
};
use common::{neg_rastrigin, rastrigin, sphere};

/// Rastrigin 10-D (A = 10, bounds [-5.12, 5.12]), default parameters, population 100, 1000
/// generations, seed 1: the best f falls below 3 (random search at this budget stays above
/// 40; seeds 0 to 5 reach 0.34 to 2.07).
#[test]
fn rastrigin_10d_reaches_below_3() {
    let params = GaParams {
        population: 100,
        generations: 1000,
        ..GaParams::default()
    };
    let ga = GeneticAlgorithm::new(params, vec![(-5.12, 5.12); 10], 1).unwrap();
    let pool = thread_pool(2).unwrap();
    let done = ga
        .run(
            &neg_rastrigin,
            ga.initial_population(),
            1000,
            &pool,
            &mut [],
        )
        .unwrap();
    let champion = done.best.as_ref().unwrap();
    let f = rastrigin(&champion.genome);
    assert_eq!(-f, champion.fitness);
    assert!(f < 3.0, "best Rastrigin value {f}");
    assert!(-done.history[0].best > 40.0, "{}", done.history[0].best);
    assert_eq!(done.evaluations, 100_000);
    assert_eq!(done.non_finite, 0);
}

/// Sphere 5-D on [-5, 5], population 50, 300 generations, creep width 0.01: the best f is
/// below 1e-3 (seeds 0 to 3 reach 1.6e-5 to 1.4e-4), and the champion lies near the origin.
#[test]
fn sphere_5d_converges_near_zero() {
    let params = GaParams {
        population: 50,
        generations: 300,
        creep_width: 0.01,
        ..GaParams::default()
    };
    let ga = GeneticAlgorithm::new(params, vec![(-5.0, 5.0); 5], 0).unwrap();
    let pool = thread_pool(1).unwrap();
    let f = |g: &[f64], _: &EvalContext| -sphere(g);
    let done = ga
        .run(&f, ga.initial_population(), 300, &pool, &mut [])
        .unwrap();
    let champion = done.best.unwrap();
    assert!(-champion.fitness < 1e-3, "{}", champion.fitness);
    assert!(
        champion.genome.iter().all(|x| x.abs() < 0.04),
        "{:?}",
        champion.genome
    );
    // The population converged too, not just one lucky individual.
    let last = done.history.last().unwrap();
    assert!(-last.median < 0.05, "{last:?}");
}

/// Every combination of selection, crossover and mutation improves the sphere at least
/// twentyfold over the initial best in 200 generations.
#[test]
fn every_operator_combination_optimises_the_sphere() {
    let pool = thread_pool(1).unwrap();
    for selection in [Selection::Tournament, Selection::RouletteWheel] {
        for crossover in [Crossover::SinglePoint, Crossover::Uniform] {
            for mutation in [MutationKind::Creep, MutationKind::Redraw] {
                let params = GaParams {
                    population: 50,
                    generations: 200,
                    selection,
                    crossover,
                    mutation,
                    ..GaParams::default()
                };
                let ga = GeneticAlgorithm::new(params, vec![(-5.0, 5.0); 5], 0).unwrap();
                let f = |g: &[f64], _: &EvalContext| -sphere(g);
                let done = ga
                    .run(&f, ga.initial_population(), 200, &pool, &mut [])
                    .unwrap();
                let first = -done.history[0].best;
                let best = -done.best.unwrap().fitness;
                assert!(
                    best < 0.5 && best * 20.0 < first,
                    "{selection:?} {crossover:?} {mutation:?}: {first} -> {best}"
                );
            }
        }
    }
}
