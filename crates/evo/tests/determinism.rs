//! Reproducibility: results depend on the seed only, not on threads or on resuming, and a
//! fitness function that misbehaves does not break a run.

mod common;

use ares_evo::{
    Checkpoint, CheckpointWriter, EvalContext, EvoError, GaParams, GenerationStats,
    GeneticAlgorithm, Observer, Population, Selection, thread_pool,
};
use ares_rng::Purpose;
use common::{history_bits, rastrigin, temp_dir, timeless_population};
use rand_distr::{Distribution, StandardNormal};

/// A noisy fitness: Rastrigin plus noise drawn from the individual's own stream, so any
/// mix-up of individuals between threads would show.
fn noisy(g: &[f64], ctx: &EvalContext) -> f64 {
    let z: f64 = StandardNormal.sample(&mut ctx.rng_key(0).stream(Purpose::StartPose));
    -rastrigin(g) + 0.5 * z
}

fn make_ga(seed: u64) -> GeneticAlgorithm {
    let params = GaParams {
        population: 40,
        generations: 10,
        elites: 2,
        tournament_size: 3,
        ..GaParams::default()
    };
    GeneticAlgorithm::new(params, vec![(-5.12, 5.12); 6], seed).unwrap()
}

fn genome_bits(p: &Population) -> Vec<Vec<u64>> {
    p.genomes
        .iter()
        .map(|g| g.iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn same_seed_gives_the_same_bits_on_one_and_two_threads() {
    let ga = make_ga(11);
    let one = ga
        .run(
            &noisy,
            ga.initial_population(),
            25,
            &thread_pool(1).unwrap(),
            &mut [],
        )
        .unwrap();
    let two = ga
        .run(
            &noisy,
            ga.initial_population(),
            25,
            &thread_pool(2).unwrap(),
            &mut [],
        )
        .unwrap();
    assert_eq!(history_bits(&one.history), history_bits(&two.history));
    assert_eq!(genome_bits(&one), genome_bits(&two));
    assert_eq!(
        one.fitness.iter().map(|f| f.to_bits()).collect::<Vec<_>>(),
        two.fitness.iter().map(|f| f.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(one.best, two.best);
    assert_eq!(timeless_population(&one), timeless_population(&two));
    // And another seed gives another run.
    let other = make_ga(12)
        .run(
            &noisy,
            make_ga(12).initial_population(),
            25,
            &thread_pool(2).unwrap(),
            &mut [],
        )
        .unwrap();
    assert_ne!(history_bits(&one.history), history_bits(&other.history));
}

#[test]
fn a_run_resumed_from_a_saved_checkpoint_equals_the_uninterrupted_run() {
    let ga = make_ga(5);
    let pool = thread_pool(2).unwrap();
    let whole = ga
        .run(&noisy, ga.initial_population(), 10, &pool, &mut [])
        .unwrap();
    assert_eq!(whole.generation, 9);

    let first = ga
        .run(&noisy, ga.initial_population(), 4, &pool, &mut [])
        .unwrap();
    assert_eq!((first.generation, first.is_evaluated()), (3, true));
    let dir = temp_dir("resume");
    let path = dir.join("checkpoint.json");
    Checkpoint::new("experiment-a", &ga, first)
        .save(&path)
        .unwrap();
    let loaded = Checkpoint::load(&path, "experiment-a").unwrap();
    assert_eq!(loaded.seed, 5);
    assert_eq!(loaded.params, ga.params);
    let resumed_ga = GeneticAlgorithm::new(loaded.params, ga.bounds.clone(), loaded.seed).unwrap();
    let resumed = resumed_ga
        .run(&noisy, loaded.population, 10, &pool, &mut [])
        .unwrap();

    assert_eq!(timeless_population(&resumed), timeless_population(&whole));
    assert_eq!(history_bits(&resumed.history), history_bits(&whole.history));
    assert_eq!(resumed.best, whole.best);
    std::fs::remove_dir_all(dir).unwrap();
}

/// Stops the run with an error after a given generation, as a crash or Ctrl-C would.
struct Crash(u64);

impl Observer for Crash {
    fn observe(&mut self, _: &Population, stats: &GenerationStats) -> Result<(), EvoError> {
        if stats.generation == self.0 {
            Err(EvoError::Observer("interrupted".into()))
        } else {
            Ok(())
        }
    }
}

#[test]
fn a_run_interrupted_after_a_checkpoint_resumes_exactly() {
    let ga = make_ga(8);
    let pool = thread_pool(2).unwrap();
    let whole = ga
        .run(&noisy, ga.initial_population(), 10, &pool, &mut [])
        .unwrap();

    let dir = temp_dir("interrupted");
    let path = dir.join("checkpoint.json");
    let mut writer = CheckpointWriter::new(&path, "fp".into(), 4);
    let mut crash = Crash(5);
    let e = ga
        .run(
            &noisy,
            ga.initial_population(),
            10,
            &pool,
            &mut [&mut writer, &mut crash],
        )
        .unwrap_err();
    assert_eq!(e.to_string(), "observer: interrupted");
    // The last checkpoint is that of generation 3 (every 4: after generations 3, 7, ...).
    let loaded = Checkpoint::load(&path, "fp").unwrap();
    assert_eq!(loaded.population.generation, 3);
    assert!(loaded.population.is_evaluated());
    let resumed = ga
        .run(&noisy, loaded.population, 10, &pool, &mut [])
        .unwrap();
    assert_eq!(timeless_population(&resumed), timeless_population(&whole));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn non_finite_fitness_is_scored_worst_and_counted() {
    let pool = thread_pool(2).unwrap();
    for selection in [Selection::Tournament, Selection::RouletteWheel] {
        let params = GaParams {
            population: 30,
            selection,
            ..GaParams::default()
        };
        let ga = GeneticAlgorithm::new(params, vec![(-1.0, 1.0); 3], 3).unwrap();
        // Individuals 0, 7, 14, ... give NaN, 5, 10, ... infinities; the rest -sphere.
        let f = |g: &[f64], ctx: &EvalContext| match ctx.individual {
            i if i.is_multiple_of(7) => f64::NAN,
            i if i.is_multiple_of(10) => f64::INFINITY,
            i if i.is_multiple_of(5) => f64::NEG_INFINITY,
            _ => -common::sphere(g),
        };
        let done = ga
            .run(&f, ga.initial_population(), 6, &pool, &mut [])
            .unwrap();
        // Per generation: 0 7 14 21 28 (NaN) and 5 10 15 20 25 (inf): 10 of 30.
        assert_eq!(done.non_finite, 6 * 10);
        assert_eq!(done.evaluations, 6 * 30);
        assert!(done.history.iter().all(|s| s.non_finite == 10));
        assert_eq!(done.fitness[0], f64::MIN);
        assert_eq!(done.fitness[5], f64::MIN);
        assert!(done.fitness[1] > f64::MIN && done.fitness[1] <= 0.0);
        for s in &done.history {
            assert!(s.best <= 0.0 && s.min > -3.0 && s.std.is_finite(), "{s:?}");
        }
        let champion = done.best.as_ref().unwrap();
        assert!(
            champion.fitness.is_finite()
                && !champion.individual.is_multiple_of(5)
                && !champion.individual.is_multiple_of(7)
        );
        // The state still round-trips through a checkpoint.
        let dir = temp_dir(&format!("non-finite-{selection:?}"));
        let path = dir.join("c.json");
        Checkpoint::new("x", &ga, done.clone()).save(&path).unwrap();
        assert_eq!(Checkpoint::load(&path, "x").unwrap().population, done);
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
fn a_fitness_that_is_always_nan_does_not_crash() {
    let ga = make_ga(1);
    let f = |_: &[f64], _: &EvalContext| f64::NAN;
    let done = ga
        .run(
            &f,
            ga.initial_population(),
            3,
            &thread_pool(1).unwrap(),
            &mut [],
        )
        .unwrap();
    assert_eq!(done.non_finite, 120);
    assert_eq!(done.best, None);
    assert!(
        done.history
            .iter()
            .all(|s| s.best == f64::MIN && s.std == 0.0)
    );
}
