//! The genetic algorithm optimises: fixed-seed runs on standard test functions reach
//! documented thresholds.

mod common;

use ares_evo::{
    Budget, Crossover, EvalContext, Executor, GaParams, GeneticAlgorithm, MutationKind,
    ParallelEvaluator, Selection, SerialEvaluator,
};
use common::{neg_rastrigin, rastrigin, sphere};

fn budget(generations: u64) -> Budget {
    Budget {
        generations,
        evaluations: 0,
        cost: 0,
    }
}

/// Rastrigin 10-D (A = 10, bounds [-5.12, 5.12]), default parameters, population 100, 1000
/// generations, seed 1: the best f falls below 3 (random search at this budget stays above
/// 40).
#[test]
fn rastrigin_10d_reaches_below_3() {
    let ga = GeneticAlgorithm::new(GaParams::default(), vec![(-5.12, 5.12); 10], 1).unwrap();
    let evaluator = ParallelEvaluator::new(2).unwrap();
    let run = Executor::new(&ga, &neg_rastrigin, &evaluator, 1);
    let done = run.run(run.initial_state(), budget(1000), &mut []).unwrap();
    let best = done.progress.best.as_ref().unwrap();
    let f = rastrigin(&best.genome);
    assert_eq!(-f, best.fitness);
    assert!(f < 3.0, "best Rastrigin value {f}");
    assert!(-done.progress.history[0].best > 40.0);
    assert_eq!(done.progress.evaluations, 100_000);
    assert_eq!(done.progress.non_finite, 0);
}

/// Sphere 5-D on [-5, 5], population 50, 300 generations, creep width 0.01: the best f is
/// below 1e-3, and the champion lies near the origin.
#[test]
fn sphere_5d_converges_near_zero() {
    let params = GaParams {
        population: 50,
        creep_width: 0.01,
        ..GaParams::default()
    };
    let ga = GeneticAlgorithm::new(params, vec![(-5.0, 5.0); 5], 0).unwrap();
    let f = |g: &[f64], _: &EvalContext| -sphere(g);
    let run = Executor::new(&ga, &f, &SerialEvaluator, 0);
    let done = run.run(run.initial_state(), budget(300), &mut []).unwrap();
    let champion = done.progress.champion.unwrap();
    assert!(-champion.fitness < 1e-3, "{}", champion.fitness);
    assert!(
        champion.genome.iter().all(|x| x.abs() < 0.04),
        "{:?}",
        champion.genome
    );
    // The population converged too, not just one lucky individual.
    let last = done.progress.history.last().unwrap();
    assert!(-last.median < 0.05, "{last:?}");
}

/// Every combination of selection, crossover and mutation improves the sphere at least
/// twentyfold over the initial best in 200 generations.
#[test]
fn every_operator_combination_optimises_the_sphere() {
    for selection in [Selection::Tournament, Selection::RouletteWheel] {
        for crossover in [Crossover::SinglePoint, Crossover::Uniform] {
            for mutation in [MutationKind::Creep, MutationKind::Redraw] {
                let params = GaParams {
                    population: 50,
                    selection,
                    crossover,
                    mutation,
                    ..GaParams::default()
                };
                let ga = GeneticAlgorithm::new(params, vec![(-5.0, 5.0); 5], 0).unwrap();
                let f = |g: &[f64], _: &EvalContext| -sphere(g);
                let run = Executor::new(&ga, &f, &SerialEvaluator, 0);
                let done = run.run(run.initial_state(), budget(200), &mut []).unwrap();
                let first = -done.progress.history[0].best;
                let best = -done.progress.best.unwrap().fitness;
                assert!(
                    best < 0.5 && best * 20.0 < first,
                    "{selection:?} {crossover:?} {mutation:?}: {first} -> {best}"
                );
            }
        }
    }
}
