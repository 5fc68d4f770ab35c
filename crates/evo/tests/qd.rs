//! The quality-diversity optimisers and novelty search through the executor: the same bits
//! for any thread count and across a resume, archives that fill, keys that are refused.

mod common;

use ares_evo::{
    AnyOptimizer, AnyState, Budget, Cells, Checkpoint, CmaMeParams, CvtMapElitesParams,
    DescribedFitness, DescriptorSpace, EvalContext, EvoError, Executor, FitnessCurveWriter,
    GaParams, GenerationReport, MapElitesParams, NoveltyParams, Observer, Optimizer,
    OptimizerConfig, ParallelEvaluator, Progress, SerialEvaluator, Variation, read_fitness_log,
    restore_history,
};
use ares_rng::Purpose;
use common::{temp_dir, timeless_progress};
use rand::RngExt;

const GENES: usize = 4;

fn space() -> DescriptorSpace {
    DescriptorSpace::new(vec!["x".into(), "y".into()], vec![(-1.0, 1.0), (-1.0, 1.0)])
}

/// Sphere fitness (maximised: at most 0, at least -4) with a little noise from the
/// individual's own stream; descriptor: the first two genes.
/// The toy's value function.
type ToyFn = fn(&[f64], &EvalContext) -> (f64, Vec<f64>);

fn toy() -> DescribedFitness<ToyFn> {
    DescribedFitness::new(space(), toy_value)
}

fn toy_value(g: &[f64], ctx: &EvalContext) -> (f64, Vec<f64>) {
    let noise: f64 = ctx.rng_key(0).stream(Purpose::StartPose).random();
    let f = -g.iter().map(|x| x * x).sum::<f64>() + 1e-3 * noise;
    (f, vec![g[0], g[1]])
}

fn qd_configs() -> Vec<OptimizerConfig> {
    vec![
        OptimizerConfig::MapElites(MapElitesParams {
            cells: Cells::Each(8),
            batch: 20,
            initial: 30,
            qd_offset: -5.0,
            ..MapElitesParams::default()
        }),
        OptimizerConfig::MapElites(MapElitesParams {
            cells: Cells::PerDimension(vec![6, 5]),
            batch: 20,
            initial: 30,
            variation: Variation::Gaussian,
            sigma: 0.1,
            ..MapElitesParams::default()
        }),
        OptimizerConfig::CvtMapElites(CvtMapElitesParams {
            centroids: 30,
            samples: Some(2000),
            batch: 20,
            initial: 30,
            ..CvtMapElitesParams::default()
        }),
        OptimizerConfig::CmaMe(CmaMeParams {
            cells: Cells::Each(8),
            emitters: 3,
            batch: 8,
            ..CmaMeParams::default()
        }),
        OptimizerConfig::NoveltySearch(NoveltyParams {
            population: 20,
            k: 5,
            threshold: 0.05,
            ..NoveltyParams::default()
        }),
        OptimizerConfig::NoveltySearch(NoveltyParams {
            population: 20,
            k: 3,
            archive: ares_evo::ArchivePolicy::Probability,
            archive_probability: 0.2,
            ..NoveltyParams::default()
        }),
    ]
}

fn build(config: &OptimizerConfig, seed: u64) -> AnyOptimizer {
    AnyOptimizer::new_described(config, vec![(-1.0, 1.0); GENES], &space(), seed).unwrap()
}

fn budget(generations: u64) -> Budget {
    Budget {
        generations,
        evaluations: 0,
        cost: 0,
    }
}

#[test]
fn every_qd_optimizer_gives_the_same_bits_on_one_and_two_threads() {
    let f = toy();
    for config in qd_configs() {
        let o = build(&config, 5);
        assert!(o.needs_descriptors());
        let runs: Vec<_> = [1, 2]
            .iter()
            .map(|&threads| {
                let evaluator = ParallelEvaluator::new(threads).unwrap();
                let run = Executor::new(&o, &f, &evaluator, 5);
                run.run(run.initial_state(), budget(15), &mut []).unwrap()
            })
            .collect();
        assert_eq!(runs[0].optimizer, runs[1].optimizer, "{}", config.kind());
        assert_eq!(
            timeless_progress(&runs[0].progress),
            timeless_progress(&runs[1].progress)
        );
        let view = o.archive(&runs[0].optimizer).expect("an archive");
        assert!(!view.is_empty(), "{}", config.kind());
        // Every elite replays to its recorded fitness and descriptor, bit for bit, from its
        // evaluation's context (the toy's noise depends on it).
        for e in &view.elites {
            let ctx = EvalContext::evaluation(5, e.generation, e.individual);
            let (fitness, descriptor) = toy_value(&e.genome, &ctx);
            assert_eq!(fitness.to_bits(), e.fitness.to_bits(), "{}", config.kind());
            assert_eq!(descriptor, e.descriptor);
        }
        assert!(
            view.elites
                .iter()
                .any(|e| e.generation > 0 && e.individual > 0)
        );
        let qd = runs[0].progress.history.last().unwrap().qd.clone().unwrap();
        assert_eq!(qd.archive_size, view.len() as u64);
        // The champion is still by fitness.
        let champion = runs[0].progress.champion.as_ref().unwrap();
        assert!(
            champion.fitness > -1.0,
            "{}: {}",
            config.kind(),
            champion.fitness
        );
        let other = build(&config, 6);
        let run = Executor::new(&other, &f, &SerialEvaluator, 6);
        let different = run.run(run.initial_state(), budget(15), &mut []).unwrap();
        assert_ne!(different.optimizer, runs[0].optimizer, "{}", config.kind());
    }
}

/// Stops the run with an error after a given generation, as a crash or Ctrl-C would.
struct Crash(u64);

impl Observer for Crash {
    fn generation(&mut self, p: &Progress, _: &GenerationReport<'_>) -> Result<(), EvoError> {
        if p.generation == self.0 {
            Err(EvoError::Observer("interrupted".into()))
        } else {
            Ok(())
        }
    }
}

#[test]
fn every_qd_optimizer_resumes_from_its_checkpoint_to_the_same_bits() {
    let f = toy();
    for (n, config) in qd_configs().into_iter().enumerate() {
        let o = build(&config, 9);
        let evaluator = ParallelEvaluator::new(2).unwrap();
        let whole = {
            let run = Executor::new(&o, &f, &evaluator, 9);
            run.run(run.initial_state(), budget(10), &mut []).unwrap()
        };
        let dir = temp_dir(&format!("qd-resume-{n}"));
        let path = dir.join("checkpoint.json");
        let log = dir.join("fitness.jsonl");
        let run = Executor::new(&o, &f, &evaluator, 9).checkpoint_to(&path, "fp", 3);
        let mut curve = FitnessCurveWriter::new(dir.join("fitness.json"), &log);
        run.run(
            run.initial_state(),
            budget(10),
            &mut [&mut curve, &mut Crash(7)],
        )
        .unwrap_err();
        let mut loaded = Checkpoint::load(&path, "fp", &o, 9).unwrap();
        assert_eq!(loaded.state.progress.generation, 6, "{}", config.kind());
        let lines: Vec<String> = std::fs::read_to_string(&log)
            .unwrap()
            .lines()
            .take(6)
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(lines[0].contains("\"archive_size\""), "{}", lines[0]);
        assert_eq!(
            lines[0].contains("\"coverage\""),
            config.kind() != "novelty-search",
            "{}",
            lines[0]
        );
        std::fs::write(&log, lines.concat()).unwrap();
        restore_history(&log, &mut loaded.state.progress).unwrap();
        let mut curve = FitnessCurveWriter::new(dir.join("fitness.json"), &log);
        let resumed = run
            .run(loaded.state, budget(10), &mut [&mut curve])
            .unwrap();
        assert_eq!(resumed.optimizer, whole.optimizer, "{}", config.kind());
        assert_eq!(
            timeless_progress(&resumed.progress),
            timeless_progress(&whole.progress)
        );
        // The log reads back with its QD figures.
        let history = read_fitness_log(&log).unwrap();
        assert_eq!(history.len(), 10);
        assert_eq!(history[9].qd, whole.progress.history[9].qd);
        // A JSON round trip of the full state gives it back exactly.
        let text = serde_json::to_string(&resumed.optimizer).unwrap();
        let back: AnyState = serde_json::from_str(&text).unwrap();
        assert_eq!(back, resumed.optimizer);
        assert!(o.check_state(&back).is_ok());
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
fn map_elites_coverage_and_qd_score_grow_on_the_toy_problem() {
    let f = toy();
    let config = &qd_configs()[0];
    let o = build(config, 1);
    let run = Executor::new(&o, &f, &SerialEvaluator, 1);
    let done = run.run(run.initial_state(), budget(40), &mut []).unwrap();
    let qd: Vec<_> = done
        .progress
        .history
        .iter()
        .map(|s| s.qd.clone().unwrap())
        .collect();
    // 30 uniform genomes fill at most 30 of the 64 cells; 40 generations fill nearly all.
    let first = qd[0].coverage.unwrap();
    let last = qd[39].coverage.unwrap();
    assert!(first <= 30.0 / 64.0, "{first}");
    assert!(last >= 0.95, "{last}");
    // With the offset below every fitness, the QD-score never falls.
    for w in qd.windows(2) {
        assert!(w[1].qd_score >= w[0].qd_score, "{:?}", w);
    }
    assert_eq!(qd[39].qd_offset, -5.0);
    let view = o.archive(&done.optimizer).unwrap();
    assert_eq!(view.cells, 64);
    assert_eq!(view.grid, vec![8, 8]);
    assert_eq!(view.coverage(), Some(last));
    assert!((view.qd_score(-5.0) - qd[39].qd_score).abs() < 1e-9);
    // Each elite sits in the cell of its descriptor, and the best elite is near the optimum.
    for e in &view.elites {
        let (i, j) = (e.cell / 8, e.cell % 8);
        assert_eq!(
            i,
            (((e.descriptor[0] + 1.0) / 2.0 * 8.0).floor() as usize).min(7)
        );
        assert_eq!(
            j,
            (((e.descriptor[1] + 1.0) / 2.0 * 8.0).floor() as usize).min(7)
        );
    }
    assert!(
        view.best().unwrap().fitness > -0.3,
        "{}",
        view.best().unwrap().fitness
    );
}

#[test]
fn cma_me_fills_the_archive_and_improves_its_elites() {
    let f = toy();
    let config = &qd_configs()[3];
    let o = build(config, 2);
    let run = Executor::new(&o, &f, &SerialEvaluator, 2);
    let done = run.run(run.initial_state(), budget(60), &mut []).unwrap();
    let h = &done.progress.history;
    let early = h[0].qd.clone().unwrap();
    let late = h[59].qd.clone().unwrap();
    assert!(early.archive_size < late.archive_size, "{early:?} {late:?}");
    assert!(late.coverage.unwrap() >= 0.6, "{late:?}");
    assert_eq!(done.progress.evaluations, 60 * 24);
}

#[test]
fn novelty_search_grows_its_archive_and_spreads_its_behaviours() {
    let f = toy();
    let config = &qd_configs()[4];
    let o = build(config, 3);
    let run = Executor::new(&o, &f, &SerialEvaluator, 3);
    let done = run.run(run.initial_state(), budget(30), &mut []).unwrap();
    let sizes: Vec<u64> = done
        .progress
        .history
        .iter()
        .map(|s| s.qd.as_ref().unwrap().archive_size)
        .collect();
    assert!(sizes.windows(2).all(|w| w[1] >= w[0]));
    assert!(sizes[29] >= 20, "{sizes:?}");
    let view = o.archive(&done.optimizer).unwrap();
    assert_eq!(view.coverage(), None);
    // The archive's behaviours reach into every quadrant of the descriptor space.
    for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        assert!(
            view.elites
                .iter()
                .any(|e| e.descriptor[0] * sx > 0.3 && e.descriptor[1] * sy > 0.3),
            "no behaviour in quadrant ({sx}, {sy})"
        );
    }
}

#[test]
fn cvt_centroids_are_seeded_and_reload_to_the_same_run() {
    let f = toy();
    let config = &qd_configs()[2];
    let o = build(config, 4);
    let centroids = o.centroids().unwrap().to_vec();
    assert_eq!(centroids.len(), 30);
    assert_eq!(build(config, 4).centroids().unwrap(), &centroids[..]);
    assert_ne!(build(config, 5).centroids().unwrap(), &centroids[..]);
    for c in &centroids {
        assert!(c.iter().all(|x| (-1.0..=1.0).contains(x)), "{c:?}");
    }
    // Lloyd's iterations spread the centroids: none is much nearer its nearest neighbour
    // than a uniform sample's would be (for 30 centroids in a 2 x 2 box: about 0.36 apart).
    let nearest = |i: usize| {
        centroids
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, c)| {
                ((c[0] - centroids[i][0]).powi(2) + (c[1] - centroids[i][1]).powi(2)).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let min = (0..30).map(nearest).fold(f64::INFINITY, f64::min);
    assert!(min > 0.15, "{min}");
    let reloaded = AnyOptimizer::with_centroids(
        config,
        vec![(-1.0, 1.0); GENES],
        &space(),
        4,
        centroids.clone(),
    )
    .unwrap();
    let a = Executor::new(&o, &f, &SerialEvaluator, 4);
    let b = Executor::new(&reloaded, &f, &SerialEvaluator, 4);
    let ra = a.run(a.initial_state(), budget(5), &mut []).unwrap();
    let rb = b.run(b.initial_state(), budget(5), &mut []).unwrap();
    assert_eq!(ra.optimizer, rb.optimizer);
    let view = o.archive(&ra.optimizer).unwrap();
    assert_eq!((view.cells, view.centroids.len()), (30, 30));
    let e = AnyOptimizer::with_centroids(
        config,
        vec![(-1.0, 1.0); GENES],
        &space(),
        4,
        centroids[..29].to_vec(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("optimizer.centroids = 30"), "{e}");
}

fn refused(json: &str, genome_len: usize, space: &DescriptorSpace) -> String {
    let config: OptimizerConfig = match serde_json::from_str(json) {
        Ok(c) => c,
        Err(e) => return e.to_string(),
    };
    config
        .check_described(genome_len, space)
        .expect_err(json)
        .to_string()
}

#[test]
fn bad_keys_and_values_are_refused_with_their_key() {
    let s = space();
    for (json, expected) in [
        (
            r#"{"kind": "map-elites", "population": 10}"#,
            "unknown field `population`",
        ),
        (
            r#"{"kind": "map-elites", "cells": 0}"#,
            "optimizer.cells = 0",
        ),
        (
            r#"{"kind": "map-elites", "cells": [4, 5, 6]}"#,
            "optimizer.cells = [4, 5, 6]: a list needs one count per descriptor dimension (2",
        ),
        (
            r#"{"kind": "map-elites", "cells": [4, 0]}"#,
            "optimizer.cells = [4, 0]: every count",
        ),
        (
            r#"{"kind": "map-elites", "cells": 100000}"#,
            "at most 10000000 cells",
        ),
        (
            r#"{"kind": "map-elites", "batch": 0}"#,
            "optimizer.batch = 0: must be from 1",
        ),
        (
            r#"{"kind": "map-elites", "initial": 0}"#,
            "optimizer.initial = 0",
        ),
        (
            r#"{"kind": "map-elites", "sigma": -1.0}"#,
            "optimizer.sigma = -1: must be a finite number above 0",
        ),
        (
            r#"{"kind": "map-elites", "line_sigma": -0.1}"#,
            "optimizer.line_sigma = -0.1",
        ),
        (
            r#"{"kind": "map-elites", "variation": "cauchy"}"#,
            "unknown variant `cauchy`",
        ),
        (
            r#"{"kind": "cvt-map-elites", "centroids": 0}"#,
            "optimizer.centroids = 0",
        ),
        (
            r#"{"kind": "cvt-map-elites", "centroids": 50, "samples": 10}"#,
            "optimizer.samples = 10: must be from 50",
        ),
        (
            r#"{"kind": "cvt-map-elites", "cells": 5}"#,
            "unknown field `cells`",
        ),
        (
            r#"{"kind": "cma-me", "emitters": 0}"#,
            "optimizer.emitters = 0",
        ),
        (
            r#"{"kind": "cma-me", "batch": 1}"#,
            "optimizer.batch = 1: must be from 2",
        ),
        (r#"{"kind": "cma-me", "sigma": 0.0}"#, "optimizer.sigma = 0"),
        (
            r#"{"kind": "cma-me", "restarts": "ipop"}"#,
            "unknown field `restarts`",
        ),
        (r#"{"kind": "novelty-search", "k": 0}"#, "optimizer.k = 0"),
        (
            r#"{"kind": "novelty-search", "threshold": 0.0}"#,
            "optimizer.threshold = 0",
        ),
        (
            r#"{"kind": "novelty-search", "threshold_min": 0.5}"#,
            "optimizer.threshold_min = 0.5",
        ),
        (
            r#"{"kind": "novelty-search", "threshold_lower": 1.5}"#,
            "optimizer.threshold_lower = 1.5",
        ),
        (
            r#"{"kind": "novelty-search", "archive": "all"}"#,
            "unknown variant `all`",
        ),
        (
            r#"{"kind": "novelty-search", "archive_probability": 2.0}"#,
            "optimizer.archive_probability = 2",
        ),
        (
            r#"{"kind": "novelty-search", "population": 1}"#,
            "optimizer.population = 1",
        ),
        (
            r#"{"kind": "novelty-search", "elites": 100}"#,
            "optimizer.elites = 100",
        ),
        (
            r#"{"kind": "novelty-search", "sigma": 0.1}"#,
            "unknown field `sigma`",
        ),
    ] {
        let e = refused(json, GENES, &s);
        assert!(e.contains(expected), "{json}: {e}");
    }
    // Every descriptor kind refuses a function without descriptor, naming the kind.
    for config in qd_configs() {
        let e = config
            .check_described(GENES, &DescriptorSpace::default())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("task.descriptor = none"), "{e}");
        assert!(e.contains(config.kind()), "{e}");
        let e = AnyOptimizer::new(&config, vec![(-1.0, 1.0); GENES], 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs a behaviour descriptor"), "{e}");
        let bad = DescriptorSpace::new(vec!["x".into()], vec![(1.0, -1.0)]);
        let e = config.check_described(GENES, &bad).unwrap_err().to_string();
        assert!(e.starts_with("task.descriptor = x in (1, -1)"), "{e}");
    }
    // A full archive must fit in memory: 1000 x 1000 cells of 1000 genes is 8 GB.
    let e = refused(r#"{"kind": "map-elites", "cells": 1000}"#, 1000, &s);
    assert!(
        e.starts_with("optimizer.cells = 1000000: a full archive"),
        "{e}"
    );
    let fits: OptimizerConfig =
        serde_json::from_str(r#"{"kind": "map-elites", "cells": 1000}"#).unwrap();
    assert!(fits.check_described(10, &s).is_ok());
    // The other kinds ignore the space.
    let ga = OptimizerConfig::Ga(GaParams::default());
    assert!(
        ga.check_described(GENES, &DescriptorSpace::default())
            .is_ok()
    );
    assert!(!ga.needs_descriptors());
}

#[test]
fn runs_without_descriptors_write_no_qd_figures() {
    let o = AnyOptimizer::new(
        &OptimizerConfig::Ga(GaParams {
            population: 10,
            ..GaParams::default()
        }),
        vec![(-1.0, 1.0); GENES],
        1,
    )
    .unwrap();
    assert!(!o.needs_descriptors() && o.archive(&o.init()).is_none());
    let f = |g: &[f64], _: &EvalContext| -g[0] * g[0];
    let run = Executor::new(&o, &f, &SerialEvaluator, 1);
    let done = run.run(run.initial_state(), budget(2), &mut []).unwrap();
    let line = serde_json::to_string(&done.progress.history[1]).unwrap();
    assert!(!line.contains("qd") && !line.contains("archive"), "{line}");
    assert!(done.progress.history[1].qd.is_none());
}
