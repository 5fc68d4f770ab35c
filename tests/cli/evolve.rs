//! End-to-end tests of `ares evolve`: tiny experiments are written to fresh temporary folders
//! and evolved by the real binary, always with `--quiet` and a run folder inside the temporary
//! folder. They check that results do not depend on the thread count, that a resumed run (after
//! a clean stop or a `kill -9`) equals the uninterrupted one, what the run folder holds, that a
//! new run never overwrites another, and that bad experiments, bad arguments and bad checkpoints
//! are refused as bad input (exit code 2) without touching any file.

use super::{TempDir, ares, assert_bad_input_run, read, stderr, stdout};
use serde_json::Value;
use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::path::Path;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// Steps per trial, trials per evaluation, population and generations of the tiny experiment.
pub(super) const STEPS: u64 = 100;
pub(super) const TRIALS: u64 = 2;
pub(super) const POPULATION: u64 = 8;
pub(super) const GENERATIONS: u64 = 4;

/// A tiny experiment file (default arena and robot: two IR sensors, so two inputs) whose
/// default run folders go under `output`. Each edit `(section, key, value)` replaces that key
/// of the section, or adds it (and the section) if absent; the section `""` is the top level.
pub(super) fn experiment(output: &Path, edits: &[(&str, &str, &str)]) -> String {
    let mut sections: Vec<(String, Vec<(String, String)>)> = vec![
        (
            String::new(),
            vec![
                ("name".into(), "\"tiny\"".into()),
                ("seed".into(), "7".into()),
                ("output".into(), format!("'{}'", output.display())),
            ],
        ),
        (
            "simulation".into(),
            vec![("steps".into(), STEPS.to_string())],
        ),
        ("brain".into(), vec![("hidden".into(), "[2]".into())]),
        ("task".into(), vec![("trials".into(), TRIALS.to_string())]),
        (
            "optimizer".into(),
            vec![
                ("kind".into(), "\"ga\"".into()),
                ("population".into(), POPULATION.to_string()),
                ("generations".into(), GENERATIONS.to_string()),
            ],
        ),
    ];
    for &(section, key, value) in edits {
        let index = match sections.iter().position(|(s, _)| s == section) {
            Some(i) => i,
            None => {
                sections.push((section.into(), Vec::new()));
                sections.len() - 1
            }
        };
        let keys = &mut sections[index].1;
        match keys.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = value.into(),
            None => keys.push((key.into(), value.into())),
        }
    }
    let mut text = String::new();
    for (section, keys) in &sections {
        if !section.is_empty() {
            text.push_str(&format!("\n[{section}]\n"));
        }
        for (key, value) in keys {
            text.push_str(&format!("{key} = {value}\n"));
        }
    }
    text
}

/// The 1-based number of the first line of `text` that is exactly `line`.
pub(super) fn line_of(text: &str, line: &str) -> usize {
    text.lines()
        .position(|l| l == line)
        .unwrap_or_else(|| panic!("no line {line:?} in:\n{text}"))
        + 1
}

/// Runs `ares evolve ARGS` and asserts it succeeded without a word on stderr; returns stdout.
pub(super) fn evolve_ok(args: &[&OsStr]) -> String {
    let mut all: Vec<&OsStr> = vec!["evolve".as_ref()];
    all.extend_from_slice(args);
    let out = ares(&all);
    assert!(
        out.status.success(),
        "ares {all:?} failed with {:?}\nstderr:\n{}",
        out.status.code(),
        stderr(&out)
    );
    assert_eq!(stderr(&out), "", "nothing on stderr for ares {all:?}");
    stdout(&out)
}

/// Evolves `file` into the new run folder `out` with `--quiet` and `extra` arguments.
pub(super) fn evolve_new(file: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args: Vec<&OsStr> = vec![
        file.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ];
    args.extend(extra.iter().map(OsStr::new));
    let printed = evolve_ok(&args);
    assert!(
        printed.contains(&format!("run folder  {}", out.display())),
        "the summary names the run folder:\n{printed}"
    );
    printed
}

/// Resumes the run in `dir` with `--quiet` and `extra` arguments.
pub(super) fn evolve_resume(dir: &Path, extra: &[&str]) -> String {
    let mut args: Vec<&OsStr> = vec!["--resume".as_ref(), dir.as_os_str(), "--quiet".as_ref()];
    args.extend(extra.iter().map(OsStr::new));
    evolve_ok(&args)
}

pub(super) fn json(path: &Path) -> Value {
    serde_json::from_str(&read(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A list of generation statistics with the `seconds` of every entry removed (each entry must
/// have one).
pub(super) fn without_seconds(curve: &Value) -> Value {
    let entries = curve.as_array().expect("a JSON array of generations");
    Value::Array(
        entries
            .iter()
            .map(|entry| {
                let mut entry = entry.clone();
                let removed = entry
                    .as_object_mut()
                    .expect("each generation is an object")
                    .remove("seconds");
                assert!(
                    removed.is_some_and(|s| s.as_f64().is_some_and(|s| s >= 0.0)),
                    "each generation has seconds >= 0: {entry}"
                );
                entry
            })
            .collect(),
    )
}

/// The fitness curve of a run folder, without timings.
pub(super) fn curve(dir: &Path) -> Value {
    without_seconds(&json(&dir.join("fitness.json")))
}

/// The fitness log of a run folder (one JSON line per generation), as an array.
pub(super) fn fitness_log(dir: &Path) -> Value {
    let text = read(&dir.join("fitness.jsonl"));
    Value::Array(
        text.lines()
            .map(|l| serde_json::from_str(l).expect("a JSON line per generation"))
            .collect(),
    )
}

/// The state of a run folder's checkpoint (the optimiser's and the executor's), with the
/// history of its fitness log, timings aside.
pub(super) fn checkpoint_population(dir: &Path) -> Value {
    let mut state = json(&dir.join("checkpoint.json"))["state"].clone();
    assert!(
        state["progress"]["history"].is_null(),
        "the checkpoint holds no history"
    );
    state["progress"]["history"] = without_seconds(&fitness_log(dir));
    state
}

pub(super) fn champion_bytes(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("champion.json")).expect("read champion.json")
}

/// Every file of a folder (not recursive) with its bytes.
pub(super) fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("list {}: {e}", dir.display()))
        .map(|e| {
            let e = e.expect("a folder entry");
            let bytes = std::fs::read(e.path()).expect("read a file of the folder");
            (e.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect()
}

/// Whether `s` reads as a UTC timestamp `YYYY-MM-DDTHH:MM:SSZ`.
fn is_utc_timestamp(s: &str) -> bool {
    let pattern = "dddd-dd-ddTdd:dd:ddZ";
    s.len() == pattern.len()
        && s.chars().zip(pattern.chars()).all(|(c, p)| match p {
            'd' => c.is_ascii_digit(),
            _ => c == p,
        })
}

fn f64_of(value: &Value, what: &str) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{what} is a number, got {value}"))
}

fn u64_of(value: &Value, what: &str) -> u64 {
    value
        .as_u64()
        .unwrap_or_else(|| panic!("{what} is a whole number, got {value}"))
}

// ---------------------------------------------------------------------------------------------
// Reproducibility and resuming
// ---------------------------------------------------------------------------------------------

#[test]
fn evolve_results_do_not_depend_on_threads_but_on_the_seed() {
    let dir = TempDir::new("evolve-threads");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let (one, two, other) = (dir.join("one"), dir.join("two"), dir.join("other"));
    evolve_new(&file, &one, &["--threads", "1"]);
    evolve_new(&file, &two, &["--threads", "2"]);
    evolve_new(&file, &other, &["--threads", "2", "--seed", "8"]);

    let curve_one = curve(&one);
    assert_eq!(
        curve_one.as_array().unwrap().len() as u64,
        GENERATIONS,
        "one entry per generation"
    );
    assert_eq!(
        curve_one,
        curve(&two),
        "fitness.json without seconds is the same on 1 and 2 threads"
    );
    assert!(
        champion_bytes(&one) == champion_bytes(&two),
        "champion.json is byte-identical on 1 and 2 threads"
    );
    assert_eq!(checkpoint_population(&one), checkpoint_population(&two));
    assert_ne!(
        curve_one,
        curve(&other),
        "another --seed gives another fitness curve"
    );

    let (run_one, run_two, run_other) = (
        json(&one.join("run.json")),
        json(&two.join("run.json")),
        json(&other.join("run.json")),
    );
    assert_eq!(run_one["threads"], 1);
    assert_eq!(run_two["threads"], 2);
    assert_eq!(run_one["seed"], 7);
    assert_eq!(run_other["seed"], 8);
    assert_eq!(
        run_other["experiment"]["seed"], 8,
        "--seed replaces the file's"
    );
    assert_eq!(run_one["experiment"], run_two["experiment"]);
    assert_eq!(run_one["fingerprint"], run_two["fingerprint"]);
    assert_ne!(run_one["fingerprint"], run_other["fingerprint"]);
    assert!(!dir.join("results").exists(), "no default run folder");
}

#[test]
fn evolve_resumed_run_equals_the_uninterrupted_one() {
    let dir = TempDir::new("evolve-resume");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let (a, b) = (dir.join("a"), dir.join("b"));
    evolve_new(&file, &a, &["--generations", "6"]);
    evolve_new(&file, &b, &["--generations", "3"]);
    assert_eq!(curve(&b).as_array().unwrap().len(), 3);
    assert_eq!(
        json(&b.join("checkpoint.json"))["state"]["progress"]["generation"],
        3
    );
    evolve_resume(&b, &["--generations", "6"]);

    let curve_a = curve(&a);
    assert_eq!(curve_a.as_array().unwrap().len(), 6);
    assert_eq!(curve_a, curve(&b), "fitness.json without seconds");
    assert!(
        champion_bytes(&a) == champion_bytes(&b),
        "champion.json is byte-identical"
    );
    assert_eq!(
        checkpoint_population(&a),
        checkpoint_population(&b),
        "the checkpoints hold the same population"
    );
    let (ca, cb) = (
        json(&a.join("checkpoint.json")),
        json(&b.join("checkpoint.json")),
    );
    assert_eq!(ca["kind"], cb["kind"]);
    assert_eq!(ca["state"]["progress"]["generation"], 6);
    assert_eq!(ca["fingerprint"], cb["fingerprint"]);

    let (run_a, run_b) = (json(&a.join("run.json")), json(&b.join("run.json")));
    for key in [
        "experiment",
        "seed",
        "fingerprint",
        "generations",
        "evaluations",
    ] {
        assert_eq!(run_a[key], run_b[key], "run.json {key}");
    }
    assert_eq!(run_b["generations"], 6);
    assert_eq!(run_b["evaluations"], 6 * POPULATION);
    assert_eq!(run_b["experiment"]["optimizer"]["generations"], 6);
    let sessions: Vec<u64> = run_b["sessions"]
        .as_array()
        .expect("run.json sessions is an array")
        .iter()
        .map(|s| u64_of(&s["until_generation"], "until_generation"))
        .collect();
    assert_eq!(sessions, [3, 6], "one session per invocation");
}

#[test]
fn evolve_resume_summary_counts_the_generations_of_the_session() {
    let dir = TempDir::new("evolve-summary");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    let first = evolve_new(&file, &run, &["--generations", "3"]);
    assert!(first.contains("generations 3 (this session 3)"), "{first}");
    let resumed = evolve_resume(&run, &["--generations", "6"]);
    assert!(
        resumed.contains(&format!(
            "generations 6 (this session 3), {} evaluations",
            3 * POPULATION
        )),
        "{resumed}"
    );
    let again = evolve_resume(&run, &[]);
    assert!(
        again.contains("generations 6 (this session 0), 0 evaluations"),
        "{again}"
    );
}

/// Edits that make the champion of generation 0 final: one trial from a fixed start pose with
/// no noise (a genome's fitness no longer depends on the generation), and children that are
/// copies of their parents (no genome better than generation 0's ever appears).
const FROZEN: &[(&str, &str, &str)] = &[
    ("task", "trials", "1"),
    ("task.start", "x", "[-0.2, -0.2]"),
    ("task.start", "y", "[0.0, 0.0]"),
    ("task.start", "heading", "[0.0, 0.0]"),
    ("optimizer", "crossover_probability", "0.0"),
    ("optimizer", "mutation_probability", "0.0"),
];

#[test]
fn evolve_resumed_run_equals_the_uninterrupted_one_when_the_champion_is_unchanged() {
    let dir = TempDir::new("evolve-frozen");
    let file = dir.write("frozen.toml", &experiment(&dir.join("results"), FROZEN));
    let (a, b) = (dir.join("a"), dir.join("b"));
    evolve_new(&file, &a, &["--generations", "6"]);
    evolve_new(&file, &b, &["--generations", "3"]);
    evolve_resume(&b, &["--generations", "6"]);
    assert_eq!(curve(&a), curve(&b), "fitness.json without seconds");
    let champion = json(&a.join("champion.json"));
    assert_eq!(champion["generation"], 0, "the champion is of generation 0");
    let resumed = json(&b.join("champion.json"));
    assert_eq!(
        resumed["experiment"]["optimizer"]["generations"], 6,
        "the resumed champion embeds the run's generation count"
    );
    assert!(
        resumed["experiment"] == json(&b.join("run.json"))["experiment"],
        "the resumed champion embeds the run's experiment"
    );
    assert!(
        champion_bytes(&a) == champion_bytes(&b),
        "champion.json is byte-identical"
    );
}

#[cfg(unix)]
#[test]
fn evolve_killed_run_resumes_to_the_uninterrupted_result() {
    use std::ffi::OsString;
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

    const TOTAL: u64 = 60;
    let dir = TempDir::new("evolve-kill");
    let total = TOTAL.to_string();
    let file = dir.write(
        "long.toml",
        &experiment(
            &dir.join("results"),
            &[
                ("simulation", "steps", "300"),
                ("optimizer", "generations", &total),
            ],
        ),
    );
    let (killed, whole) = (dir.join("killed"), dir.join("whole"));
    let args: Vec<OsString> = vec![
        "evolve".into(),
        file.clone().into(),
        "--out".into(),
        killed.clone().into(),
        "--quiet".into(),
        "--threads".into(),
        "1".into(),
    ];
    let mut child = Command::new(env!("CARGO_BIN_EXE_ares"))
        .args(&args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start ares evolve");
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        if let Some(status) = child.try_wait().expect("poll the run") {
            panic!("the run ended ({status}) before it could be killed: make it longer");
        }
        let entries =
            std::fs::read_to_string(killed.join("fitness.jsonl")).map_or(0, |t| t.lines().count());
        if killed.join("checkpoint.json").exists() && entries >= 2 {
            break;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("no checkpoint and 2 generations after 20 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("kill the run");
    let status = child.wait().expect("reap the run");
    assert_eq!(
        status.signal(),
        Some(9),
        "the run was killed by SIGKILL, not ended by itself ({status})"
    );

    // The folder is that of an interrupted run.
    let done = u64_of(
        &json(&killed.join("checkpoint.json"))["state"]["progress"]["generation"],
        "checkpoint generation",
    );
    assert!(
        (1..TOTAL).contains(&done),
        "{done} generations checkpointed"
    );
    let record = json(&killed.join("run.json"));
    assert!(
        record["finished"].is_null(),
        "a killed run has no finished time"
    );
    // run.json is kept current while the run goes: it records the killed session's progress.
    assert_eq!(record["sessions"].as_array().map(Vec::len), Some(1));
    let recorded = u64_of(&record["generations"], "run.json generations");
    assert!(
        recorded >= done - 1 && recorded >= 1,
        "{recorded} generations recorded, {done} checkpointed"
    );
    assert!(record["seconds"].as_f64().unwrap_or(0.0) > 0.0);

    evolve_resume(&killed, &["--threads", "2"]);
    evolve_new(&file, &whole, &["--threads", "2"]);
    let curve_whole = curve(&whole);
    assert_eq!(curve_whole.as_array().unwrap().len() as u64, TOTAL);
    assert_eq!(curve(&killed), curve_whole, "fitness.json without seconds");
    assert!(
        champion_bytes(&killed) == champion_bytes(&whole),
        "champion.json is byte-identical"
    );
    assert_eq!(
        checkpoint_population(&killed),
        checkpoint_population(&whole)
    );
    let run = json(&killed.join("run.json"));
    assert_eq!(run["generations"], TOTAL);
    assert_eq!(run["evaluations"], TOTAL * POPULATION);
    assert!(run["finished"].is_string(), "{}", run["finished"]);
    assert_eq!(run["sessions"].as_array().map(Vec::len), Some(2));
}

// ---------------------------------------------------------------------------------------------
// The run folder
// ---------------------------------------------------------------------------------------------

#[test]
fn evolve_run_folder_holds_record_curve_champion_and_checkpoint() {
    let dir = TempDir::new("evolve-folder");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    let printed = evolve_new(&file, &run, &["--threads", "2"]);
    assert!(printed.contains("champion    fitness "), "{printed}");
    let mut names: Vec<String> = snapshot(&run).into_keys().collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".ares-lock",
            "champion.json",
            "checkpoint.json",
            "fitness.json",
            "fitness.jsonl",
            "fitness.svg",
            "run.json",
            "trajectory.svg"
        ],
        "the run folder holds these files (and the pictures) and nothing else"
    );

    // run.json
    let record = json(&run.join("run.json"));
    assert_eq!(record["ares_version"], env!("CARGO_PKG_VERSION"));
    let e = &record["experiment"];
    assert_eq!(e["name"], "tiny");
    assert_eq!(e["seed"], 7);
    assert_eq!(e["simulation"]["steps"], STEPS);
    assert_eq!(e["simulation"]["dt"], 0.01, "default dt filled in");
    assert_eq!(e["optimizer"]["population"], POPULATION);
    assert_eq!(e["optimizer"]["generations"], GENERATIONS);
    assert_eq!(e["optimizer"]["elites"], 1, "default elites filled in");
    assert_eq!(
        e["optimizer"]["tournament_size"], 3,
        "default tournament_size"
    );
    assert_eq!(e["task"]["kind"], "obstacle-avoidance");
    assert_eq!(e["task"]["trials"], TRIALS);
    let sensors = e["robot"]["ir_sensors"]
        .as_array()
        .expect("the resolved robot lists its IR sensors");
    assert_eq!(sensors.len(), 2, "the default robot has two IR sensors");
    assert_eq!(
        e["brain"]["inputs"], 2,
        "brain.inputs is the robot's input count"
    );
    assert_eq!(e["brain"]["hidden"], serde_json::json!([2]));
    let ir = f64_of(&e["noise"]["ir"], "experiment.noise.ir (filled in)");
    assert_eq!(ir, f64_of(&sensors[0]["noise"], "ir_sensors[0].noise"));
    for source in ["odometer", "compass", "motor"] {
        f64_of(&e["noise"][source], &format!("experiment.noise.{source}"));
    }
    assert!(f64_of(&e["task"]["max_speed"], "experiment.task.max_speed") > 0.0);
    for axis in ["x", "y"] {
        let range = e["task"]["start"][axis].as_array().expect("a start range");
        assert!(f64_of(&range[0], "low") <= f64_of(&range[1], "high"));
    }
    assert_eq!(record["seed"], 7);
    assert_eq!(record["threads"], 2);
    let (started, finished) = (
        record["started"].as_str().expect("started is text"),
        record["finished"].as_str().expect("finished is text"),
    );
    assert!(is_utc_timestamp(started), "{started}");
    assert!(is_utc_timestamp(finished), "{finished}");
    assert!(started <= finished, "{started} .. {finished}");
    assert_eq!(record["generations"], GENERATIONS);
    let evaluations = u64_of(&record["evaluations"], "evaluations");
    assert_eq!(evaluations, POPULATION * GENERATIONS);
    assert_eq!(record["non_finite_fitness"], 0);
    let robot_steps = u64_of(&record["robot_steps"], "robot_steps");
    // Each evaluation runs its trials (from 1 to STEPS steps each); once per generation at
    // most, the champion is re-evaluated, and the generation's best few tried on the
    // selection set (if the experiment has one).
    let selection_trials = e["task"]["selection_trials"].as_u64().unwrap_or(0);
    let candidates = e["task"]["selection_candidates"].as_u64().unwrap();
    // And the final champion is re-measured on the measure trials.
    let measure_trials = e["task"]["measure_trials"].as_u64().unwrap();
    let most = (evaluations + GENERATIONS) * TRIALS * STEPS
        + GENERATIONS * candidates * selection_trials * STEPS
        + measure_trials * STEPS;
    assert!(
        robot_steps >= evaluations * TRIALS && robot_steps <= most,
        "robot_steps {robot_steps}, at most {most}"
    );
    let seconds = f64_of(&record["seconds"], "seconds");
    let per_second = f64_of(&record["robot_steps_per_second"], "robot_steps_per_second");
    assert!(
        seconds > 0.0 && per_second > 0.0,
        "{seconds} s, {per_second}"
    );
    assert!(
        (per_second * seconds - robot_steps as f64).abs() <= 1e-6 * robot_steps as f64,
        "robot_steps_per_second is robot_steps / seconds"
    );
    assert!(f64_of(&record["evaluations_per_second"], "evaluations_per_second") > 0.0);
    let sessions = record["sessions"].as_array().expect("sessions");
    assert_eq!(sessions.len(), 1);
    assert_eq!(sessions[0]["threads"], 2);
    assert_eq!(sessions[0]["until_generation"], GENERATIONS);
    assert_eq!(sessions[0]["started"], record["started"]);

    // fitness.json
    let curve = json(&run.join("fitness.json"));
    let entries = curve.as_array().expect("fitness.json is an array");
    assert_eq!(
        entries.len() as u64,
        GENERATIONS,
        "one entry per generation"
    );
    let mut best_ever = f64::MIN;
    let mut best_generation = 0;
    for (g, entry) in entries.iter().enumerate() {
        let g = g as u64;
        assert_eq!(entry["generation"], g);
        assert_eq!(entry["evaluations"], POPULATION * (g + 1));
        let [best, mean, median, min, std, secs] =
            ["best", "mean", "median", "min", "std", "seconds"]
                .map(|k| f64_of(&entry[k], &format!("generation {g} {k}")));
        assert!(
            min <= median && median <= best,
            "generation {g}: min {min} <= median {median} <= best {best}"
        );
        assert!(
            min <= mean && mean <= best,
            "generation {g}: min {min} <= mean {mean} <= best {best}"
        );
        assert!(std >= 0.0 && secs >= 0.0, "generation {g}: {entry}");
        if best > best_ever {
            (best_ever, best_generation) = (best, g);
        }
    }
    assert_eq!(
        record["best_fitness"], best_ever,
        "run.json names the best ever"
    );

    // champion.json
    let champion = json(&run.join("champion.json"));
    assert_eq!(champion["format"], "ares-champion-1");
    assert_eq!(champion["ares_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(champion["experiment"], record["experiment"]);
    assert_eq!(champion["seed"], 7);
    let fitness = f64_of(&champion["fitness"], "champion fitness");
    let generation = u64_of(&champion["generation"], "champion generation");
    if champion["selection_fitness"].is_null() {
        // No selection set: the champion is the best evaluation ever.
        assert_eq!(
            fitness, best_ever,
            "the champion is the best ever of fitness.json"
        );
        assert_eq!(generation, best_generation);
    } else {
        // A selection set: the champion is one of the best few of its generation (by
        // evaluation), chosen by its fitness on the selection set.
        assert!(generation < GENERATIONS, "{generation}");
        let entry = &entries[generation as usize];
        assert!(
            fitness <= f64_of(&entry["best"], "best")
                && fitness >= f64_of(&entry["median"], "median"),
            "the champion is among the best of its generation"
        );
        f64_of(&champion["selection_fitness"], "champion selection_fitness");
    }
    assert!(u64_of(&champion["individual"], "individual") < POPULATION);
    let trials = champion["trials"].as_array().expect("champion trials");
    assert_eq!(trials.len() as u64, TRIALS);
    let mean: f64 = trials
        .iter()
        .map(|t| f64_of(&t["fitness"], "trial fitness"))
        .sum::<f64>()
        / TRIALS as f64;
    assert!(
        (mean - fitness).abs() <= 1e-12,
        "the trials replay to the champion's fitness: {mean} vs {fitness}"
    );
    let genome: Vec<f64> = champion["genome"]
        .as_array()
        .expect("champion genome")
        .iter()
        .map(|g| f64_of(g, "gene"))
        .collect();
    // 2 inputs -> 2 hidden -> 2 outputs, weights and biases.
    assert_eq!(genome.len(), 2 * 2 + 2 + 2 * 2 + 2);
    assert!(
        genome.iter().all(|g| (-5.0..=5.0).contains(g)),
        "{genome:?}"
    );
    let network = &champion["network"];
    assert_eq!(network["spec"], e["brain"]);
    let mut parameters = Vec::new();
    let layers = network["layers"].as_array().expect("network layers");
    for layer in layers.iter().chain([&network["output"]]) {
        for row in layer["weights"].as_array().expect("weights") {
            parameters.extend(
                row.as_array()
                    .expect("a row")
                    .iter()
                    .map(|w| f64_of(w, "w")),
            );
        }
        parameters.extend(
            layer["biases"]
                .as_array()
                .expect("biases")
                .iter()
                .map(|b| f64_of(b, "b")),
        );
    }
    assert_eq!(parameters, genome, "the network is the decoded genome");

    // checkpoint.json
    let checkpoint = json(&run.join("checkpoint.json"));
    assert_eq!(checkpoint["format"], "ares-checkpoint-3");
    assert_eq!(checkpoint["fingerprint"], record["fingerprint"]);
    assert_eq!(
        (&checkpoint["seed"], &checkpoint["kind"]),
        (&7.into(), &"ga".into())
    );
    let progress = &checkpoint["state"]["progress"];
    assert_eq!(progress["generation"], GENERATIONS);
    // The history is the fitness log's, one line per generation, as fitness.json has it.
    assert!(progress["history"].is_null(), "a state-only checkpoint");
    assert_eq!(fitness_log(&run), curve);
    assert_eq!(progress["best"]["fitness"], best_ever);
    assert_eq!(progress["champion"]["genome"], champion["genome"]);
    if champion["selection_fitness"].is_null() {
        assert_eq!(progress["best"]["genome"], champion["genome"]);
    }
    assert_eq!(
        checkpoint["state"]["optimizer"]["ga"]["genomes"]
            .as_array()
            .unwrap()
            .len() as u64,
        POPULATION
    );
    assert!(!dir.join("results").exists(), "no default run folder");
}

#[test]
fn evolve_never_overwrites_a_folder() {
    let dir = TempDir::new("evolve-overwrite");
    let results = dir.join("results");
    let file = dir.write("tiny.toml", &experiment(&results, &[]));

    // --out a folder that holds something: refused, untouched.
    let taken = dir.join("taken");
    std::fs::create_dir(&taken).unwrap();
    std::fs::write(taken.join("notes.txt"), "mine\n").unwrap();
    let before = snapshot(&taken);
    let line = assert_bad_input_run(
        &[
            "evolve".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            taken.as_os_str(),
            "--quiet".as_ref(),
        ],
        &[&taken.display().to_string(), "not empty", "--resume"],
    );
    assert!(
        line.starts_with(&format!("error: {}: ", taken.display())),
        "{line}"
    );
    assert_eq!(snapshot(&taken), before, "the folder is untouched");

    // --out an existing run folder: refused, untouched.
    let run = dir.join("run");
    evolve_new(&file, &run, &[]);
    let before = snapshot(&run);
    assert_bad_input_run(
        &[
            "evolve".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            run.as_os_str(),
            "--quiet".as_ref(),
        ],
        &[&run.display().to_string(), "not empty"],
    );
    assert_eq!(snapshot(&run), before, "the run folder is untouched");

    // --out an existing empty folder: used.
    let empty = dir.join("empty");
    std::fs::create_dir(&empty).unwrap();
    evolve_new(&file, &empty, &[]);
    assert!(empty.join("champion.json").exists());
    assert!(!results.exists(), "--out runs make no default folder");

    // No --out: <output>/<name>, then <output>/<name>-2.
    for expected in ["tiny", "tiny-2"] {
        let printed = evolve_ok(&[file.as_os_str(), "--quiet".as_ref()]);
        let folder = results.join(expected);
        assert!(
            printed.contains(&format!("run folder  {}", folder.display())),
            "{printed}"
        );
        assert!(folder.join("fitness.json").exists(), "{}", folder.display());
    }
    let first = snapshot(&results.join("tiny"));
    let mut folders: Vec<String> = std::fs::read_dir(&results)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    folders.sort();
    assert_eq!(folders, ["tiny", "tiny-2"]);
    evolve_ok(&[file.as_os_str(), "--quiet".as_ref()]);
    assert!(results.join("tiny-3").exists(), "a third run takes tiny-3");
    assert_eq!(
        snapshot(&results.join("tiny")),
        first,
        "the first run folder is untouched by later runs"
    );
}

// ---------------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------------

/// Writes the tiny experiment with `edits` as `bad.toml` in a fresh folder, evolves it with
/// `extra` arguments and `--out` in that folder, and checks it is refused as bad input with one
/// `error:` line holding every string of `expected`, without making any run folder. Returns
/// the file's text, its path as shown, and the error line.
pub(super) fn assert_bad_experiment(
    edits: &[(&str, &str, &str)],
    extra: &[&str],
    expected: &[&str],
) -> (String, String, String) {
    let dir = TempDir::new("evolve-bad");
    let text = experiment(&dir.join("results"), edits);
    let file = dir.write("bad.toml", &text);
    let out = dir.join("run");
    let mut args: Vec<&OsStr> = vec![
        "evolve".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ];
    args.extend(extra.iter().map(OsStr::new));
    let line = assert_bad_input_run(&args, expected);
    dir.assert_entries(&["bad.toml"]);
    (text, file.display().to_string(), line)
}

/// As [`assert_bad_experiment`], for a bad key of the file: the error names the file, the line
/// of `written` (a line of the file) and the key `key`.
fn assert_bad_key(edits: &[(&str, &str, &str)], written: &str, key: &str, expected: &[&str]) {
    let key_text = format!("key `{key}`");
    let mut all = vec![key_text.as_str()];
    all.extend_from_slice(expected);
    let (text, file, line) = assert_bad_experiment(edits, &[], &all);
    let at = format!("error: {file}:{}:", line_of(&text, written));
    assert!(line.starts_with(&at), "expected {at:?} in: {line}");
}

/// As [`assert_bad_key`], for the bad `[optimizer]` parameter `key = value`: the error names the
/// key `optimizer.<key>` at its line, the value and what is `allowed`.
fn assert_bad_ga(edits: &[(&str, &str, &str)], key: &str, value: &str, allowed: &str) {
    assert_bad_key(
        edits,
        &format!("{key} = {value}"),
        &format!("optimizer.{key}"),
        &[value, allowed],
    );
}

#[test]
fn evolve_bad_population_of_one() {
    assert_bad_ga(
        &[("optimizer", "population", "1")],
        "population",
        "1",
        "at least 2",
    );
}

#[test]
fn evolve_bad_tournament_larger_than_population() {
    assert_bad_ga(
        &[("optimizer", "tournament_size", "9")],
        "tournament_size",
        "9",
        "population size (8)",
    );
}

#[test]
fn evolve_bad_crossover_probability() {
    assert_bad_ga(
        &[("optimizer", "crossover_probability", "1.5")],
        "crossover_probability",
        "1.5",
        "from 0 to 1",
    );
}

#[test]
fn evolve_bad_mutation_probability() {
    assert_bad_ga(
        &[("optimizer", "mutation_probability", "-0.1")],
        "mutation_probability",
        "-0.1",
        "from 0 to 1",
    );
}

#[test]
fn evolve_bad_elites_equal_to_population() {
    assert_bad_ga(
        &[("optimizer", "elites", "8")],
        "elites",
        "8",
        "below the population size (8)",
    );
}

#[test]
fn evolve_bad_brain_inputs_for_the_robot() {
    assert_bad_key(
        &[("brain", "inputs", "7")],
        "inputs = 7",
        "brain.inputs",
        &["7 inputs", "give 2 (ir1, ir2)"],
    );
}

#[test]
fn evolve_bad_unknown_task_kind() {
    assert_bad_key(
        &[("task", "kind", "\"dancing\"")],
        "kind = \"dancing\"",
        "task.kind",
        &["dancing", "obstacle-avoidance", "homing"],
    );
}

#[test]
fn evolve_bad_unknown_ga_key() {
    assert_bad_key(
        &[("optimizer", "populaton", "8")],
        "populaton = 8",
        "optimizer.populaton",
        &["unknown", "population"],
    );
}

#[test]
fn evolve_bad_homing_without_lights() {
    // `task.light` is not written: the error points at the [task] table.
    assert_bad_key(
        &[("task", "kind", "\"homing\"")],
        "[task]",
        "task.light",
        &["0 light(s)", "arena.lights"],
    );
}

#[test]
fn evolve_bad_thread_and_generation_counts() {
    let (_, _, line) = assert_bad_experiment(&[], &["--threads", "0"], &["--threads 0"]);
    assert!(line.contains("at least 1 thread"), "{line}");
    let (_, _, line) = assert_bad_experiment(&[], &["--generations", "0"], &["--generations 0"]);
    assert!(line.contains("at least 1 generation"), "{line}");
}

// ---------------------------------------------------------------------------------------------
// Checkpoints
// ---------------------------------------------------------------------------------------------

/// Resumes the run in `dir` with `extra` arguments, checks it is refused as bad input naming
/// every string of `expected`, and that no file of the folder changed.
pub(super) fn assert_bad_resume(dir: &Path, extra: &[&str], expected: &[&str]) -> String {
    let before = snapshot(dir);
    let mut args: Vec<&OsStr> = vec![
        "evolve".as_ref(),
        "--resume".as_ref(),
        dir.as_os_str(),
        "--quiet".as_ref(),
    ];
    args.extend(extra.iter().map(OsStr::new));
    let line = assert_bad_input_run(&args, expected);
    assert!(
        snapshot(dir) == before,
        "a refused resume changes no file of {}",
        dir.display()
    );
    line
}

#[test]
fn evolve_resume_refuses_corrupt_checkpoints() {
    let dir = TempDir::new("evolve-corrupt");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    evolve_new(&file, &run, &["--generations", "2"]);
    let checkpoint = run.join("checkpoint.json");
    let whole = std::fs::read(&checkpoint).unwrap();
    let named = checkpoint.display().to_string();
    for (what, bytes) in [
        ("truncated", whole[..whole.len() / 2].to_vec()),
        ("an empty object", b"{}".to_vec()),
        ("empty", Vec::new()),
    ] {
        std::fs::write(&checkpoint, &bytes).unwrap();
        let line = assert_bad_resume(&run, &["--generations", "4"], &[&named, "corrupt"]);
        assert!(
            line.starts_with(&format!("error: {named}: ")),
            "{what}: {line}"
        );
        assert_eq!(std::fs::read(&checkpoint).unwrap(), bytes, "{what}");
    }
    // A missing checkpoint is refused too, naming the file.
    std::fs::remove_file(&checkpoint).unwrap();
    assert_bad_resume(&run, &["--generations", "4"], &[&named, "missing"]);
    assert!(!checkpoint.exists());
}

#[test]
fn evolve_resume_refuses_a_foreign_checkpoint() {
    let dir = TempDir::new("evolve-foreign");
    let results = dir.join("results");
    let file = dir.write("tiny.toml", &experiment(&results, &[]));
    let other = dir.write(
        "other.toml",
        &experiment(
            &results,
            &[("", "name", "\"other\""), ("task", "trials", "3")],
        ),
    );
    let (run, foreign) = (dir.join("run"), dir.join("foreign"));
    evolve_new(&file, &run, &[]);
    evolve_new(&other, &foreign, &[]);
    let checkpoint = run.join("checkpoint.json");
    std::fs::copy(foreign.join("checkpoint.json"), &checkpoint).unwrap();
    let copied = std::fs::read(&checkpoint).unwrap();
    let line = assert_bad_resume(
        &run,
        &["--generations", "6"],
        &[&checkpoint.display().to_string(), "another experiment"],
    );
    let fingerprint = json(&run.join("run.json"))["fingerprint"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        line.contains(&fingerprint),
        "names the expected fingerprint: {line}"
    );
    assert_eq!(std::fs::read(&checkpoint).unwrap(), copied);
}

#[test]
fn evolve_resume_to_fewer_generations_is_refused() {
    let dir = TempDir::new("evolve-fewer");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    evolve_new(&file, &run, &[]);
    let line = assert_bad_resume(&run, &["--generations", "3"], &["--generations 3"]);
    assert!(line.contains("already completed 4 generations"), "{line}");
    // Options of a new run do not go with --resume.
    let out = ares([
        "evolve".as_ref(),
        "--resume".as_ref(),
        run.as_os_str(),
        "--seed".as_ref(),
        "8".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn evolve_resume_of_a_finished_run_continues_it() {
    let dir = TempDir::new("evolve-continue");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    evolve_new(&file, &run, &[]);
    let before = json(&run.join("fitness.json"));
    assert_eq!(before.as_array().unwrap().len() as u64, GENERATIONS);
    let printed = evolve_resume(&run, &["--generations", "6"]);
    assert!(
        printed.contains(&format!("run folder  {}", run.display())),
        "{printed}"
    );
    let after = json(&run.join("fitness.json"));
    let entries = after.as_array().unwrap();
    assert_eq!(entries.len(), 6, "fitness.json continues to 6 entries");
    for (g, entry) in entries.iter().enumerate() {
        assert_eq!(entry["generation"], g as u64);
        assert_eq!(entry["evaluations"], POPULATION * (g as u64 + 1));
    }
    assert_eq!(
        entries[..GENERATIONS as usize],
        before.as_array().unwrap()[..],
        "the first generations are kept as they were, timings included"
    );
    let record = json(&run.join("run.json"));
    assert_eq!(record["generations"], 6);
    assert_eq!(record["evaluations"], 6 * POPULATION);
    assert_eq!(record["experiment"]["optimizer"]["generations"], 6);
    assert_eq!(record["sessions"].as_array().unwrap().len(), 2);
    assert_eq!(
        json(&run.join("checkpoint.json"))["state"]["progress"]["generation"],
        6
    );
}

// ---------------------------------------------------------------------------------------------
// Every optimiser, replicates
// ---------------------------------------------------------------------------------------------

/// The `[optimizer]` edits of a tiny run of each kind.
fn optimizer_edits(kind: &str) -> Vec<(&'static str, &'static str, String)> {
    let population = match kind {
        "cmaes" | "sep-cmaes" => "6",
        _ => "8",
    };
    vec![
        ("optimizer", "kind", format!("\"{kind}\"")),
        ("optimizer", "population", population.to_string()),
    ]
}

fn edits_of<'a>(
    list: &'a [(&'static str, &'static str, String)],
) -> Vec<(&'static str, &'static str, &'a str)> {
    list.iter().map(|(s, k, v)| (*s, *k, v.as_str())).collect()
}

#[test]
fn evolve_every_optimizer_is_the_same_on_any_threads_and_after_a_resume() {
    for kind in ["ga", "cmaes", "sep-cmaes", "openai-es"] {
        let dir = TempDir::new(&format!("evolve-kind-{kind}"));
        let edits = optimizer_edits(kind);
        let file = dir.write(
            "tiny.toml",
            &experiment(&dir.join("results"), &edits_of(&edits)),
        );
        let (one, two, resumed) = (dir.join("one"), dir.join("two"), dir.join("resumed"));
        evolve_new(&file, &one, &["--threads", "1"]);
        evolve_new(&file, &two, &["--threads", "2"]);
        evolve_new(&file, &resumed, &["--threads", "2", "--generations", "2"]);
        evolve_resume(
            &resumed,
            &["--threads", "1", "--generations", &GENERATIONS.to_string()],
        );
        for other in [&two, &resumed] {
            assert_eq!(curve(&one), curve(other), "{kind}: fitness.json");
            assert!(
                champion_bytes(&one) == champion_bytes(other),
                "{kind}: champion.json byte for byte"
            );
            assert_eq!(
                checkpoint_population(&one),
                checkpoint_population(other),
                "{kind}: the checkpoint's state"
            );
        }
        let checkpoint = json(&one.join("checkpoint.json"));
        assert_eq!(checkpoint["kind"], kind);
        assert_eq!(json(&one.join("run.json"))["optimizer"], kind);
    }
}

#[test]
fn evolve_refuses_a_key_of_another_optimizer_at_its_line() {
    let dir = TempDir::new("evolve-other-kind");
    for (kind, key) in [
        ("cmaes", "tournament_size"),
        ("ga", "sigma"),
        ("openai-es", "elites"),
    ] {
        let text = experiment(
            &dir.join("results"),
            &[
                ("optimizer", "kind", &format!("\"{kind}\"")),
                ("optimizer", key, "3"),
            ],
        );
        let file = dir.write("other.toml", &text);
        let never = dir.join("never");
        let out = ares([
            "evolve".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            never.as_os_str(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{kind} with {key}");
        let message = stderr(&out);
        let line = line_of(&text, &format!("{key} = 3"));
        assert!(
            message.contains(&format!("other.toml:{line}:"))
                && message.contains(&format!("key `optimizer.{key}`"))
                && message.contains(&format!("unknown field `{key}`"))
                && message.contains("expected one of"),
            "{message}"
        );
        assert!(!dir.join("never").exists(), "nothing written");
    }
}

#[test]
fn evolve_replicates_are_the_runs_of_their_seeds_alone() {
    let dir = TempDir::new("evolve-replicates");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let many = dir.join("many");
    let printed = evolve_ok(&[
        file.as_os_str(),
        "--out".as_ref(),
        many.as_os_str(),
        "--replicates".as_ref(),
        "3".as_ref(),
        "--seed".as_ref(),
        "5".as_ref(),
        "--quiet".as_ref(),
    ]);
    assert!(printed.contains("replicates  3 seeds 5..7"), "{printed}");
    let summary = json(&many.join("replicates.json"));
    assert_eq!(summary["seeds"], serde_json::json!([5, 6, 7]));
    assert_eq!(summary["runs"].as_array().unwrap().len(), 3);
    assert_eq!(summary["runs"][1]["folder"], "seed-6");
    assert_eq!(summary["runs"][1]["generations"], GENERATIONS);
    let alone = dir.join("alone");
    evolve_new(&file, &alone, &["--seed", "6"]);
    let six = many.join("seed-6");
    assert_eq!(curve(&six), curve(&alone));
    assert!(champion_bytes(&six) == champion_bytes(&alone));
    assert_eq!(checkpoint_population(&six), checkpoint_population(&alone));
    assert_ne!(curve(&six), curve(&many.join("seed-5")));
    // --resume resumes every replicate, to a new total.
    let resumed = evolve_ok(&[
        "--resume".as_ref(),
        many.as_os_str(),
        "--generations".as_ref(),
        "6".as_ref(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(resumed.matches("run folder").count(), 3, "{resumed}");
    let summary = json(&many.join("replicates.json"));
    assert!(
        summary["runs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["generations"] == 6),
        "{summary}"
    );
}

#[test]
fn evolve_resume_grows_a_replicates_study_by_the_next_seeds() {
    let dir = TempDir::new("evolve-replicates-grow");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let many = dir.join("many");
    evolve_new(&file, &many, &["--replicates", "2", "--seed", "5"]);
    let before = champion_bytes(&many.join("seed-5"));
    let grown = evolve_resume(&many, &["--replicates", "3"]);
    assert_eq!(grown.matches("run folder").count(), 3, "{grown}");
    let summary = json(&many.join("replicates.json"));
    assert_eq!(summary["seeds"], serde_json::json!([5, 6, 7]));
    assert_eq!(summary["runs"][2]["generations"], GENERATIONS);
    assert!(
        champion_bytes(&many.join("seed-5")) == before,
        "seed 5 untouched"
    );
    let alone = dir.join("alone");
    evolve_new(&file, &alone, &["--seed", "7"]);
    assert!(champion_bytes(&many.join("seed-7")) == champion_bytes(&alone));
    assert_eq!(curve(&many.join("seed-7")), curve(&alone));
    // Fewer than it holds, or a single run, is refused.
    for (folder, message) in [
        (&many, "holds 3 replicates; give a number from 3 to 10000"),
        (&alone, "is a single run, not a replicates folder"),
    ] {
        let out = ares([
            "evolve".as_ref(),
            "--resume".as_ref(),
            folder.as_os_str(),
            "--replicates".as_ref(),
            "2".as_ref(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains(message), "{}", stderr(&out));
    }
    assert!(!many.join("seed-8").exists());
}

#[test]
fn evolve_robot_step_budget_stops_the_run_and_run_json_counts_every_step() {
    let dir = TempDir::new("evolve-robot-steps");
    let budget = 12 * POPULATION * TRIALS * STEPS;
    let edits = [
        ("simulation", "stop_on_collision", "false"),
        ("optimizer", "generations", "1000"),
        ("optimizer", "robot_steps", &budget.to_string()),
    ];
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &edits));
    let run = dir.join("run");
    evolve_new(&file, &run, &["--threads", "2"]);
    let record = json(&run.join("run.json"));
    let e = &record["experiment"];
    assert_eq!(e["optimizer"]["robot_steps"], budget);
    let progress = &json(&run.join("checkpoint.json"))["state"]["progress"];
    let (evaluations, retests, cost) = (
        u64_of(&progress["evaluations"], "evaluations"),
        u64_of(&progress["retests"], "retests"),
        u64_of(&progress["cost"], "cost"),
    );
    let selection_trials = e["task"]["selection_trials"].as_u64().unwrap();
    let measure_trials = e["task"]["measure_trials"].as_u64().unwrap();
    // Trials never end early here, so the count is exact.
    let counted = STEPS * (evaluations * TRIALS + retests * selection_trials);
    assert_eq!(cost, counted, "the checkpoint's cost");
    assert!(cost >= budget, "{cost} >= {budget}");
    let generations = u64_of(&record["generations"], "generations");
    let candidates = e["task"]["selection_candidates"].as_u64().unwrap();
    let per_generation = STEPS * (POPULATION * TRIALS + selection_trials * candidates);
    assert!(
        cost - budget < per_generation && generations <= 12,
        "stopped at the generation that reached the budget: {generations} generations, {cost}"
    );
    assert_eq!(
        u64_of(&record["robot_steps"], "robot_steps"),
        counted + STEPS * measure_trials,
        "run.json counts the champion's measurement too"
    );
}
