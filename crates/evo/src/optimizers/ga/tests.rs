use super::*;
use crate::{Budget, EvalContext, Executor, SerialEvaluator};

fn ga(params: GaParams) -> GeneticAlgorithm {
    GeneticAlgorithm::new(params, vec![(-1.0, 1.0), (0.0, 10.0), (5.0, 5.0)], 9).unwrap()
}

/// The initial genomes and their fitness g0 + g1.
fn evaluated(ga: &GeneticAlgorithm) -> (Vec<Vec<f64>>, Vec<f64>) {
    let genomes = ga.init().genomes;
    let fitness = genomes.iter().map(|g| g[0] + g[1]).collect();
    (genomes, fitness)
}

#[test]
fn initial_population_is_within_bounds_and_reproducible() {
    let ga = ga(GaParams::default());
    let p = ga.init();
    assert_eq!(p, ga.init());
    assert_eq!(p.genomes.len(), 100);
    for g in &p.genomes {
        assert!((-1.0..=1.0).contains(&g[0]) && (0.0..=10.0).contains(&g[1]));
        assert_eq!(g[2], 5.0);
    }
    assert_ne!(p.genomes[0], p.genomes[1]);
    let other = GeneticAlgorithm {
        seed: 10,
        ..ga.clone()
    }
    .init();
    assert_ne!(p.genomes, other.genomes);
    assert_eq!(ga.check_state(&p), Ok(()));
}

#[test]
fn elites_are_the_best_unchanged_in_order() {
    let ga = ga(GaParams {
        population: 20,
        elites: 3,
        ..GaParams::default()
    });
    let (genomes, fitness) = evaluated(&ga);
    let next = ga.breed(0, &genomes, &fitness);
    let order = ranking(&fitness);
    assert!(fitness[order[0]] >= fitness[order[1]]);
    for k in 0..3 {
        assert_eq!(next[k], genomes[order[k]]);
    }
    assert_eq!(next.len(), 20);
}

#[test]
fn elite_ties_go_to_the_lower_index() {
    let ga = ga(GaParams {
        population: 6,
        elites: 2,
        ..GaParams::default()
    });
    let genomes = ga.init().genomes;
    let fitness = vec![1.0, 3.0, 2.0, 3.0, 0.0, 3.0];
    let next = ga.breed(0, &genomes, &fitness);
    assert_eq!(next[0], genomes[1]);
    assert_eq!(next[1], genomes[3]);
}

#[test]
fn without_crossover_or_mutation_children_are_copies_of_parents() {
    for crossover in [Crossover::SinglePoint, Crossover::Uniform] {
        let ga = ga(GaParams {
            population: 30,
            crossover,
            crossover_probability: 0.0,
            mutation_probability: Some(0.0),
            ..GaParams::default()
        });
        let (genomes, fitness) = evaluated(&ga);
        let next = ga.breed(0, &genomes, &fitness);
        assert!(next.iter().all(|child| genomes.contains(child)));
        // Selection still favours the fitter: the children's mean fitness is higher.
        let mean = |gs: &[Vec<f64>]| gs.iter().map(|g| g[0] + g[1]).sum::<f64>() / 30.0;
        assert!(mean(&next) > mean(&genomes));
    }
}

#[test]
fn breeding_is_a_pure_function_of_its_inputs() {
    let ga = ga(GaParams::default());
    let (genomes, fitness) = evaluated(&ga);
    assert_eq!(
        ga.breed(0, &genomes, &fitness),
        ga.breed(0, &genomes, &fitness)
    );
    assert_ne!(
        ga.breed(0, &genomes, &fitness),
        ga.breed(1, &genomes, &fitness)
    );
    let other = GeneticAlgorithm {
        seed: 1,
        ..ga.clone()
    };
    assert_ne!(
        ga.breed(0, &genomes, &fitness),
        other.breed(0, &genomes, &fitness)
    );
}

#[test]
fn bad_bounds_and_states_that_do_not_fit_are_refused() {
    let p = GaParams::default;
    for bounds in [
        vec![],
        vec![(1.0, 0.0)],
        vec![(f64::NAN, 1.0)],
        vec![(-f64::MAX, f64::MAX)],
    ] {
        let e = GeneticAlgorithm::new(p(), bounds, 0).unwrap_err();
        assert!(e.to_string().contains("bounds"), "{e}");
    }
    let e = GeneticAlgorithm::new(
        GaParams {
            population: 0,
            ..p()
        },
        vec![(0.0, 1.0)],
        0,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("optimizer.population"), "{e}");

    let ga = ga(p());
    let mut state = ga.init();
    state.genomes.pop();
    let e = ga.check_state(&state).unwrap_err();
    assert!(e.contains("99 genomes, optimizer.population is 100"), "{e}");
    let mut state = ga.init();
    state.genomes[4][1] = 11.0;
    let e = ga.check_state(&state).unwrap_err();
    assert!(e.contains("gene 1 of genome 4 is 11"), "{e}");
    let f = |_: &[f64], _: &EvalContext| 0.0;
    let run = Executor::new(&ga, &f, &SerialEvaluator, 9);
    let e = run
        .run(
            crate::RunState::new(state),
            Budget {
                generations: 2,
                evaluations: 0,
                cost: 0,
            },
            &mut [],
        )
        .unwrap_err();
    assert!(e.to_string().contains("gene 1 of genome 4"), "{e}");
}

#[test]
fn a_run_stops_at_its_budget_and_elitism_never_loses_the_best() {
    let ga = ga(GaParams {
        population: 10,
        ..GaParams::default()
    });
    let f = |g: &[f64], _: &EvalContext| g[1];
    let run = Executor::new(&ga, &f, &SerialEvaluator, 9);
    let budget = Budget {
        generations: 5,
        evaluations: 0,
        cost: 0,
    };
    let done = run.run(run.initial_state(), budget, &mut []).unwrap();
    let p = &done.progress;
    assert_eq!((p.generation, p.evaluations, p.history.len()), (5, 50, 5));
    assert_eq!(
        p.history.iter().map(|s| s.generation).collect::<Vec<_>>(),
        vec![0, 1, 2, 3, 4]
    );
    let again = run.run(done.clone(), budget, &mut []).unwrap();
    assert_eq!(again, done);
    assert!(p.history.windows(2).all(|w| w[1].best >= w[0].best));
    assert_eq!(p.best.as_ref().unwrap().fitness, p.history[4].best);
    // An evaluation budget stops after the generation that reaches it.
    let by_evaluations = Budget {
        generations: 100,
        evaluations: 25,
        cost: 0,
    };
    let done = run
        .run(run.initial_state(), by_evaluations, &mut [])
        .unwrap();
    assert_eq!(done.progress.evaluations, 30);
}
