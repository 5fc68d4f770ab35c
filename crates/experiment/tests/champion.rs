//! Champion files: written by `ChampionWriter`, read back by `ChampionFile::load`, replayed bit
//! for bit, and refused (naming the file) when they are of another format or version, embed an
//! experiment that does not check, or hold a genome of the wrong length.

use ares_evo::{Champion, GenerationStats, Observer, Population};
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
[ga]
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

/// A small evaluated population of generation 2 whose best is individual 1, with its fitness
/// computed by `evaluate_network` on generation 2's trials.
fn population(e: &Experiment) -> Population {
    let genomes: Vec<Vec<f64>> = (0..4).map(|s| genome(e, s)).collect();
    let fitness: Vec<f64> = genomes
        .iter()
        .map(|g| {
            let mut n = e.spec().decode(g).unwrap();
            e.evaluate_network(&mut n, 2).0
        })
        .collect();
    let mut p = Population::new(2, genomes.clone());
    p.fitness = fitness.clone();
    p.evaluations = 12;
    p.best = Some(Champion {
        genome: genomes[1].clone(),
        fitness: fitness[1],
        generation: 2,
        individual: 1,
    });
    p
}

fn champion_json(e: &Experiment) -> Value {
    let champion = ChampionWriter::champion(e, &population(e)).expect("a champion");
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
fn no_best_no_champion() {
    let e = experiment();
    let p = Population::new(0, vec![genome(&e, 0); 4]);
    assert!(ChampionWriter::champion(&e, &p).is_none());
}

#[test]
fn the_champion_holds_the_best_individual_and_its_run() {
    let e = experiment();
    let p = population(&e);
    let best = p.best.clone().unwrap();
    let c = ChampionWriter::champion(&e, &p).unwrap();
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
    assert_eq!(e.combine(&c.trials).to_bits(), c.fitness.to_bits());
}

#[test]
fn a_written_champion_loads_and_replays_bit_for_bit() {
    let e = experiment();
    let dir = scratch("roundtrip");
    let path = dir.join("champion.json");
    let written = ChampionWriter::champion(&e, &population(&e)).unwrap();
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
    v["experiment"]["ga"]["population"] = 1.into();
    write(&path, &v);
    let text = refused(&path);
    assert!(text.contains("embedded experiment"), "{text}");
    assert!(text.contains("ga.population"), "{text}");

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

#[test]
fn without_a_selection_set_the_writer_writes_when_the_best_changes() {
    let e = experiment();
    let dir = scratch("writer");
    let path = dir.join("champion.json");
    let mut writer = ChampionWriter::new(path.clone(), &e);
    let mut p = population(&e);
    let stats = GenerationStats::from_fitness(2, &p.fitness, 0, 12, 0.0);

    // Nothing to write without a best.
    let mut empty = p.clone();
    empty.best = None;
    writer.observe(&empty, &stats).unwrap();
    assert!(!path.exists());

    writer.observe(&p, &stats).unwrap();
    let (first, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(first.individual, 1);
    assert_eq!(
        first.fitness.to_bits(),
        p.best.as_ref().unwrap().fitness.to_bits()
    );

    // The same best again: nothing is rewritten.
    std::fs::remove_file(&path).unwrap();
    writer.observe(&p, &stats).unwrap();
    assert!(!path.exists());

    // A new best is written.
    let best = p.best.as_mut().unwrap();
    best.individual = 3;
    best.genome = p.genomes[3].clone();
    best.fitness = p.fitness[3];
    writer.observe(&p, &stats).unwrap();
    let (second, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(second.individual, 3);
    assert_eq!(second.genome, p.genomes[3]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn with_a_selection_set_the_writer_keeps_the_best_on_the_fixed_trials() {
    let e = from_toml(&SRC.replace("selection_trials = 0", "selection_trials = 3"));
    assert_eq!(e.config().task.selection_trials, 3);
    let dir = scratch("selection");
    let path = dir.join("champion.json");
    let mut writer = ChampionWriter::new(path.clone(), &e);
    let selection = |g: &[f64]| {
        let n = e.spec().decode(g).unwrap();
        e.selection_fitness(&n, None)
    };

    // The generation's best (by its evaluation) is re-tested on the selection set.
    let p = population(&e);
    let top = p.ranking()[0];
    let stats = GenerationStats::from_fitness(2, &p.fitness, 0, 12, 0.0);
    writer.observe(&p, &stats).unwrap();
    let (first, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(first.individual, top as u64);
    assert_eq!(first.generation, 2);
    assert_eq!(first.genome, p.genomes[top]);
    assert_eq!(first.fitness.to_bits(), p.fitness[top].to_bits());
    let score = first.selection_fitness.expect("a selection fitness");
    assert_eq!(score.to_bits(), selection(&p.genomes[top]).to_bits());

    // The selection set is the same whatever the generation: a motionless robot (zero genome)
    // scores 0 there and does not replace the champion, even as its generation's best.
    let zero = vec![0.0; e.spec().genome_len()];
    assert_eq!(selection(&zero), 0.0);
    assert!(score > 0.0, "{score}");
    let mut later = Population::new(3, vec![zero.clone(), zero]);
    later.fitness = vec![0.5, 0.25];
    let stats = GenerationStats::from_fitness(3, &later.fitness, 0, 14, 0.0);
    writer.observe(&later, &stats).unwrap();
    let (still, _) = ChampionFile::load(&path).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(still.generation, 2);
    assert_eq!(still.genome, first.genome);
    std::fs::remove_dir_all(&dir).unwrap();
}
