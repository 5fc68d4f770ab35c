//! A structure-aware fuzz test of experiment and scenario files (issue 12): the shipped files,
//! made small and perturbed (see `fuzz/mutate.rs`), must each either load and run, or be
//! refused with one error located at file:line; never panic, never hang.
//!
//! Most cases run in-process, through the library's loaders and a short run (10 000 in all);
//! a few hundred run the `ares` binary, which must exit 0 having written every output, or
//! exit 2 with one located error having written nothing. `FUZZ_STATS=1` prints how each
//! in-process case ended (`--nocapture`), to see that the cases spread over many checks.

#[path = "fuzz/mutate.rs"]
mod mutate;
#[path = "fuzz/timed_run.rs"]
mod timed_run;

use ares_evo::AnyOptimizer;
use ares_experiment::{Experiment, ExperimentError};
use ares_sim::{Scenario, ScenarioError};
use mutate::Mutation;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use toml::Table;

/// In-process cases per test (two tests of each: 10 000 in all).
const EXPERIMENT_CASES: u32 = 3_000;
const SCENARIO_CASES: u32 = 2_000;
/// Cases that run the binary (per test, two tests).
const BINARY_CASES: u32 = 150;

/// The longest one in-process case may take.
const CASE_TIME: Duration = Duration::from_secs(20);

/// The longest the binary may take on one case before it counts as hung.
const BINARY_TIME: Duration = Duration::from_secs(60);

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped experiment and scenario files, parsed.
fn shipped(scenarios: bool) -> Vec<(PathBuf, Table)> {
    let dirs: &[&str] = if scenarios {
        &["experiments/scenarios", "experiments/scenarios/teams"]
    } else {
        &["experiments", "experiments/reality-gap", "bench/optimizers"]
    };
    let mut files = Vec::new();
    for dir in dirs {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .map(|e| e.expect("a folder entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        entries.sort();
        for path in entries {
            let text = std::fs::read_to_string(&path).expect("read a shipped file");
            let table: Table = text.parse().expect("a shipped file parses");
            files.push((path, table));
        }
    }
    assert!(files.len() >= 4, "shipped files not found");
    files
}

/// The text of case (`file`, `mutations`), its run made small.
fn case_text(
    files: &[(PathBuf, Table)],
    file: usize,
    mutations: &[Mutation],
    scenario: bool,
) -> String {
    let mut table = files[file % files.len()].1.clone();
    if scenario {
        mutate::shrink_scenario(&mut table);
    } else {
        mutate::shrink_experiment(&mut table);
    }
    for &m in mutations {
        mutate::apply(&mut table, m);
    }
    mutate::render(&table, mutations)
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    prop::collection::vec((any::<u8>(), any::<u32>(), any::<u32>()), 1..4)
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        max_shrink_iters: 200,
        ..Config::default()
    }
}

/// A refusal must be one [`ScenarioError::Invalid`] at a line of `file`, of modest length.
fn located(err: &ScenarioError, file: &Path, text: &str) -> Result<(), String> {
    let shown = err.to_string();
    let ScenarioError::Invalid {
        line: Some(line), ..
    } = err
    else {
        return Err(format!(
            "a refusal without a line: {shown}\n--- file:\n{text}"
        ));
    };
    if !shown.starts_with(&format!("{}:{line}", file.display())) {
        return Err(format!("a refusal not naming file:line: {shown}"));
    }
    if shown.len() > 1500 || shown.lines().count() != 1 {
        return Err(format!("a refusal of {} bytes: {shown}", shown.len()));
    }
    Ok(())
}

/// Loads experiment text in-process; if it loads, evaluates one genome on its trials and
/// builds its optimiser, as `ares evolve` would.
fn experiment_case(text: &str) -> Result<(), String> {
    let file = Path::new("fuzz-experiment.toml");
    let r = Experiment::from_toml(text, file);
    if std::env::var_os("FUZZ_STATS").is_some() {
        eprintln!(
            "STAT experiment {}",
            match &r {
                Ok(_) => "ok".to_string(),
                Err(e) => e.to_string().split(": ").nth(1).unwrap_or("").to_string(),
            }
        );
    }
    match r {
        Ok(e) => {
            let bounds = e.spec().bounds();
            let genome: Vec<f64> = bounds
                .iter()
                .map(|&(lo, hi)| lo + 0.7 * (hi - lo))
                .collect();
            let mut network = e.spec().decode(&genome).map_err(|x| x.to_string())?;
            let (fitness, trials) = e.evaluate_network(&mut network, 0);
            if !fitness.is_finite() || trials.iter().any(|t| !t.fitness.is_finite()) {
                return Err(format!(
                    "accepted, but its fitness is {fitness}\n--- file:\n{text}"
                ));
            }
            let space = e.descriptor_space();
            AnyOptimizer::new_described(&e.config().optimizer, bounds, &space, e.config().seed)
                .map(|_| ())
                .map_err(|x| {
                    format!("accepted, but its optimiser is refused: {x}\n--- file:\n{text}")
                })
        }
        Err(ExperimentError::Invalid(err)) => located(&err, file, text),
        Err(other) => Err(format!("refused without a location: {other}")),
    }
}

/// Loads scenario text in-process; if it loads, runs it for its (small) number of steps.
fn scenario_case(text: &str) -> Result<(), String> {
    let file = Path::new("fuzz-scenario.toml");
    let r = Scenario::from_toml(text, file);
    if std::env::var_os("FUZZ_STATS").is_some() {
        eprintln!(
            "STAT scenario {}",
            match &r {
                Ok(_) => "ok".to_string(),
                Err(e) => e.to_string().split(": ").nth(1).unwrap_or("").to_string(),
            }
        );
    }
    match r {
        Ok(s) => {
            // A team runs together, as `ares simulate` runs it.
            let mut swarm = s.swarm();
            ares_sim::run_team(&mut swarm, &mut s.brains(), s.config.steps.min(100), None);
            for world in swarm.robots() {
                let st = world.state();
                if ![st.pose.x, st.pose.y, st.pose.heading, st.v]
                    .iter()
                    .all(|v| v.is_finite())
                {
                    return Err(format!(
                        "accepted, but its state is not finite: {st:?}\n--- file:\n{text}"
                    ));
                }
            }
            Ok(())
        }
        Err(err) => located(&err, file, text),
    }
}

fn timed(f: impl FnOnce() -> Result<(), String>) -> Result<(), TestCaseError> {
    let start = Instant::now();
    let r = f();
    let took = start.elapsed();
    r.map_err(TestCaseError::fail)?;
    prop_assert!(took < CASE_TIME, "a case took {took:?}");
    Ok(())
}

proptest! {
    #![proptest_config(config(EXPERIMENT_CASES))]
    #[test]
    fn mutated_experiments_load_and_run_or_are_refused_at_a_line(file in 0usize..64, m in mutations()) {
        let files = shipped(false);
        let text = case_text(&files, file, &m, false);
        timed(|| experiment_case(&text))?;
    }
}

proptest! {
    #![proptest_config(config(EXPERIMENT_CASES))]
    #[test]
    fn mutated_experiments_more_cases(file in 0usize..64, m in mutations()) {
        let files = shipped(false);
        let text = case_text(&files, file, &m, false);
        timed(|| experiment_case(&text))?;
    }
}

proptest! {
    #![proptest_config(config(SCENARIO_CASES))]
    #[test]
    fn mutated_scenarios_load_and_run_or_are_refused_at_a_line(file in 0usize..64, m in mutations()) {
        let files = shipped(true);
        let text = case_text(&files, file, &m, true);
        timed(|| scenario_case(&text))?;
    }
}

proptest! {
    #![proptest_config(config(SCENARIO_CASES))]
    #[test]
    fn mutated_scenarios_more_cases(file in 0usize..64, m in mutations()) {
        let files = shipped(true);
        let text = case_text(&files, file, &m, true);
        timed(|| scenario_case(&text))?;
    }
}

/// A fresh folder for one binary case, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "ares-fuzz-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&p).expect("create a scratch folder");
        Self(p)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `ares` with `args`; None if it outlived [`BINARY_TIME`] (then it is killed).
fn ares(args: &[&std::ffi::OsStr]) -> Option<std::process::Output> {
    timed_run::ares_within(BINARY_TIME, args)
}

/// Exit 0 with every `outputs` written, or exit 2 with one error at `file`:line and none of
/// them written.
fn judge(
    out: Option<std::process::Output>,
    file: &Path,
    outputs: &[PathBuf],
    text: &str,
) -> Result<(), TestCaseError> {
    let out = out.ok_or_else(|| TestCaseError::fail(format!("hung on:\n{text}")))?;
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    match out.status.code() {
        Some(0) => {
            for p in outputs {
                prop_assert!(
                    p.exists(),
                    "exit 0 without {}\n{err}\n--- file:\n{text}",
                    p.display()
                );
            }
        }
        Some(2) => {
            let prefix = format!("error: {}:", file.display());
            prop_assert!(
                err.starts_with(&prefix),
                "exit 2 without file:line: {err}\n--- file:\n{text}"
            );
            let line = err[prefix.len()..].split(':').next().unwrap_or("");
            prop_assert!(
                line.parse::<usize>().is_ok(),
                "exit 2 without a line: {err}"
            );
            prop_assert_eq!(err.matches("error:").count(), 1, "{}", err);
            for p in outputs {
                prop_assert!(!p.exists(), "refused, but wrote {}: {err}", p.display());
            }
        }
        code => prop_assert!(false, "exit {code:?}: {err}\n--- file:\n{text}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(BINARY_CASES))]
    #[test]
    fn the_binary_evolves_mutated_experiments_or_refuses_them(file in 0usize..64, m in mutations()) {
        let files = shipped(false);
        let text = case_text(&files, file, &m, false);
        let dir = Scratch::new();
        let path = dir.0.join("case.toml");
        std::fs::write(&path, &text).expect("write the case");
        let run = dir.0.join("run");
        let out = ares(&[
            "evolve".as_ref(), path.as_os_str(), "--out".as_ref(), run.as_os_str(),
            "--generations".as_ref(), "1".as_ref(), "--threads".as_ref(), "1".as_ref(), "--quiet".as_ref(),
        ]);
        let outputs: Vec<PathBuf> = ["champion.json", "fitness.json", "checkpoint.json", "run.json", "fitness.svg"]
            .iter().map(|f| run.join(f)).collect();
        judge(out, &path, &outputs, &text)?;
        if !outputs[0].exists() {
            prop_assert!(!run.exists(), "refused, but made {}", run.display());
        }
    }
}

proptest! {
    #![proptest_config(config(BINARY_CASES))]
    #[test]
    fn the_binary_simulates_mutated_scenarios_or_refuses_them(file in 0usize..64, m in mutations(), latin1 in 0u8..20) {
        let files = shipped(true);
        let mut text = case_text(&files, file, &m, true).into_bytes();
        if latin1 == 0 {
            // One case in twenty is not UTF-8.
            text.splice(text.len() / 2..text.len() / 2, [b'#', 0xe9, b'\n']);
        }
        let dir = Scratch::new();
        let path = dir.0.join("case.toml");
        std::fs::write(&path, &text).expect("write the case");
        let csv = dir.0.join("out.csv");
        let out = ares(&["simulate".as_ref(), path.as_os_str(), "--csv".as_ref(), csv.as_os_str()]);
        judge(out, &path, &[csv], &String::from_utf8_lossy(&text))?;
    }
}
