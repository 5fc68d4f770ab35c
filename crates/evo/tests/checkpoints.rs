//! Checkpoints and the file-writing observers: atomic, exact, and refusing what is not theirs.

mod common;

use std::path::Path;

use ares_evo::{
    Checkpoint, CheckpointWriter, EvalContext, EvoError, FitnessCurveWriter, GaParams,
    GenerationStats, GeneticAlgorithm, ProgressBar, thread_pool,
};
use common::{sphere, temp_dir};

fn ga() -> GeneticAlgorithm {
    let params = GaParams {
        population: 8,
        ..GaParams::default()
    };
    GeneticAlgorithm::new(params, vec![(-2.0, 2.0); 3], 4).unwrap()
}

fn fitness(g: &[f64], _: &EvalContext) -> f64 {
    -sphere(g)
}

fn checkpoint() -> Checkpoint {
    let ga = ga();
    let state = ga
        .run(
            &fitness,
            ga.initial_population(),
            3,
            &thread_pool(1).unwrap(),
            &mut [],
        )
        .unwrap();
    Checkpoint::new("fp-1", &ga, state)
}

/// The file's entries, to show no temporary file is left behind.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_checkpoint_round_trips_exactly_including_f64_min() {
    let dir = temp_dir("round-trip");
    let path = dir.join("c.json");
    let mut c = checkpoint();
    c.population.fitness[2] = f64::MIN;
    c.population.fitness[3] = 0.1 + 0.2;
    c.population.genomes[1][0] = -1.999_999_999_999_999_8;
    c.save(&path).unwrap();
    let back = Checkpoint::load(&path, "fp-1").unwrap();
    assert_eq!(back, c);
    assert_eq!(back.population.fitness[2].to_bits(), f64::MIN.to_bits());
    assert_eq!(back.format, "ares-checkpoint-1");
    assert_eq!(entries(&dir), vec!["c.json"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_checkpoint_with_a_non_finite_number_is_not_written() {
    let dir = temp_dir("not-written");
    let path = dir.join("c.json");
    let mut c = checkpoint();
    c.population.fitness[0] = f64::NAN;
    let e = c.save(&path).unwrap_err();
    assert!(
        e.to_string().contains("c.json") && e.to_string().contains("fitness 0"),
        "{e}"
    );
    assert!(entries(&dir).is_empty());
    std::fs::remove_dir_all(dir).unwrap();
}

fn refused(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let e = Checkpoint::load(&path, "fp-1").unwrap_err();
    let message = e.to_string();
    assert!(message.contains(name), "{message:?} should name the file");
    assert!(matches!(e, EvoError::CorruptCheckpoint { .. }), "{e:?}");
    message
}

#[test]
fn corrupt_checkpoints_are_refused_naming_the_file() {
    let dir = temp_dir("corrupt");
    let good = serde_json::to_value(checkpoint()).unwrap();
    let with = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        edit(&mut v);
        v.to_string()
    };

    refused(&dir, "empty.json", "");
    refused(&dir, "truncated.json", &good.to_string()[..200]);
    refused(&dir, "not-json.json", "population = 3");
    refused(&dir, "other.json", r#"{"hello": "world"}"#);
    let m = refused(
        &dir,
        "format.json",
        &with(&|v| v["format"] = "ares-checkpoint-9".into()),
    );
    assert!(
        m.contains("ares-checkpoint-9") && m.contains("ares-checkpoint-1"),
        "{m}"
    );
    let m = refused(
        &dir,
        "ragged.json",
        &with(&|v| {
            v["population"]["genomes"][5]
                .as_array_mut()
                .unwrap()
                .push(0.5.into())
        }),
    );
    assert!(m.contains("genome 5 has 4 genes, genome 0 has 3"), "{m}");
    let m = refused(
        &dir,
        "fitness.json",
        &with(&|v| {
            v["population"]["fitness"].as_array_mut().unwrap().pop();
        }),
    );
    assert!(m.contains("7 fitness values for 8 genomes"), "{m}");
    let m = refused(
        &dir,
        "null.json",
        &with(&|v| v["population"]["fitness"][0] = serde_json::Value::Null),
    );
    assert!(m.contains("null"), "{m}");
    let m = refused(
        &dir,
        "size.json",
        &with(&|v| v["params"]["population"] = 9.into()),
    );
    assert!(m.contains("ga.population is 9"), "{m}");
    let m = refused(
        &dir,
        "params.json",
        &with(&|v| v["params"]["crossover_probability"] = 2.0.into()),
    );
    assert!(m.contains("ga.crossover_probability"), "{m}");

    let e = Checkpoint::load(&dir.join("missing.json"), "fp-1").unwrap_err();
    assert!(matches!(e, EvoError::Io(_)) && e.to_string().contains("missing.json"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_foreign_checkpoint_is_refused() {
    let dir = temp_dir("foreign");
    let path = dir.join("theirs.json");
    checkpoint().save(&path).unwrap();
    let e = Checkpoint::load(&path, "fp-2").unwrap_err();
    assert!(matches!(e, EvoError::ForeignCheckpoint { .. }), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains("theirs.json") && m.contains("fp-1") && m.contains("fp-2"),
        "{m}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_observers_write_their_files_atomically() {
    let dir = temp_dir("observers");
    let curve = dir.join("curve.json");
    let check = dir.join("checkpoint.json");
    let ga = ga();
    let mut curve_writer = FitnessCurveWriter::new(&curve);
    let mut checkpoint_writer = CheckpointWriter::new(&check, "fp-1".into(), 0);
    let mut bar = ProgressBar::new(5, 0, true);
    assert!(bar.is_hidden());
    let done = ga
        .run(
            &fitness,
            ga.initial_population(),
            5,
            &thread_pool(2).unwrap(),
            &mut [&mut curve_writer, &mut checkpoint_writer, &mut bar],
        )
        .unwrap();
    assert_eq!(bar.position(), 5);
    let written: Vec<GenerationStats> =
        serde_json::from_str(&std::fs::read_to_string(&curve).unwrap()).unwrap();
    assert_eq!(written, done.history);
    assert_eq!(written.len(), 5);
    let saved = Checkpoint::load(&check, "fp-1").unwrap();
    assert_eq!(saved.population, done);
    assert_eq!((saved.seed, &saved.params), (ga.seed, &ga.params));
    assert_eq!(entries(&dir), vec!["checkpoint.json", "curve.json"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_checkpoint_writer_outside_a_run_says_so() {
    let dir = temp_dir("outside");
    let mut w = CheckpointWriter::new(dir.join("c.json"), "fp".into(), 1);
    let c = checkpoint();
    let e = ares_evo::Observer::finish(&mut w, &c.population).unwrap_err();
    assert!(
        e.to_string().contains("outside GeneticAlgorithm::run"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_failing_writer_stops_the_run_with_the_file_named() {
    let dir = temp_dir("failing");
    let mut w = FitnessCurveWriter::new(dir.join("no-such-folder").join("curve.json"));
    let ga = ga();
    let e = ga
        .run(
            &fitness,
            ga.initial_population(),
            3,
            &thread_pool(1).unwrap(),
            &mut [&mut w],
        )
        .unwrap_err();
    assert!(
        matches!(e, EvoError::Io(_)) && e.to_string().contains("curve.json"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
