//! End-to-end tests of `ares replay` and `ares validate`: tiny experiments are evolved by the
//! real binary into fresh temporary folders (always with `--quiet`, a few generations of short
//! trials), and their champions are replayed and validated. They check that a replay
//! reproduces the champion's recorded trials bit for bit (feedforward, recurrent and CTRNN
//! brains, mean and min combination) with a complete trace, that validation does not depend on
//! the thread count, what the default noise grid reports, that noise level 0 is noise-free and
//! that levels share their random numbers, that the reality-gap matrix holds each run's own
//! validations, and that bad champions, bad grids and bad arguments are refused as bad input
//! (exit code 2) without writing any file.

use super::evolve::snapshot;
use super::{
    Csv, TempDir, ares, ares_ok, assert_bad_input_run, assert_balanced_tags, read, stderr, stdout,
};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// Steps per trial, trials per evaluation, population and generations of the tiny experiment.
const STEPS: u64 = 100;
const TRIALS: u64 = 3;
const POPULATION: u64 = 8;
const GENERATIONS: u64 = 3;

/// Fresh trials per level (per cell of a matrix) in these tests.
const VALIDATION_TRIALS: u64 = 20;

/// The `[noise]` lines of a champion evolved with ARSim v1.1.9's noise.
pub(super) const NOISY: &str = "ir = 0.02\nodometer = 0.0001";
/// The `[noise]` lines of a champion evolved without noise.
const NOISE_FREE: &str = "ir = 0.0\nodometer = 0.0";

pub(super) const FEEDFORWARD: &str = "hidden = [2]";
const RECURRENT: &str = "kind = \"recurrent\"\nhidden = [2]";
const CTRNN: &str = "kind = \"ctrnn\"\nhidden = [3]";

/// The world's columns of a trace of the default robot (two IR sensors), before the neurons'.
const WORLD_COLUMNS: [&str; 21] = [
    "step",
    "time",
    "x",
    "y",
    "heading",
    "V",
    "phidot",
    "vx",
    "vy",
    "ir1",
    "ir2",
    "odo_x",
    "odo_y",
    "odo_heading",
    "sigL",
    "sigR",
    "tauL",
    "tauR",
    "omegaL",
    "omegaR",
    "collided",
];

/// A tiny experiment (default arena and robot: two IR sensors) whose default run folders go
/// under `output`, with these lines in its `[brain]`, `[task]` (besides `trials`) and `[noise]`
/// tables.
pub(super) fn experiment(output: &Path, brain: &str, task: &str, noise: &str) -> String {
    format!(
        "name = \"tiny\"\nseed = 7\noutput = '{}'\n\n\
         [simulation]\nsteps = {STEPS}\n\n\
         [brain]\n{brain}\n\n\
         [task]\ntrials = {TRIALS}\n{task}\n\n\
         [noise]\n{noise}\n\n\
         [optimizer]\nkind = \"ga\"\npopulation = {POPULATION}\ngenerations = {GENERATIONS}\n",
        output.display()
    )
}

/// The arguments as owned strings, for [`ares`] and [`ares_ok`].
pub(super) fn argv(parts: &[&dyn AsRef<OsStr>]) -> Vec<OsString> {
    parts.iter().map(|p| p.as_ref().to_os_string()).collect()
}

/// Evolves the tiny experiment into the new run folder `dir/name` and returns the folder.
pub(super) fn evolve(dir: &TempDir, name: &str, brain: &str, task: &str, noise: &str) -> PathBuf {
    let file = dir.write(
        &format!("{name}.toml"),
        &experiment(&dir.join("results"), brain, task, noise),
    );
    let run = dir.join(name);
    ares_ok(argv(&[&"evolve", &file, &"--out", &run, &"--quiet"]));
    assert!(run.join("champion.json").exists(), "{}", run.display());
    run
}

pub(super) fn json(path: &Path) -> Value {
    serde_json::from_str(&read(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub(super) fn f64_of(value: &Value, what: &str) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{what} is a number, got {value}"))
}

/// The names of the files of a folder (not recursive).
fn names(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("list {}: {e}", dir.display()))
        .map(|e| {
            e.expect("a folder entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect()
}

/// Asserts that the run folder `run` still holds exactly the files of `before`, unchanged.
fn assert_run_folder_untouched(run: &Path, before: &BTreeMap<String, Vec<u8>>) {
    let now = snapshot(run);
    assert_eq!(
        now.keys().collect::<Vec<_>>(),
        before.keys().collect::<Vec<_>>(),
        "files of {}",
        run.display()
    );
    assert!(now == *before, "no file of {} changed", run.display());
}

/// Runs `ares validate TARGET --trials N --quiet --out OUT EXTRA...`; returns stdout and the
/// JSON written.
pub(super) fn validate(target: &Path, out: &Path, trials: u64, extra: &[&str]) -> (String, Value) {
    let mut args = argv(&[
        &"validate",
        &target,
        &"--trials",
        &trials.to_string(),
        &"--quiet",
        &"--out",
        &out,
    ]);
    args.extend(extra.iter().map(OsString::from));
    let printed = ares_ok(args);
    (printed, json(out))
}

/// The levels of a validation.
fn levels(v: &Value) -> &[Value] {
    v["levels"].as_array().expect("levels is an array")
}

/// The one matched level of a validation.
pub(super) fn matched(v: &Value) -> &Value {
    let matched: Vec<&Value> = levels(v).iter().filter(|l| l["matched"] == true).collect();
    assert_eq!(matched.len(), 1, "exactly one matched level: {v}");
    matched[0]
}

/// Asserts that two summaries are equal field by field, floats bit for bit.
pub(super) fn assert_same_summary(a: &Value, b: &Value, what: &str) {
    let (ma, mb) = (
        a.as_object().expect("a summary is an object"),
        b.as_object().expect("a summary is an object"),
    );
    let keys: BTreeSet<&String> = ma.keys().collect();
    assert_eq!(keys, mb.keys().collect(), "{what}: the same fields");
    for key in keys {
        let (x, y) = (&ma[key], &mb[key]);
        let numbers = |v: &Value| -> Vec<u64> {
            match v {
                Value::Array(items) => items.iter().map(|i| f64_of(i, key).to_bits()).collect(),
                other => vec![f64_of(other, key).to_bits()],
            }
        };
        assert_eq!(numbers(x), numbers(y), "{what}: {key} is {x} and {y}");
    }
}

// ---------------------------------------------------------------------------------------------
// ares replay: the recorded trials, bit for bit
// ---------------------------------------------------------------------------------------------

/// Replays every trial of the champion's evaluation in `run` and checks each gives the
/// recorded outcome bit for bit, and that they combine (mean, or min if `min`) to the
/// champion's fitness exactly.
fn assert_replays_reproduce_the_evaluation(dir: &TempDir, run: &Path, min: bool) {
    let champion = json(&run.join("champion.json"));
    let trials = champion["trials"].as_array().expect("champion trials");
    assert_eq!(trials.len() as u64, TRIALS, "one outcome per trial");
    let generation = &champion["generation"];
    let mut fitnesses = Vec::new();
    for (k, recorded) in trials.iter().enumerate() {
        let file = dir.join(&format!("trial-{k}.json"));
        let printed = ares_ok(argv(&[
            &"replay",
            &run,
            &"--trial",
            &k.to_string(),
            &"--json",
            &file,
        ]));
        let doc = json(&file);
        let now = f64_of(&doc["outcome"]["fitness"], "outcome.fitness");
        let then = f64_of(&recorded["fitness"], "trials[k].fitness");
        assert_eq!(
            now.to_bits(),
            then.to_bits(),
            "trial {k}: replayed fitness {now} vs recorded {then}"
        );
        assert_eq!(doc["outcome"], *recorded, "trial {k}: the whole outcome");
        assert_eq!(
            doc["recorded"], *recorded,
            "trial {k}: the recorded outcome"
        );
        assert_eq!(doc["trial"], k as u64);
        assert!(doc["fresh_seed"].is_null(), "{}", doc["fresh_seed"]);
        assert_eq!(doc["ares_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(
            doc["champion"],
            run.join("champion.json").display().to_string()
        );
        assert!(
            printed.contains(&format!(
                "trial {k} of the evaluation in generation {generation}"
            )),
            "{printed}"
        );
        assert!(
            printed.contains(&format!("fitness {now} ")),
            "the summary gives the fitness: {printed}"
        );
        assert!(
            printed.contains(&format!("recorded fitness {then} (identical)")),
            "{printed}"
        );
        assert!(!printed.contains("DIFFERENT"), "{printed}");
        fitnesses.push(now);
    }
    let combined = if min {
        fitnesses.iter().copied().fold(f64::INFINITY, f64::min)
    } else {
        fitnesses.iter().sum::<f64>() / fitnesses.len() as f64
    };
    let fitness = f64_of(&champion["fitness"], "champion fitness");
    assert_eq!(
        combined.to_bits(),
        fitness.to_bits(),
        "the trials combine to the champion's fitness: {combined} vs {fitness}"
    );
}

#[test]
fn replay_reproduces_the_recorded_trials_bit_for_bit() {
    let dir = TempDir::new("replay-exact");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    assert_replays_reproduce_the_evaluation(&dir, &run, false);
    assert_run_folder_untouched(&run, &before);
}

#[test]
fn replay_reproduces_the_recorded_trials_combined_by_min() {
    let dir = TempDir::new("replay-min");
    let run = evolve(&dir, "run", FEEDFORWARD, "combine = \"min\"", NOISY);
    assert_eq!(
        json(&run.join("champion.json"))["experiment"]["task"]["combine"],
        "min"
    );
    assert_replays_reproduce_the_evaluation(&dir, &run, true);
}

#[test]
fn replay_reproduces_the_recorded_trials_of_a_recurrent_brain() {
    let dir = TempDir::new("replay-recurrent");
    let run = evolve(&dir, "run", RECURRENT, "", NOISY);
    assert_replays_reproduce_the_evaluation(&dir, &run, false);
}

#[test]
fn replay_reproduces_the_recorded_trials_of_a_ctrnn_brain() {
    let dir = TempDir::new("replay-ctrnn");
    let run = evolve(&dir, "run", CTRNN, "", NOISY);
    assert_replays_reproduce_the_evaluation(&dir, &run, false);
}

// ---------------------------------------------------------------------------------------------
// ares replay: the trace
// ---------------------------------------------------------------------------------------------

/// Checks the rows of a trace against the trial's outcome: one row per step run plus row 0, a
/// run cut short only by a collision, and `collided` = 1 in the last row only, iff the outcome
/// says so.
fn assert_rows_match_outcome(csv: &Csv, outcome: &Value, what: &str) {
    let n = csv.rows.len();
    let steps = outcome["steps"].as_u64().expect("outcome.steps");
    assert_eq!(
        n as u64,
        steps + 1,
        "{what}: row 0 plus one row per step run"
    );
    assert!(n as u64 <= STEPS + 1, "{what}: {n} rows");
    let (step, collided) = (csv.col("step"), csv.col("collided"));
    for (i, row) in csv.rows.iter().enumerate() {
        assert_eq!(row[step], i.to_string(), "{what}: step of row {i}");
    }
    for r in 0..n - 1 {
        assert_eq!(
            csv.rows[r][collided], "0",
            "{what}: row {r} did not collide"
        );
    }
    let last = &csv.rows[n - 1][collided];
    if outcome["collided"] == true {
        assert_eq!(last, "1", "{what}: the last row collided");
    } else {
        assert_eq!(last, "0", "{what}: no collision");
        assert_eq!(
            n as u64,
            STEPS + 1,
            "{what}: a trial without collision runs to its end"
        );
    }
}

/// Checks the trace outputs of a replay of the champion in `run`, whose network has the
/// neurons `neurons`: CSV columns and rows, the JSON record, the SVG; fresh trials with
/// `--seed`, reproducible and different from the recorded ones; and a trace cut by a
/// collision.
fn assert_replay_trace(dir: &TempDir, run: &Path, neurons: &[&str]) {
    let (csv_file, json_file, svg_file) = (
        dir.join("trial0.csv"),
        dir.join("trial0.json"),
        dir.join("trial0.svg"),
    );
    let printed = ares_ok(argv(&[
        &"replay", &run, &"--csv", &csv_file, &"--json", &json_file, &"--svg", &svg_file,
    ]));
    assert!(printed.contains("(identical)"), "{printed}");
    let text = read(&csv_file);
    let csv = Csv::parse(&text);
    let mut columns: Vec<&str> = WORLD_COLUMNS.to_vec();
    columns.extend_from_slice(neurons);
    assert_eq!(csv.header, columns, "world columns, then one per neuron");
    let doc = json(&json_file);
    assert_rows_match_outcome(&csv, &doc["outcome"], "trial 0");
    // Every cell is a finite number, and the JSON record holds the same table.
    let record = &doc["record"];
    assert_eq!(record["columns"], serde_json::json!(columns));
    let values = record["values"].as_array().expect("record.values");
    assert_eq!(values.len(), csv.rows.len() * columns.len());
    for (i, row) in csv.rows.iter().enumerate() {
        for (j, cell) in row.iter().enumerate() {
            let v: f64 = cell
                .parse()
                .unwrap_or_else(|e| panic!("row {i} column {}: {cell:?}: {e}", columns[j]));
            assert!(v.is_finite(), "row {i} column {}: {cell}", columns[j]);
            assert_eq!(
                f64_of(&values[i * columns.len() + j], "a record value").to_bits(),
                v.to_bits(),
                "row {i} column {}",
                columns[j]
            );
        }
    }
    // The neurons are active: some activation is not 0.
    let active = neurons.iter().any(|n| {
        let j = csv.col(n);
        csv.rows.iter().any(|r| r[j] != "0")
    });
    assert!(active, "some neuron is active in the trace");

    let svg = read(&svg_file);
    assert!(svg.starts_with("<svg"), "the SVG starts with <svg");
    assert!(
        svg.trim_end().ends_with("</svg>"),
        "the SVG ends with </svg>"
    );
    assert_balanced_tags(&svg);
    for id in ["arena", "path", "robot"] {
        assert!(svg.contains(&format!(r#"id="{id}""#)), "the SVG has {id}");
    }

    // A fresh trial: its own start, reproducible, not recorded.
    let fresh = |seed: u64, name: &str| -> (String, String, Value) {
        let (csv, json_file) = (
            dir.join(&format!("{name}.csv")),
            dir.join(&format!("{name}.json")),
        );
        let printed = ares_ok(argv(&[
            &"replay",
            &run,
            &"--seed",
            &seed.to_string(),
            &"--csv",
            &csv,
            &"--json",
            &json_file,
        ]));
        (printed, read(&csv), json(&json_file))
    };
    let (printed, a, doc) = fresh(5, "seed5a");
    let (_, b, _) = fresh(5, "seed5b");
    let (_, c, _) = fresh(6, "seed6");
    assert!(a == b, "the same --seed twice gives identical CSVs");
    assert!(
        a != text,
        "--seed 5 gives another trace than the recorded trial 0"
    );
    assert!(a != c, "--seed 5 and --seed 6 give different traces");
    assert!(
        printed.contains("fresh trial 0 (seed 5)"),
        "the summary names the fresh trial: {printed}"
    );
    assert!(!printed.contains("recorded"), "{printed}");
    assert!(
        doc["recorded"].is_null(),
        "a fresh trial has no recorded outcome"
    );
    assert_eq!(doc["fresh_seed"], 5);
    assert_eq!(doc["trial"], 0);
    let fresh_csv = Csv::parse(&a);
    assert_eq!(fresh_csv.header, columns);
    assert_rows_match_outcome(&fresh_csv, &doc["outcome"], "seed 5");

    // A trace cut short by a collision (a third of the fresh trials collide or so): it ends
    // with the colliding step (stop_on_collision).
    let collision = (1..=60u64).find_map(|seed| {
        let (_, text, doc) = fresh(seed, "search");
        let outcome = &doc["outcome"];
        let early = outcome["steps"].as_u64().is_some_and(|s| s < STEPS);
        (outcome["collided"] == true && early).then_some((seed, text, doc))
    });
    let (seed, text, doc) =
        collision.expect("some fresh trial of seeds 1 to 60 ends early with a collision");
    let csv = Csv::parse(&text);
    assert!(
        (csv.rows.len() as u64) < STEPS + 1,
        "seed {seed}: cut short"
    );
    assert_rows_match_outcome(&csv, &doc["outcome"], &format!("seed {seed}"));
}

#[test]
fn replay_trace_of_a_feedforward_brain() {
    let dir = TempDir::new("replay-trace");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    assert_replay_trace(&dir, &run, &["h1.1", "h1.2", "out_left", "out_right"]);
    assert_run_folder_untouched(&run, &before);
}

#[test]
fn replay_trace_of_a_recurrent_brain() {
    let dir = TempDir::new("replay-trace-recurrent");
    let run = evolve(
        &dir,
        "run",
        "kind = \"recurrent\"\nhidden = [2, 1]",
        "",
        NOISY,
    );
    assert_replay_trace(
        &dir,
        &run,
        &["h1.1", "h1.2", "h2.1", "out_left", "out_right"],
    );
}

#[test]
fn replay_trace_of_a_ctrnn_brain() {
    let dir = TempDir::new("replay-trace-ctrnn");
    let run = evolve(&dir, "run", CTRNN, "", NOISY);
    assert_replay_trace(&dir, &run, &["n1", "n2", "n3", "out_left", "out_right"]);
}

// ---------------------------------------------------------------------------------------------
// ares validate: reproducibility and the default grid
// ---------------------------------------------------------------------------------------------

#[test]
fn validate_does_not_depend_on_threads() {
    let dir = TempDir::new("validate-threads");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    let (one, _) = validate(&run, &a, VALIDATION_TRIALS, &["--threads", "1"]);
    let (two, _) = validate(&run, &b, VALIDATION_TRIALS, &["--threads", "2"]);
    assert!(
        std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
        "the validation JSON is byte-identical on 1 and 2 threads"
    );
    let (svg_a, svg_b) = (dir.join("a.svg"), dir.join("b.svg"));
    assert!(svg_a.exists() && svg_b.exists(), "a plot beside each JSON");
    assert_eq!(read(&svg_a), read(&svg_b), "the plots are identical too");
    assert!(one.contains("1 threads"), "{one}");
    assert!(two.contains("2 threads"), "{two}");
    for (printed, json_file, svg_file) in [(&one, &a, &svg_a), (&two, &b, &svg_b)] {
        assert!(
            printed.contains(&format!(
                "wrote {} and {}",
                json_file.display(),
                svg_file.display()
            )),
            "{printed}"
        );
    }
    // Nothing goes into the run folder when --out is given.
    assert_run_folder_untouched(&run, &before);
}

/// A robot with light sensors but no laser: its evolved noise lists `light` at its level and
/// `laser` at 0, and the x1 level is the matched one.
#[test]
fn validate_matches_x1_for_a_robot_with_light_sensors() {
    let dir = TempDir::new("validate-light");
    let noise = format!("{NOISY}\nlight = 0.01\n\n[[robot.light_sensors]]\nangle = 0.3");
    let run = evolve(&dir, "run", FEEDFORWARD, "", &noise);
    let (_, v) = validate(&run, &dir.join("v.json"), VALIDATION_TRIALS, &[]);
    assert_eq!(v["evolved_noise"]["light"], 0.01);
    assert_eq!(v["evolved_noise"]["laser"], 0.0);
    assert_eq!(matched(&v)["label"], "x1");
}

#[test]
fn validate_default_grid_has_five_levels_with_x1_matched() {
    let dir = TempDir::new("validate-grid");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let out = dir.join("v.json");
    let (printed, v) = validate(&run, &out, VALIDATION_TRIALS, &[]);
    let champion = json(&run.join("champion.json"));
    assert_eq!(v["format"], "ares-validation-1");
    assert_eq!(v["ares_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(
        v["champion"],
        run.join("champion.json").display().to_string()
    );
    assert_eq!(v["experiment"], "tiny");
    assert_eq!(v["task"], "obstacle-avoidance");
    assert_eq!(v["seed"], 7);
    assert_eq!(v["trials"], VALIDATION_TRIALS);
    let evolved = &v["evolved_noise"];
    assert_eq!(*evolved, champion["experiment"]["noise"]);
    assert_eq!(evolved["ir"], 0.02);
    assert_eq!(evolved["odometer"], 0.0001);

    let levels = levels(&v);
    let labels: Vec<&str> = levels
        .iter()
        .map(|l| l["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["x0", "x0.5", "x1", "x2", "x4"]);
    for (level, scale) in levels.iter().zip([0.0, 0.5, 1.0, 2.0, 4.0]) {
        let label = &level["label"];
        assert_eq!(level["scale"], scale, "{label}");
        for source in ["ir", "odometer", "compass", "motor"] {
            let sigma = f64_of(&evolved[source], source) * scale;
            assert_eq!(level["noise"][source], sigma, "{label} {source}");
        }
        assert_eq!(
            level["matched"],
            scale == 1.0,
            "{label}: only x1 is matched"
        );
        let s = &level["summary"];
        assert_eq!(s["trials"], VALIDATION_TRIALS, "{label}");
        let num = |k: &str| f64_of(&s[k], k);
        let (mean, lo, hi) = (
            num("mean"),
            f64_of(&s["ci95"][0], "lo"),
            f64_of(&s["ci95"][1], "hi"),
        );
        assert_eq!(s["ci95"].as_array().map(Vec::len), Some(2), "{label}");
        assert!(lo <= mean && mean <= hi, "{label}: {lo} <= {mean} <= {hi}");
        assert!(num("min") <= mean && mean <= num("max"), "{label}: {s}");
        assert!(num("std") >= 0.0, "{label}: {s}");
        assert!(
            (0.0..=1.0).contains(&num("min")),
            "{label}: fitness in [0, 1]"
        );
        assert!(
            (0.0..=1.0).contains(&num("max")),
            "{label}: fitness in [0, 1]"
        );
        assert!((0.0..=1.0).contains(&num("collision_rate")), "{label}: {s}");
        assert!((0.0..=1.0).contains(&num("success")), "{label}: {s}");
    }
    assert_eq!(matched(&v)["label"], "x1");

    // The table: one row per level, the matched one marked.
    for label in labels {
        assert!(
            printed.lines().any(|l| l.starts_with(&format!("{label} "))),
            "a row for {label}:\n{printed}"
        );
    }
    assert_eq!(printed.matches("(matched)").count(), 1, "{printed}");
    assert!(printed.contains("x1 (matched)"), "{printed}");
    assert!(
        printed.contains(&format!("{VALIDATION_TRIALS} fresh trials per level")),
        "{printed}"
    );

    // The plot.
    let svg = read(&out.with_extension("svg"));
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_balanced_tags(&svg);
}

// ---------------------------------------------------------------------------------------------
// ares validate: noise level 0 and common random numbers
// ---------------------------------------------------------------------------------------------

#[test]
fn validate_noise_zero_is_noise_free() {
    let dir = TempDir::new("validate-zero");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let (z1, z2, sources) = (dir.join("z1.json"), dir.join("z2.json"), dir.join("s.json"));
    let (_, zero) = validate(&run, &z1, VALIDATION_TRIALS, &["--noise", "0"]);
    validate(&run, &z2, VALIDATION_TRIALS, &["--noise", "0"]);
    assert!(
        std::fs::read(&z1).unwrap() == std::fs::read(&z2).unwrap(),
        "--noise 0 twice gives byte-identical results"
    );
    let (_, per_source) = validate(
        &run,
        &sources,
        VALIDATION_TRIALS,
        &["--noise", "ir=0,odometer=0,compass=0,motor=0"],
    );
    let (z, p) = (levels(&zero), levels(&per_source));
    assert_eq!((z.len(), p.len()), (1, 1), "one level each");
    assert_eq!(z[0]["label"], "x0");
    assert_eq!(z[0]["scale"], 0.0);
    assert_eq!(p[0]["label"], "ir=0,odometer=0,compass=0,motor=0");
    assert!(p[0]["scale"].is_null(), "a per-source level has no scale");
    let silent = serde_json::json!({"ir": 0.0, "odometer": 0.0, "compass": 0.0, "motor": 0.0, "light": 0.0, "laser": 0.0, "ir_gain": 0.0, "motor_gain": 0.0});
    assert_eq!(z[0]["noise"], silent);
    assert_eq!(p[0]["noise"], silent);
    assert_eq!(
        z[0]["matched"], false,
        "the champion was evolved with noise"
    );
    assert_eq!(p[0]["matched"], false);
    assert_same_summary(
        &z[0]["summary"],
        &p[0]["summary"],
        "x0 and every source at 0",
    );

    // The same champion, its file edited to say it was evolved without noise: its matched
    // level is x0, and it is the noisy champion's --noise 0.
    let mut champion = json(&run.join("champion.json"));
    let e = &mut champion["experiment"];
    e["noise"] = silent.clone();
    for sensor in e["robot"]["ir_sensors"].as_array_mut().unwrap() {
        sensor["noise"] = 0.0.into();
    }
    e["robot"]["odometer"]["noise"] = 0.0.into();
    let quiet = dir.write(
        "quiet.json",
        &serde_json::to_string_pretty(&champion).unwrap(),
    );
    let (_, v) = validate(&quiet, &dir.join("quiet-v.json"), VALIDATION_TRIALS, &[]);
    assert_eq!(v["evolved_noise"], silent);
    let m = matched(&v);
    assert_eq!(m["label"], "x0");
    assert_eq!(m["noise"], silent);
    assert_same_summary(&m["summary"], &z[0]["summary"], "noise-free champion's x0");
    // Its grid scales ARSim v1.1.9's noise instead.
    let x1 = &levels(&v)[2];
    assert_eq!(x1["label"], "x1");
    assert_eq!(
        x1["noise"],
        serde_json::json!({"ir": 0.02, "odometer": 0.0001, "compass": 0.0, "motor": 0.0, "light": 0.0, "laser": 0.0, "ir_gain": 0.0, "motor_gain": 0.0})
    );
    assert_eq!(x1["matched"], false);

    // Noise matters: the noisy champion's default grid differs from x0 somewhere.
    let (_, grid) = validate(&run, &dir.join("grid.json"), VALIDATION_TRIALS, &[]);
    assert_same_summary(&levels(&grid)[0]["summary"], &z[0]["summary"], "default x0");
    assert!(
        levels(&grid)[1..]
            .iter()
            .any(|l| l["summary"] != z[0]["summary"]),
        "some noisy level differs from the noise-free one"
    );
}

#[test]
fn validate_matched_level_of_a_noise_free_champion_is_noise_zero() {
    let dir = TempDir::new("validate-noise-free");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISE_FREE);
    let (_, grid) = validate(&run, &dir.join("grid.json"), VALIDATION_TRIALS, &[]);
    let (_, zero) = validate(
        &run,
        &dir.join("zero.json"),
        VALIDATION_TRIALS,
        &["--noise", "0"],
    );
    let labels: Vec<&str> = levels(&grid)
        .iter()
        .map(|l| l["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["x0", "x0.5", "x1", "x2", "x4"]);
    let m = matched(&grid);
    assert_eq!(m["label"], "x0", "a noise-free champion's own noise is x0");
    let z = &levels(&zero)[0];
    assert_eq!(z["matched"], true);
    assert_eq!(m["noise"], z["noise"]);
    assert_same_summary(&m["summary"], &z["summary"], "matched x0 and --noise 0");
}

#[test]
fn validate_levels_share_their_random_numbers() {
    let dir = TempDir::new("validate-crn");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let (_, grid) = validate(&run, &dir.join("grid.json"), VALIDATION_TRIALS, &[]);
    let all = levels(&grid);
    for l in all {
        assert_eq!(l["summary"]["trials"], VALIDATION_TRIALS, "{}", l["label"]);
    }
    assert_ne!(
        all[0]["summary"]["std"], all[4]["summary"]["std"],
        "the spread of x0 and x4 differs"
    );
    // The same level twice: the same trials, the same summary; and the same as x1 of the
    // default grid, wherever a level sits in its grid.
    let (_, twice) = validate(
        &run,
        &dir.join("twice.json"),
        VALIDATION_TRIALS,
        &["--noise", "1,1"],
    );
    let pair = levels(&twice);
    assert_eq!(pair.len(), 2);
    for l in pair {
        assert_eq!(l["label"], "x1");
        assert_eq!(l["matched"], true);
        assert_eq!(l["noise"], all[2]["noise"]);
        assert_same_summary(&l["summary"], &all[2]["summary"], "--noise 1,1 and x1");
    }
    assert_same_summary(&pair[0]["summary"], &pair[1]["summary"], "--noise 1,1");
    // Trial i is the same trial whatever the count: the trial of `--trials 1` is the first of
    // `--trials 2`.
    let summary = |trials: u64| {
        let file = dir.join(&format!("n{trials}.json"));
        let (_, v) = validate(&run, &file, trials, &["--noise", "1"]);
        levels(&v)[0]["summary"].clone()
    };
    let (one, two) = (summary(1), summary(2));
    let num = |s: &Value, k: &str| f64_of(&s[k], k);
    let first = num(&one, "mean");
    assert_eq!(one["trials"], 1);
    assert_eq!(one["std"], 0.0, "one trial has no spread");
    assert_eq!(num(&one, "min").to_bits(), first.to_bits());
    assert_eq!(num(&one, "max").to_bits(), first.to_bits());
    let (lo, hi) = (num(&two, "min"), num(&two, "max"));
    let second = if first.to_bits() == lo.to_bits() {
        hi
    } else {
        assert_eq!(
            first.to_bits(),
            hi.to_bits(),
            "trial 0 is one of the two: {two}"
        );
        lo
    };
    assert_eq!(
        num(&two, "mean").to_bits(),
        ((first + second) / 2.0).to_bits(),
        "the mean of trials 0 and 1"
    );
}

// ---------------------------------------------------------------------------------------------
// ares validate --matrix
// ---------------------------------------------------------------------------------------------

#[test]
fn validate_matrix_holds_each_runs_own_validations() {
    let dir = TempDir::new("validate-matrix");
    let runs = [
        evolve(&dir, "zero", FEEDFORWARD, "", NOISE_FREE),
        evolve(&dir, "ir002", FEEDFORWARD, "", "ir = 0.02"),
        evolve(&dir, "ir004", FEEDFORWARD, "", "ir = 0.04"),
    ];
    let before = runs.each_ref().map(|r| snapshot(r));
    let out = dir.join("m.json");
    let printed = ares_ok(argv(&[
        &"validate",
        &"--matrix",
        &runs[0],
        &runs[1],
        &runs[2],
        &"--trials",
        &VALIDATION_TRIALS.to_string(),
        &"--quiet",
        &"--out",
        &out,
    ]));
    assert!(
        printed.contains(&format!("wrote {}", out.display())),
        "{printed}"
    );
    for label in ["zero", "ir002", "ir004"] {
        assert!(
            printed.lines().any(|l| l.starts_with(label)),
            "a row for {label}:\n{printed}"
        );
    }
    let m = json(&out);
    assert_eq!(m["format"], "ares-reality-gap-1");
    assert_eq!(m["ares_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(m["trials"], VALIDATION_TRIALS);
    let listed = m["runs"].as_array().expect("runs");
    assert_eq!(listed.len(), 3);
    for ((r, run), ir) in listed.iter().zip(&runs).zip([0.0, 0.02, 0.04]) {
        assert_eq!(r["label"], *run.file_name().unwrap().to_string_lossy());
        assert_eq!(
            r["champion"],
            run.join("champion.json").display().to_string()
        );
        assert_eq!(
            r["evolved_noise"],
            serde_json::json!({"ir": ir, "odometer": 0.0, "compass": 0.0, "motor": 0.0, "light": 0.0, "laser": 0.0, "ir_gain": 0.0, "motor_gain": 0.0})
        );
        assert_eq!(
            r["evolved_noise"],
            json(&run.join("champion.json"))["experiment"]["noise"]
        );
    }
    let cells = m["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 3, "one row per run");
    for row in cells {
        assert_eq!(row.as_array().map(Vec::len), Some(3), "one column per run");
    }
    // Each row is its run validated at every run's evolved noise ...
    let grid = listed
        .iter()
        .map(|r| {
            let n = &r["evolved_noise"];
            format!(
                "ir={},odometer={},compass={},motor={}",
                n["ir"], n["odometer"], n["compass"], n["motor"]
            )
        })
        .collect::<Vec<_>>()
        .join(";");
    for (i, run) in runs.iter().enumerate() {
        let (_, v) = validate(
            run,
            &dir.join(&format!("row{i}.json")),
            VALIDATION_TRIALS,
            &["--noise", &grid],
        );
        let row = levels(&v);
        assert_eq!(row.len(), 3);
        for (j, level) in row.iter().enumerate() {
            assert_eq!(level["noise"], listed[j]["evolved_noise"]);
            assert_eq!(level["matched"], i == j, "cell ({i}, {j})");
            assert_same_summary(&cells[i][j], &level["summary"], &format!("cell ({i}, {j})"));
        }
        // ... and its diagonal cell is the matched level of its default validation.
        let (_, v) = validate(
            run,
            &dir.join(&format!("default{i}.json")),
            VALIDATION_TRIALS,
            &[],
        );
        let own = matched(&v);
        assert_eq!(own["label"], if i == 0 { "x0" } else { "x1" });
        assert_same_summary(
            &cells[i][i],
            &own["summary"],
            &format!("diagonal cell ({i}, {i})"),
        );
    }
    for (run, before) in runs.iter().zip(&before) {
        assert_run_folder_untouched(run, before);
    }
}

// ---------------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------------

/// Runs `ares ARGS`, checks it is refused as bad input with one `error:` line holding every
/// string of `expected`, and that none of `outputs` exists afterwards; returns the line.
pub(super) fn assert_refused(args: &[OsString], expected: &[&str], outputs: &[&Path]) -> String {
    let refs: Vec<&OsStr> = args.iter().map(OsString::as_os_str).collect();
    let line = assert_bad_input_run(&refs, expected);
    for out in outputs {
        assert!(!out.exists(), "{} was written for {args:?}", out.display());
    }
    line
}

/// `ares validate TARGET --quiet --out DIR/out.json EXTRA...` (with `--trials 5` unless `extra`
/// gives a count) is refused as bad input naming every string of `expected`, without writing
/// out.json or out.svg.
fn assert_validate_refused(
    dir: &TempDir,
    target: &Path,
    extra: &[&str],
    expected: &[&str],
) -> String {
    let (out, svg) = (dir.join("out.json"), dir.join("out.svg"));
    let mut args = argv(&[&"validate", &target, &"--quiet", &"--out", &out]);
    if !extra.contains(&"--trials") {
        args.extend(argv(&[&"--trials", &"5"]));
    }
    args.extend(extra.iter().map(OsString::from));
    assert_refused(&args, expected, &[&out, &svg])
}

/// `ares replay TARGET EXTRA... --csv/--json/--svg DIR/replay.*` is refused as bad input
/// naming every string of `expected`, without writing any of the three.
fn assert_replay_refused(
    dir: &TempDir,
    target: &Path,
    extra: &[&str],
    expected: &[&str],
) -> String {
    let (csv, json_file, svg) = (
        dir.join("replay.csv"),
        dir.join("replay.json"),
        dir.join("replay.svg"),
    );
    let mut args = argv(&[&"replay", &target]);
    args.extend(extra.iter().map(OsString::from));
    args.extend(argv(&[
        &"--csv", &csv, &"--json", &json_file, &"--svg", &svg,
    ]));
    assert_refused(&args, expected, &[&csv, &json_file, &svg])
}

#[test]
fn validate_and_replay_refuse_bad_champions() {
    let dir = TempDir::new("validate-bad-champion");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    let champion = json(&run.join("champion.json"));
    let version = env!("CARGO_PKG_VERSION");

    // Written by another ares version.
    let mut other = champion.clone();
    other["ares_version"] = "0.0.1".into();
    let old = dir.write("old.json", &serde_json::to_string_pretty(&other).unwrap());
    let shown = old.display().to_string();
    let expected = [
        shown.as_str(),
        "written by ares 0.0.1",
        &format!("this is ares {version}"),
    ];
    for line in [
        assert_validate_refused(&dir, &old, &[], &expected),
        assert_replay_refused(&dir, &old, &[], &expected),
    ] {
        assert!(line.starts_with(&format!("error: {shown}: ")), "{line}");
    }

    // Its embedded experiment does not check.
    let mut broken = champion.clone();
    broken["experiment"]["optimizer"]["population"] = 1.into();
    let broken = dir.write(
        "broken.json",
        &serde_json::to_string_pretty(&broken).unwrap(),
    );
    let shown = broken.display().to_string();
    let expected = [
        shown.as_str(),
        "embedded experiment does not check",
        "optimizer.population",
        "at least 2",
    ];
    assert_validate_refused(&dir, &broken, &[], &expected);
    assert_replay_refused(&dir, &broken, &[], &expected);

    // Not JSON at all.
    let text = dir.write("text.json", "this is not a champion\n");
    let shown = text.display().to_string();
    let expected = [shown.as_str(), "not an ares champion file"];
    assert_validate_refused(&dir, &text, &[], &expected);
    assert_replay_refused(&dir, &text, &[], &expected);

    // A run folder that does not exist, and one without a champion.
    let missing = dir.join("no-such-run");
    let shown = missing.display().to_string();
    assert_validate_refused(&dir, &missing, &[], &[&shown, "cannot read"]);
    assert_replay_refused(&dir, &missing, &[], &[&shown, "cannot read"]);
    assert!(!missing.exists());
    let empty = dir.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let shown = empty.join("champion.json").display().to_string();
    assert_validate_refused(&dir, &empty, &[], &[&shown, "cannot read"]);
    assert!(names(&empty).is_empty(), "nothing written into the folder");

    assert_run_folder_untouched(&run, &before);
    let expected: BTreeSet<String> = [
        "broken.json",
        "empty",
        "old.json",
        "run",
        "run.toml",
        "text.json",
    ]
    .map(String::from)
    .into();
    assert_eq!(names(&dir.0), expected, "no output file anywhere");
}

#[test]
fn validate_refuses_bad_noise_grids() {
    let dir = TempDir::new("validate-bad-noise");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    let cases: [(&str, &[&str]); 7] = [
        ("-1", &["--noise", "\"-1\"", "finite numbers >= 0"]),
        ("nan", &["--noise", "\"nan\"", "finite numbers >= 0"]),
        ("1,inf", &["--noise", "\"inf\"", "finite numbers >= 0"]),
        ("ir=abc", &["--noise", "ir \"abc\" is not a number"]),
        (
            "sonar=0.1",
            &["--noise", "\"sonar\"", "ir, odometer, compass, motor"],
        ),
        ("ir=-0.02", &["--noise", "\"-0.02\"", "finite numbers >= 0"]),
        ("", &["--noise", "empty"]),
    ];
    for (grid, expected) in cases {
        // Written `--noise=GRID`, so that a grid starting with '-' is taken as a value.
        assert_validate_refused(&dir, &run, &[&format!("--noise={grid}")], expected);
    }
    // `--noise -1`, as two arguments: the argument parser takes -1 for an option and refuses
    // it (exit code 2, no output), with its usage text.
    let out = dir.join("out.json");
    let args = argv(&[
        &"validate",
        &run,
        &"--quiet",
        &"--out",
        &out,
        &"--noise",
        &"-1",
    ]);
    let refused = ares(&args);
    let err = stderr(&refused);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(stdout(&refused), "");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.lines().next().unwrap().contains("-1"), "{err}");
    assert!(!out.exists() && !out.with_extension("svg").exists());
    assert_run_folder_untouched(&run, &before);
}

#[test]
fn validate_refuses_bad_counts_and_targets() {
    let dir = TempDir::new("validate-bad-counts");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    let other = evolve(&dir, "other", FEEDFORWARD, "", NOISE_FREE);
    let before_other = snapshot(&other);
    let line = assert_validate_refused(&dir, &run, &["--trials", "0"], &["--trials 0"]);
    assert!(line.contains("from 1 to 1000000 trials"), "{line}");
    // So many trials that their outcomes would not fit in memory: refused before any work.
    let huge = u64::MAX.to_string();
    let line = assert_validate_refused(&dir, &run, &["--trials", &huge], &["--trials 1844"]);
    assert!(line.contains("from 1 to 1000000 trials"), "{line}");
    let line = assert_validate_refused(&dir, &run, &["--threads", "0"], &["--threads 0"]);
    assert!(line.contains("at least 1 thread"), "{line}");
    // Two champions without --matrix.
    let other_arg = other.display().to_string();
    assert_validate_refused(&dir, &run, &[&other_arg], &["2 champions", "--matrix"]);
    // --matrix with one run, and with a noise grid.
    assert_validate_refused(
        &dir,
        &run,
        &["--matrix"],
        &["--matrix", "at least 2 runs", "1 given"],
    );
    assert_validate_refused(
        &dir,
        &run,
        &["--matrix", &other_arg, "--noise", "0"],
        &["--noise", "--matrix"],
    );
    // --matrix with a run that is not one.
    let missing = dir.join("no-such-run");
    let missing_arg = missing.display().to_string();
    assert_validate_refused(&dir, &run, &["--matrix", &missing_arg], &[&missing_arg]);
    // The default outputs were not written either.
    assert_run_folder_untouched(&run, &before);
    assert_run_folder_untouched(&other, &before_other);
    assert!(!dir.join("matrix.json").exists());
}

#[test]
fn replay_refuses_a_trial_the_evaluation_did_not_have() {
    let dir = TempDir::new("replay-bad-trial");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    for trial in ["99", &TRIALS.to_string()] {
        let line = assert_replay_refused(
            &dir,
            &run,
            &["--trial", trial],
            &[
                &format!("--trial {trial}"),
                &format!("had {TRIALS} trials"),
                &format!("0 to {}", TRIALS - 1),
                "--trials-seed K",
            ],
        );
        assert!(
            line.starts_with(&format!("error: --trial {trial}:")),
            "{line}"
        );
    }
    // With --trials-seed (or the older --seed) the index is that of the fresh trial: any is
    // fine.
    let printed = ares_ok(argv(&[&"replay", &run, &"--trial", &"99", &"--seed", &"3"]));
    assert!(printed.contains("fresh trial 99 (seed 3)"), "{printed}");
    let printed = ares_ok(argv(&[
        &"replay",
        &run,
        &"--trial",
        &"99",
        &"--trials-seed",
        &"3",
    ]));
    assert!(
        printed.contains("validation trial 99 (trials seed 3)"),
        "{printed}"
    );
    assert_run_folder_untouched(&run, &before);
}

#[test]
fn validate_matrix_of_replicate_groups_has_medians_intervals_and_a12() {
    let dir = TempDir::new("validate-group-matrix");
    let groups: Vec<PathBuf> = [("quiet", NOISE_FREE), ("noisy", "ir = 0.3\nir_gain = 0.3")]
        .iter()
        .map(|(name, noise)| {
            let file = dir.write(
                &format!("{name}.toml"),
                &experiment(&dir.join("results"), FEEDFORWARD, "", noise),
            );
            let group = dir.join(name);
            ares_ok(argv(&[
                &"evolve",
                &file,
                &"--out",
                &group,
                &"--replicates",
                &"3",
                &"--quiet",
            ]));
            group
        })
        .collect();
    let out = dir.join("m.json");
    let printed = ares_ok(argv(&[
        &"validate",
        &"--matrix",
        &groups[0],
        &groups[1],
        &"--trials",
        &"6",
        &"--quiet",
        &"--out",
        &out,
    ]));
    assert!(printed.lines().any(|l| l.starts_with("noisy")), "{printed}");
    let m = json(&out);
    assert_eq!(m["format"], "ares-reality-gap-groups-1");
    assert_eq!(
        (m["trials"].as_u64(), m["trials_seed"].as_u64()),
        (Some(6), Some(1000))
    );
    assert_eq!(m["groups"][1]["evolved_noise"]["ir_gain"], 0.3);
    assert_eq!(m["groups"][0]["champions"].as_array().unwrap().len(), 3);
    for i in 0..2 {
        for j in 0..2 {
            let cell = &m["cells"][i][j];
            let mut f: Vec<f64> = cell["fitness"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| f64_of(v, "fitness"))
                .collect();
            assert_eq!(f.len(), 3);
            f.sort_by(f64::total_cmp);
            assert_eq!(f64_of(&cell["spread"]["median"], "median"), f[1]);
            // Three values cannot make a 95% interval: it is their range.
            assert_eq!(f64_of(&cell["median_interval"]["low"], "low"), f[0]);
            assert_eq!(f64_of(&cell["median_interval"]["high"], "high"), f[2]);
            if i == j {
                assert_eq!(cell["a12_vs_diagonal"], 0.5);
                assert_eq!(cell["p_vs_diagonal"], 1.0);
            }
        }
    }
    // A cell's value of a champion is its validation on the same trials at the column's level.
    let v_out = dir.join("v.json");
    ares_ok(argv(&[
        &"validate",
        &groups[0].join("seed-7"),
        &"--trials",
        &"6",
        &"--trials-seed",
        &"1000",
        &"--noise",
        &"ir=0.3,ir_gain=0.3",
        &"--quiet",
        &"--out",
        &v_out,
    ]));
    let v = json(&v_out);
    assert_eq!(
        m["cells"][0][1]["fitness"][0], v["levels"][0]["summary"]["mean"],
        "{v}"
    );
    let svg = read(&out.with_extension("svg"));
    roxmltree::Document::parse(&svg).expect("the picture is SVG");
    assert!(svg.contains("evolved at noisy"), "a legend entry per group");
}
