//! The executor: results depend on the seed only, not on threads or on resuming, for every
//! optimiser; checkpoints are exact and refuse what is not theirs; misbehaving fitness
//! functions do not break a run.

mod common;

use std::path::Path;

use ares_evo::{
    AnyOptimizer, Budget, ChampionPolicy, Checkpoint, EvalContext, EvalPurpose, EvoError, Executor,
    FitnessCurveWriter, GaParams, GenerationReport, Observer, OptimizerConfig, ParallelEvaluator,
    Progress, RunState, Selection, SerialEvaluator, read_fitness_log, restore_history,
};
use common::{every_optimizer, noisy, sphere, temp_dir, timeless_progress};

const BOUNDS: [(f64, f64); 6] = [(-5.12, 5.12); 6];

fn budget(generations: u64) -> Budget {
    Budget {
        generations,
        evaluations: 0,
        cost: 0,
    }
}

fn optimizer(config: &OptimizerConfig, seed: u64) -> AnyOptimizer {
    AnyOptimizer::new(config, BOUNDS.to_vec(), seed).unwrap()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn every_optimizer_gives_the_same_bits_on_one_and_two_threads() {
    for config in every_optimizer() {
        let o = optimizer(&config, 11);
        let runs: Vec<_> = [1, 2]
            .iter()
            .map(|&threads| {
                let evaluator = ParallelEvaluator::new(threads).unwrap();
                let run = Executor::new(&o, &noisy, &evaluator, 11)
                    .champion_policy(ChampionPolicy::Retest { candidates: 2 });
                run.run(run.initial_state(), budget(20), &mut []).unwrap()
            })
            .collect();
        assert_eq!(runs[0].optimizer, runs[1].optimizer, "{}", config.kind());
        assert_eq!(
            timeless_progress(&runs[0].progress),
            timeless_progress(&runs[1].progress)
        );
        assert!(runs[0].progress.champion.is_some());
        let other = optimizer(&config, 12);
        let run = Executor::new(&other, &noisy, &SerialEvaluator, 12);
        let different = run.run(run.initial_state(), budget(20), &mut []).unwrap();
        assert_ne!(
            timeless_progress(&different.progress).history,
            timeless_progress(&runs[0].progress).history
        );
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
fn every_optimizer_resumes_from_its_checkpoint_to_the_same_bits() {
    for config in every_optimizer() {
        let o = optimizer(&config, 8);
        let evaluator = ParallelEvaluator::new(2).unwrap();
        let policy = ChampionPolicy::Retest { candidates: 1 };
        let whole = {
            let run = Executor::new(&o, &noisy, &evaluator, 8).champion_policy(policy);
            run.run(run.initial_state(), budget(12), &mut []).unwrap()
        };
        let dir = temp_dir(&format!("resume-{}", config.kind()));
        let path = dir.join("checkpoint.json");
        let run = Executor::new(&o, &noisy, &evaluator, 8)
            .champion_policy(policy)
            .checkpoint_to(&path, "fp", 4);
        let log = dir.join("fitness.jsonl");
        let mut curve = FitnessCurveWriter::new(dir.join("fitness.json"), &log);
        let e = run
            .run(
                run.initial_state(),
                budget(12),
                &mut [&mut curve, &mut Crash(6)],
            )
            .unwrap_err();
        assert_eq!(e.to_string(), "observer: interrupted");
        // Checkpoints: before generation 0, then after generations 4, 8, ...: the last is 4.
        let mut loaded = Checkpoint::load(&path, "fp", &o, 8).unwrap();
        assert_eq!(loaded.state.progress.generation, 4);
        assert_eq!(loaded.kind, config.kind());
        // The checkpoint holds the state only; the history comes back from the log, which
        // ran two generations ahead of the checkpoint (every 4th only): refused.
        assert!(loaded.state.progress.history.is_empty());
        let e = restore_history(&log, &mut loaded.state.progress).unwrap_err();
        assert!(e.to_string().contains("6 generations"), "{e}");
        let lines: Vec<String> = std::fs::read_to_string(&log)
            .unwrap()
            .lines()
            .take(5)
            .map(|l| format!("{l}\n"))
            .collect();
        std::fs::write(&log, lines.concat()).unwrap();
        restore_history(&log, &mut loaded.state.progress).unwrap();
        assert_eq!(loaded.state.progress.history.len(), 4);
        let mut curve = FitnessCurveWriter::new(dir.join("fitness.json"), &log);
        let resumed = run
            .run(loaded.state, budget(12), &mut [&mut curve])
            .unwrap();
        assert_eq!(resumed.optimizer, whole.optimizer, "{}", config.kind());
        assert_eq!(
            timeless_progress(&resumed.progress),
            timeless_progress(&whole.progress)
        );
        // The final checkpoint is the final state, exactly.
        let mut last = Checkpoint::load(&path, "fp", &o, 8).unwrap();
        restore_history(&log, &mut last.state.progress).unwrap();
        assert_eq!(last.state, resumed);
        assert_eq!(
            entries(&dir),
            vec!["checkpoint.json", "fitness.json", "fitness.jsonl"]
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
fn a_checkpoint_of_another_experiment_seed_version_or_kind_is_refused() {
    let config = &every_optimizer()[0];
    let o = optimizer(config, 3);
    let dir = temp_dir("refused");
    let path = dir.join("c.json");
    let run = Executor::new(&o, &noisy, &SerialEvaluator, 3).checkpoint_to(&path, "fp", 1);
    run.run(run.initial_state(), budget(2), &mut []).unwrap();
    let e = Checkpoint::load(&path, "other", &o, 3).unwrap_err();
    assert!(matches!(e, EvoError::ForeignCheckpoint { .. }), "{e:?}");
    let e = Checkpoint::load(&path, "fp", &o, 4)
        .unwrap_err()
        .to_string();
    assert!(e.contains("seed 3") && e.contains("c.json"), "{e}");
    let text = std::fs::read_to_string(&path).unwrap();
    let edit = |from: &str, to: &str| {
        let bad = dir.join("bad.json");
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        Checkpoint::load(&bad, "fp", &o, 3).unwrap_err().to_string()
    };
    let e = edit(env!("CARGO_PKG_VERSION"), "9.9.9");
    assert!(e.contains("written by ares 9.9.9"), "{e}");
    let e = edit("ares-checkpoint-3", "ares-checkpoint-1");
    assert!(e.contains("format"), "{e}");
    let e = edit("ares-checkpoint-3", "ares-checkpoint-2");
    assert!(e.contains("the history in a log"), "{e}");
    let e = edit("\"generation\":2", "\"generation\":0");
    assert!(e.contains("0 generations completed with"), "{e}");
    let e = Checkpoint::load(&dir.join("missing.json"), "fp", &o, 3).unwrap_err();
    assert!(matches!(e, EvoError::Io(_)) && e.to_string().contains("missing.json"));
    std::fs::write(dir.join("junk.json"), "{ not json").unwrap();
    let e = Checkpoint::load(&dir.join("junk.json"), "fp", &o, 3).unwrap_err();
    assert!(matches!(e, EvoError::CorruptCheckpoint { .. }), "{e:?}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_curve_writer_appends_a_log_and_writes_the_history_atomically() {
    let o = optimizer(&every_optimizer()[0], 4);
    let dir = temp_dir("curve");
    let mut curve = FitnessCurveWriter::new(dir.join("curve.json"), dir.join("curve.jsonl"));
    let run = Executor::new(&o, &noisy, &SerialEvaluator, 4);
    let done = run
        .run(run.initial_state(), budget(5), &mut [&mut curve])
        .unwrap();
    let written: Vec<ares_evo::GenerationStats> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("curve.json")).unwrap()).unwrap();
    assert_eq!(written, done.progress.history);
    assert_eq!(read_fitness_log(&dir.join("curve.jsonl")).unwrap(), written);
    assert_eq!(entries(&dir), vec!["curve.json", "curve.jsonl"]);
    // A partial last line (a kill in the middle of an append) is left out.
    let mut text = std::fs::read_to_string(dir.join("curve.jsonl")).unwrap();
    text.push_str("{\"generation\":5,\"be");
    std::fs::write(dir.join("curve.jsonl"), &text).unwrap();
    assert_eq!(read_fitness_log(&dir.join("curve.jsonl")).unwrap().len(), 5);
    let mut failing = FitnessCurveWriter::new(
        dir.join("no/such/folder/curve.json"),
        dir.join("no/such/folder/curve.jsonl"),
    );
    let e = run
        .run(run.initial_state(), budget(5), &mut [&mut failing])
        .unwrap_err();
    assert!(e.to_string().contains("curve.json"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_retest_policy_chooses_on_the_selection_trials() {
    // Evaluation favours gene 0, the selection trials gene 1: the champion is the candidate
    // best on gene 1 among each generation's top 5 by gene 0.
    let f = |g: &[f64], ctx: &EvalContext| match ctx.purpose {
        EvalPurpose::Evaluation => g[0],
        EvalPurpose::Selection | EvalPurpose::Measurement => g[1],
    };
    let o = optimizer(&every_optimizer()[0], 2);
    let run = Executor::new(&o, &f, &SerialEvaluator, 2)
        .champion_policy(ChampionPolicy::Retest { candidates: 5 });
    let done = run.run(run.initial_state(), budget(1), &mut []).unwrap();
    let p = &done.progress;
    let champion = p.champion.as_ref().unwrap();
    assert_eq!(champion.selection_fitness, Some(champion.genome[1]));
    assert_eq!(champion.fitness, champion.genome[0]);
    assert_eq!(p.retests, 5);
    assert!(p.best.as_ref().unwrap().fitness >= champion.fitness);
    let RunState { optimizer: _, .. } = done;
}

#[test]
fn non_finite_fitness_is_scored_worst_and_counted() {
    for selection in [Selection::Tournament, Selection::RouletteWheel] {
        let config = OptimizerConfig::Ga(GaParams {
            population: 30,
            selection,
            ..GaParams::default()
        });
        let o = AnyOptimizer::new(&config, vec![(-1.0, 1.0); 3], 3).unwrap();
        // Individuals 0, 7, 14, ... give NaN, 5, 10, ... infinities; the rest -sphere.
        let f = |g: &[f64], ctx: &EvalContext| match ctx.individual {
            i if i.is_multiple_of(7) => f64::NAN,
            i if i.is_multiple_of(10) => f64::INFINITY,
            i if i.is_multiple_of(5) => f64::NEG_INFINITY,
            _ => -sphere(g),
        };
        let dir = temp_dir(&format!("non-finite-{selection:?}"));
        let path = dir.join("c.json");
        let evaluator = ParallelEvaluator::new(2).unwrap();
        let run = Executor::new(&o, &f, &evaluator, 3).checkpoint_to(&path, "x", 1);
        let done = run.run(run.initial_state(), budget(6), &mut []).unwrap();
        let p = &done.progress;
        assert_eq!((p.non_finite, p.evaluations), (60, 180));
        assert!(p.history.iter().all(|s| s.non_finite == 10));
        for s in &p.history {
            assert!(s.best <= 0.0 && s.min > -3.0 && s.std.is_finite(), "{s:?}");
        }
        let best = p.best.as_ref().unwrap();
        assert!(!best.individual.is_multiple_of(5) && !best.individual.is_multiple_of(7));
        // The checkpoint is the state, the history aside (the fitness log's).
        let loaded = Checkpoint::load(&path, "x", &o, 3).unwrap().state;
        let mut state_only = done.clone();
        state_only.progress.history.clear();
        assert_eq!(loaded, state_only);
        std::fs::remove_dir_all(dir).unwrap();
    }
    let o = optimizer(&every_optimizer()[0], 1);
    let nan = |_: &[f64], _: &EvalContext| f64::NAN;
    let run = Executor::new(&o, &nan, &SerialEvaluator, 1)
        .champion_policy(ChampionPolicy::Retest { candidates: 3 });
    let done = run.run(run.initial_state(), budget(3), &mut []).unwrap();
    assert_eq!(done.progress.non_finite, 120);
    assert_eq!(
        (done.progress.best.as_ref(), done.progress.champion.as_ref()),
        (None, None)
    );
}
