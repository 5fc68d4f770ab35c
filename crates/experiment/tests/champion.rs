//! Champion files: written by `ChampionWriter`, read back by `ChampionFile::load`, replayed bit
//! for bit, and refused (naming the file) when they are of another format or version, embed an
//! experiment that does not check, or hold a genome of the wrong length.

use ares_evo::{
    Champion, ChampionPolicy, EvalContext, EvalPurpose, FitnessFunction, GenerationReport,
    GenerationStats, Observer, Progress,
};
use ares_experiment::{CHAMPION_FORMAT, ChampionFile, ChampionWriter, Experiment, ExperimentError};
use serde_json::Value;
use std::path::{Path, PathBuf};

const SRC: &str = r#"
name = "champion"
seed = 21
[simulation]
steps = 150
[noise]
ir = 0.03
[brain]
hidden = [2]
[task]
trials = 2
# The champion is the best evaluation ever (no selection set); see `selection_set_*` below.
selection_trials = 0
[optimizer]
kind = "ga"
population = 4
generations = 3
tournament_size = 2
"#;

fn experiment() -> Experiment {
    from_toml(SRC)
}

fn from_toml(src: &str) -> Experiment {
    Experiment::from_toml(src, Path::new("champion.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// A fresh folder for one test's files.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "ares-experiment-champion-{}-{test}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn genome(e: &Experiment, salt: usize) -> Vec<f64> {
    (0..e.spec().genome_len())
        .map(|i| ((i * 7 + salt * 3) % 11) as f64 * 0.4 - 2.0)
        .collect()
}

/// Generation 2's genomes and fitness (by `evaluate_network` on its trials), and the progress
/// of a run whose champion is individual 1 of it.
fn population(e: &Experiment) -> (Vec<Vec<f64>>, Vec<f64>, Progress) {
    let genomes: Vec<Vec<f64>> = (0..4).map(|s| genome(e, s)).collect();
    let fitness: Vec<f64> = genomes
        .iter()
        .map(|g| {
            let mut n = e.spec().decode(g).unwrap();
            e.evaluate_network(&mut n, 2).0
        })
        .collect();
    let champion = Champion {
        genome: genomes[1].clone(),
        fitness: fitness[1],
        generation: 2,
        individual: 1,
        selection_fitness: None,
        measured_fitness: None,
    };
    let progress = Progress {
        generation: 3,
        evaluations: 12,
        best: Some(champion.clone()),
        champion: Some(champion),
        ..Progress::default()
    };
    (genomes, fitness, progress)
}

fn champion_json(e: &Experiment) -> Value {
    let (_, _, p) = population(e);
    let champion = ChampionFile::of(e, p.champion.as_ref().unwrap()).expect("a champion");
    serde_json::to_value(&champion).unwrap()
}

fn write(path: &Path, value: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(value).unwrap()).unwrap();
}

/// Loads `path`, expecting a champion-file error that names the file; returns its message.
fn refused(path: &Path) -> String {
    let err = ChampionFile::load(path).expect_err("should be refused");
    let text = err.to_string();
    match &err {
        ExperimentError::Champion { file, .. } => assert_eq!(file, path, "{text}"),
        other => panic!("expected a champion error, got {other:?}"),
    }
    assert!(
        text.starts_with(&path.display().to_string()),
        "{text:?} should name {}",
        path.display()
    );
    text
}

#[test]
fn the_champion_holds_the_best_individual_and_its_run() {
    let e = experiment();
    let (_, _, p) = population(&e);
    let best = p.champion.clone().unwrap();
    let c = ChampionFile::of(&e, &best).unwrap();
    assert_eq!(c.format, CHAMPION_FORMAT);
    assert_eq!(c.ares_version, env!("CARGO_PKG_VERSION"));
    assert_eq!(&c.experiment, e.config());
    assert_eq!(c.seed, 21);
    assert_eq!(c.generation, 2);
    assert_eq!(c.individual, 1);
    assert_eq!(c.genome, best.genome);
    assert_eq!(c.fitness.to_bits(), best.fitness.to_bits());
    assert_eq!(c.network.genome(), best.genome.as_slice());
    assert_eq!(c.trials.len(), 2);
    assert_eq!((c.selection_fitness, c.selection_trials), (None, 0));
    assert_eq!(e.combine(&c.trials).to_bits(), c.fitness.to_bits());
}

#[test]
fn a_written_champion_loads_and_replays_bit_for_bit() {
    let e = experiment();
    let dir = scratch("roundtrip");
    let path = dir.join("champion.json");
    let (_, _, p) = population(&e);
    let written = ChampionFile::of(&e, p.champion.as_ref().unwrap()).unwrap();
    std::fs::write(&path, serde_json::to_string_pretty(&written).unwrap()).unwrap();

    let (champion, replay) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(champion.genome, written.genome);
    assert!(
        champion
            .genome
            .iter()
            .zip(&written.genome)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    assert_eq!(champion.fitness.to_bits(), written.fitness.to_bits());
    assert_eq!(champion.trials, written.trials);
    assert_eq!(champion.generation, 2);
    assert_eq!(replay.config(), e.config());
    assert_eq!(replay.fingerprint(), e.fingerprint());

    // Replaying the genome on the champion's generation gives its fitness exactly.
    let mut network = replay.spec().decode(&champion.genome).unwrap();
    let (fitness, trials) = replay.evaluate_network(&mut network, champion.generation);
    assert_eq!(fitness.to_bits(), champion.fitness.to_bits());
    assert_eq!(trials, champion.trials);
    // So does the stored network.
    let mut stored = champion.network.clone();
    let (fitness, _) = replay.evaluate_network(&mut stored, champion.generation);
    assert_eq!(fitness.to_bits(), champion.fitness.to_bits());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn another_format_is_refused() {
    let e = experiment();
    let dir = scratch("format");
    let path = dir.join("champion.json");
    let mut v = champion_json(&e);
    v["format"] = "ares-champion-0".into();
    write(&path, &v);
    let text = refused(&path);
    assert!(text.contains("ares-champion-0"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn another_ares_version_is_refused() {
    let e = experiment();
    let dir = scratch("version");
    let path = dir.join("champion.json");
    let mut v = champion_json(&e);
    v["ares_version"] = "0.0.0-elsewhere".into();
    write(&path, &v);
    let text = refused(&path);
    assert!(text.contains("0.0.0-elsewhere"), "{text}");
    assert!(text.contains(env!("CARGO_PKG_VERSION")), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_broken_embedded_experiment_is_refused() {
    let e = experiment();
    let dir = scratch("experiment");
    let path = dir.join("champion.json");
    let mut v = champion_json(&e);
    v["experiment"]["optimizer"]["population"] = 1.into();
    write(&path, &v);
    let text = refused(&path);
    assert!(text.contains("embedded experiment"), "{text}");
    assert!(text.contains("optimizer.population"), "{text}");

    // An unknown key in the embedded experiment is not a champion file at all.
    let mut v = champion_json(&e);
    v["experiment"]["task"]["trails"] = 3.into();
    write(&path, &v);
    let text = refused(&path);
    assert!(text.contains("trails"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_genome_of_the_wrong_length_is_refused() {
    let e = experiment();
    let dir = scratch("genome");
    let path = dir.join("champion.json");
    let mut v = champion_json(&e);
    v["genome"].as_array_mut().unwrap().pop();
    write(&path, &v);
    let text = refused(&path);
    let len = e.spec().genome_len();
    assert!(text.contains(&format!("{} genes", len - 1)), "{text}");
    assert!(text.contains(&len.to_string()), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_that_is_not_a_champion_is_refused() {
    let dir = scratch("garbage");
    let path = dir.join("champion.json");
    std::fs::write(&path, "{\"format\": 3}").unwrap();
    let text = refused(&path);
    assert!(text.contains("not an ares champion file"), "{text}");
    let missing = dir.join("missing.json");
    let err = ChampionFile::load(&missing).unwrap_err();
    assert!(matches!(err, ExperimentError::Read { .. }), "{err:?}");
    assert!(err.to_string().contains("missing.json"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn report(stats: &GenerationStats, champion_changed: bool) -> GenerationReport<'_> {
    GenerationReport {
        stats,
        champion_changed,
        kind: "ga",
    }
}

#[test]
fn the_writer_writes_when_the_champion_changes_and_when_a_session_starts() {
    let e = experiment();
    let dir = scratch("writer");
    let path = dir.join("champion.json");
    let mut writer = ChampionWriter::new(path.clone(), &e);
    let (genomes, fitness, mut p) = population(&e);
    let stats = GenerationStats::from_fitness(2, &fitness, 0, 12, 0.0);

    // Nothing to write without a champion.
    writer.start(&Progress::default(), 3).unwrap();
    writer
        .generation(&Progress::default(), &report(&stats, false))
        .unwrap();
    assert!(!path.exists());

    writer.generation(&p, &report(&stats, true)).unwrap();
    let (first, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(first.individual, 1);
    assert_eq!(first.fitness.to_bits(), fitness[1].to_bits());

    // An unchanged champion is not rewritten; a new one is.
    std::fs::remove_file(&path).unwrap();
    writer.generation(&p, &report(&stats, false)).unwrap();
    assert!(!path.exists());
    p.champion = Some(Champion {
        genome: genomes[3].clone(),
        fitness: fitness[3],
        generation: 2,
        individual: 3,
        selection_fitness: Some(0.25),
        measured_fitness: None,
    });
    writer.generation(&p, &report(&stats, true)).unwrap();
    let (second, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(
        (second.individual, second.genome.clone()),
        (3, genomes[3].clone())
    );
    assert_eq!(second.selection_fitness, Some(0.25));

    // A resumed session rewrites the champion it starts with (its experiment may have grown).
    std::fs::remove_file(&path).unwrap();
    writer.start(&p, 5).unwrap();
    let (third, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(third.individual, 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_selection_set_is_fixed_and_evaluated_as_the_executor_asks() {
    let e = from_toml(&SRC.replace("selection_trials = 0", "selection_trials = 3"));
    assert_eq!(
        e.champion_policy(),
        ChampionPolicy::Retest { candidates: 1 }
    );
    assert_eq!(
        experiment().champion_policy(),
        ChampionPolicy::BestEvaluation
    );
    // The fittest of a few genomes on the selection set.
    let score = |g: &Vec<f64>| {
        let n = e.spec().decode(g).unwrap();
        e.selection_fitness(&n, &ares_evo::SerialEvaluator)
    };
    let g = (0..6)
        .map(|salt| genome(&e, salt))
        .max_by(|a, b| score(a).total_cmp(&score(b)))
        .unwrap();
    let n = e.spec().decode(&g).unwrap();
    let direct = score(&g);
    let parallel = e.selection_fitness(&n, &ares_evo::ParallelEvaluator::new(2).unwrap());
    assert_eq!(direct.to_bits(), parallel.to_bits());
    // The executor's re-test: the same value whatever the generation or individual.
    for (generation, individual) in [(0, 0), (7, 3)] {
        let ctx = EvalContext {
            purpose: EvalPurpose::Selection,
            ..EvalContext::evaluation(21, generation, individual)
        };
        assert_eq!(e.evaluate(&g, &ctx).to_bits(), direct.to_bits());
    }
    // A motionless robot scores 0 there; this one moves.
    let zero = vec![0.0; e.spec().genome_len()];
    let still = e.spec().decode(&zero).unwrap();
    assert_eq!(e.selection_fitness(&still, &ares_evo::SerialEvaluator), 0.0);
    assert!(direct > 0.0, "{direct}");
    // The champion file says how many trials its selection fitness rests on.
    let c = ChampionFile::of(
        &e,
        &Champion {
            genome: g.clone(),
            fitness: 0.1,
            generation: 2,
            individual: 1,
            selection_fitness: Some(direct),
            measured_fitness: None,
        },
    )
    .unwrap();
    assert_eq!(c.selection_trials, 3);
}

#[test]
fn the_executors_measurement_is_the_experiments_measured_fitness() {
    let e = experiment();
    let c = e.config();
    assert!(e.measure_champion());
    let optimizer = ares_evo::AnyOptimizer::new(&c.optimizer, e.spec().bounds(), c.seed).unwrap();
    let run = ares_evo::Executor::new(&optimizer, &e, &ares_evo::SerialEvaluator, c.seed)
        .champion_policy(e.champion_policy())
        .measure_champion(true);
    let budget = ares_evo::Budget {
        generations: 2,
        evaluations: 0,
        cost: 0,
    };
    let done = run.run(run.initial_state(), budget, &mut []).unwrap();
    let champion = done.progress.champion.unwrap();
    let network = e.spec().decode(&champion.genome).unwrap();
    let expected = e
        .measured_fitness(&network, &ares_evo::SerialEvaluator)
        .unwrap();
    assert_eq!(
        champion.measured_fitness.map(f64::to_bits),
        Some(expected.to_bits())
    );
}
