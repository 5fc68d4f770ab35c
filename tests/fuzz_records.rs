//! The fuzz test of the files ares writes and later reads back: champion files, checkpoints
//! and whole run folders, mutated (see `fuzz/json_mutate.rs`), must each be accepted and work,
//! or be refused with one short error naming the file; never panic, never hang, never write
//! where it was refused.
//!
//! Most cases run in-process through the library's loaders (a champion file is loaded and its
//! network evaluated; a checkpoint is loaded and, if accepted, run one more generation); a
//! sample runs the `ares` binary on a mutated run folder (`evolve --resume`, which must exit 0
//! with its outputs, or exit 2 with one error naming a file of the folder and the folder
//! unchanged) and on a mutated champion file (`replay`).

#[path = "fuzz/json_mutate.rs"]
mod json_mutate;
#[path = "fuzz/timed_run.rs"]
mod timed_run;

use ares_evo::{AnyOptimizer, Budget, Checkpoint, Executor, Optimizer, SerialEvaluator};
use ares_experiment::{ChampionFile, Experiment};
use json_mutate::Mutation;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// In-process cases of each kind (champion files, checkpoints).
const CHAMPION_CASES: u32 = 3_000;
const CHECKPOINT_CASES: u32 = 3_000;
/// Cases that run the binary (run folders, champion files).
const RUN_FOLDER_CASES: u32 = 150;
const REPLAY_CASES: u32 = 60;

/// The longest one case may take, in-process or in the binary.
const CASE_TIME: Duration = Duration::from_secs(60);

/// The experiments of the fixture runs: tiny, a GA and a CMA-ES, stopped after 2 of 4
/// generations (so a resume has work to do).
fn experiment_text(kind: &str) -> String {
    format!(
        "name = \"fuzz-{kind}\"\nseed = 5\n[simulation]\nsteps = 40\n[brain]\nhidden = [2]\n\
         [task]\ntrials = 2\nselection_trials = 2\nmeasure_trials = 2\n[optimizer]\n\
         kind = \"{kind}\"\npopulation = 6\ngenerations = 4\n"
    )
}

/// A run folder of each fixture experiment, made once per test process by the binary.
struct Fixture {
    /// The folder holding the fixtures (removed at exit by the OS's temporary-file cleaning,
    /// and by each test's own scratch folders).
    root: PathBuf,
    kinds: Vec<&'static str>,
}

fn fixture() -> &'static Fixture {
    static FIXTURE: OnceLock<Fixture> = OnceLock::new();
    FIXTURE.get_or_init(|| {
        let root = std::env::temp_dir().join(format!("ares-fuzz-records-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).expect("make the fixture folder");
        let kinds = vec!["ga", "cmaes"];
        for kind in &kinds {
            let file = root.join(format!("{kind}.toml"));
            std::fs::write(&file, experiment_text(kind)).expect("write a fixture experiment");
            let out = Command::new(env!("CARGO_BIN_EXE_ares"))
                .args(["evolve".as_ref(), file.as_os_str(), "-o".as_ref()])
                .arg(root.join(kind))
                .args(["--generations", "2", "-j", "1", "-q"])
                .output()
                .expect("run ares evolve");
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        Fixture { root, kinds }
    })
}

impl Fixture {
    fn run(&self, pick: usize) -> PathBuf {
        self.root.join(self.kinds[pick % self.kinds.len()])
    }

    fn experiment(&self, pick: usize) -> Experiment {
        let kind = self.kinds[pick % self.kinds.len()];
        Experiment::from_toml(&experiment_text(kind), Path::new("fuzz.toml"))
            .expect("the fixture experiment checks")
    }
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("read a fixture file"))
        .expect("a fixture file is JSON")
}

/// A fresh folder for one case, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "ares-fuzz-case-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("make a scratch folder");
        Self(p)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A refusal must name `file` first, stay short, and hold no control character but none.
fn named(message: &str, file: &Path) -> Result<(), String> {
    let message = &ares_rng::shown::cut_words(message);
    if !message.starts_with(&file.display().to_string()) {
        return Err(format!(
            "a refusal not naming {}: {message}",
            file.display()
        ));
    }
    let shown = ares_rng::shown::escaped(message);
    if shown.len() > 1500 || shown.lines().count() != 1 {
        return Err(format!("a refusal of {} bytes: {shown}", shown.len()));
    }
    Ok(())
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    let one = prop_oneof![
        9 => (0u8..20, any::<u32>(), any::<u32>()),
        1 => (200u8..203, any::<u32>(), any::<u32>()),
    ];
    prop::collection::vec(one, 1..4)
}

/// The cases' seed: fixed, so that CI runs the same cases every time; `PROPTEST_RNG_SEED=K`
/// runs others.
const SEED: u64 = 20_261_220;

fn config(cases: u32) -> Config {
    let defaults = Config::default();
    let rng_seed = match std::env::var_os("PROPTEST_RNG_SEED") {
        Some(_) => defaults.rng_seed,
        None => RngSeed::Fixed(SEED),
    };
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        max_shrink_iters: 100,
        rng_seed,
        ..defaults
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

/// A mutated champion file: loaded and its network evaluated on its trials (finite), or
/// refused naming the file.
fn champion_case(pick: usize, m: &[Mutation]) -> Result<(), String> {
    let fx = fixture();
    let original = json(&fx.run(pick).join("champion.json"));
    let dir = Scratch::new();
    let path = dir.0.join("champion.json");
    std::fs::write(&path, json_mutate::render(&original, m, true)).map_err(|e| e.to_string())?;
    match ChampionFile::load(&path) {
        Ok((champion, experiment)) => {
            let mut network = champion.network.clone();
            let (fitness, _) = experiment.evaluate_network(&mut network, 0);
            if !fitness.is_finite() {
                return Err(format!("accepted, but its fitness is {fitness}"));
            }
            Ok(())
        }
        Err(e) => named(&e.to_string(), &path),
    }
}

/// A mutated checkpoint: refused naming the file, or accepted, its state checked by the
/// optimiser as a resume checks it, and run one more generation without error.
fn checkpoint_case(pick: usize, m: &[Mutation]) -> Result<(), String> {
    let fx = fixture();
    let experiment = fx.experiment(pick);
    let c = experiment.config();
    let original = json(&fx.run(pick).join("checkpoint.json"));
    let dir = Scratch::new();
    let path = dir.0.join("checkpoint.json");
    std::fs::write(&path, json_mutate::render(&original, m, false)).map_err(|e| e.to_string())?;
    let space = experiment.descriptor_space();
    let optimizer =
        AnyOptimizer::new_described(&c.optimizer, experiment.spec().bounds(), &space, c.seed)
            .map_err(|e| e.to_string())?;
    let state = match Checkpoint::load(&path, &experiment.fingerprint(), &optimizer, c.seed) {
        Ok(checkpoint) => checkpoint.state,
        Err(e) => return named(&e.to_string(), &path),
    };
    if let Err(e) = optimizer.check_state(&state.optimizer) {
        // A resume refuses it so, naming the checkpoint.
        return named(&format!("{}: {e}", path.display()), &path);
    }
    let budget = Budget {
        generations: state.progress.generation.saturating_add(1),
        evaluations: 0,
        cost: 0,
    };
    Executor::new(&optimizer, &experiment, &SerialEvaluator, c.seed)
        .champion_policy(experiment.champion_policy())
        .run(state, budget, &mut [])
        .map(|_| ())
        .map_err(|e| format!("accepted, but its run fails: {e}"))
}

proptest! {
    #![proptest_config(config(CHAMPION_CASES))]
    #[test]
    fn mutated_champion_files_load_and_evaluate_or_are_refused_naming_the_file(pick in 0usize..8, m in mutations()) {
        timed(|| champion_case(pick, &m))?;
    }
}

proptest! {
    #![proptest_config(config(CHECKPOINT_CASES))]
    #[test]
    fn mutated_checkpoints_load_and_run_or_are_refused_naming_the_file(pick in 0usize..8, m in mutations()) {
        timed(|| checkpoint_case(pick, &m))?;
    }
}

/// Runs `ares` with `args`; None if it outlived [`CASE_TIME`] (then it is killed).
fn ares(args: &[&std::ffi::OsStr]) -> Option<std::process::Output> {
    timed_run::ares_within(CASE_TIME, args)
}

/// Every regular file of `dir` (links not followed, hidden files aside) with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
                .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
                .map(|e| {
                    let bytes = std::fs::read(e.path()).unwrap_or_default();
                    (e.file_name().to_string_lossy().into_owned(), bytes)
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Exit 0 with every `outputs` written, or exit 2 with one escaped error naming a file under
/// `named_under` (or an option) and `unchanged` as it was.
fn judge(
    out: Option<std::process::Output>,
    named_under: &Path,
    outputs: &[PathBuf],
    unchanged: (&Path, &BTreeMap<String, Vec<u8>>),
) -> Result<(), TestCaseError> {
    let out = out.ok_or_else(|| TestCaseError::fail("hung"))?;
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    prop_assert!(err.len() < 2000, "an error of {} bytes", err.len());
    prop_assert!(!err.contains('\u{1b}'), "a raw ESC on stderr: {err:?}");
    prop_assert!(!err.contains("panicked"), "{err}");
    match out.status.code() {
        Some(0) => {
            for p in outputs {
                prop_assert!(p.is_file(), "exit 0 without {}\n{err}", p.display());
            }
        }
        Some(2) => {
            let file = format!("error: {}", named_under.display());
            prop_assert!(
                err.starts_with(&file) || err.starts_with("error: --"),
                "exit 2 not naming a file of {}: {err}",
                named_under.display()
            );
            prop_assert_eq!(err.matches("error:").count(), 1, "{}", err);
            prop_assert!(err.len() < 2000, "an error of {} bytes", err.len());
            prop_assert!(
                &snapshot(unchanged.0) == unchanged.1,
                "refused, but wrote: {err}"
            );
        }
        code => prop_assert!(false, "exit {code:?}: {err}"),
    }
    Ok(())
}

/// The files of a run folder a mutation may hit, and what may stand in for one.
const RUN_FILES: [&str; 5] = [
    "run.json",
    "checkpoint.json",
    "champion.json",
    "fitness.jsonl",
    "fitness.json",
];

/// Copies the fixture run `from` into `to`, then damages the file `RUN_FILES[which]`: a JSON
/// mutation (of one line, for the log), or, for `kind` 0-4, the file removed, emptied, made a
/// folder, a link to `victim`, or a FIFO.
fn mutated_run(from: &Path, to: &Path, which: usize, kind: u8, m: &[Mutation], victim: &Path) {
    std::fs::create_dir_all(to).expect("make the case's run folder");
    for name in RUN_FILES {
        if from.join(name).exists() {
            std::fs::copy(from.join(name), to.join(name)).expect("copy a run file");
        }
    }
    let name = RUN_FILES[which % RUN_FILES.len()];
    let path = to.join(name);
    let _ = std::fs::remove_file(&path);
    let original = std::fs::read(from.join(name)).unwrap_or_default();
    match kind % 12 {
        0 => {}
        1 => std::fs::write(&path, b"").expect("empty a file"),
        2 => std::fs::create_dir(&path).expect("make a folder"),
        3 => {
            std::fs::write(victim, &original).expect("write the victim");
            std::os::unix::fs::symlink(victim, &path).expect("plant a link");
        }
        4 => {
            let ok = Command::new("mkfifo")
                .arg(&path)
                .status()
                .is_ok_and(|s| s.success());
            assert!(ok, "mkfifo");
        }
        _ if name == "fitness.jsonl" => {
            let text = String::from_utf8_lossy(&original).into_owned();
            let lines: Vec<&str> = text.lines().collect();
            let at = m[0].1 as usize % lines.len().max(1);
            let mut out = String::new();
            for (i, line) in lines.iter().enumerate() {
                if i == at {
                    let tree: Value = serde_json::from_str(line).expect("a log line");
                    out.push_str(&String::from_utf8_lossy(&json_mutate::render(
                        &tree, m, false,
                    )));
                } else {
                    out.push_str(line);
                }
                out.push('\n');
            }
            std::fs::write(&path, out).expect("write the log");
        }
        _ => {
            let tree: Value = serde_json::from_slice(&original).expect("a run file is JSON");
            std::fs::write(&path, json_mutate::render(&tree, m, true)).expect("write a run file");
        }
    }
}

proptest! {
    #![proptest_config(config(RUN_FOLDER_CASES))]
    #[test]
    fn the_binary_resumes_mutated_run_folders_or_refuses_them(pick in 0usize..8, which in 0usize..5, kind in any::<u8>(), m in mutations()) {
        let fx = fixture();
        let dir = Scratch::new();
        let (run, victim) = (dir.0.join("run"), dir.0.join("victim"));
        mutated_run(&fx.run(pick), &run, which, kind, &m, &victim);
        let victim_before = std::fs::read(&victim).ok();
        let before = snapshot(&run);
        let out = ares(&[
            "evolve".as_ref(), "--resume".as_ref(), run.as_os_str(), "--generations".as_ref(),
            "3".as_ref(), "-j".as_ref(), "1".as_ref(), "-q".as_ref(),
        ]);
        let outputs: Vec<PathBuf> = ["run.json", "checkpoint.json", "champion.json", "fitness.json"]
            .iter().map(|f| run.join(f)).collect();
        judge(out, &run, &outputs, (&run, &before))?;
        prop_assert!(std::fs::read(&victim).ok() == victim_before, "wrote through a link");
    }
}

proptest! {
    #![proptest_config(config(REPLAY_CASES))]
    #[test]
    fn the_binary_replays_mutated_champion_files_or_refuses_them(pick in 0usize..8, m in mutations()) {
        let fx = fixture();
        let original = json(&fx.run(pick).join("champion.json"));
        let dir = Scratch::new();
        let path = dir.0.join("champion.json");
        std::fs::write(&path, json_mutate::render(&original, &m, true)).expect("write the case");
        let csv = dir.0.join("out.csv");
        let before = snapshot(&dir.0);
        let out = ares(&["replay".as_ref(), path.as_os_str(), "--csv".as_ref(), csv.as_os_str()]);
        judge(out, &path, std::slice::from_ref(&csv), (&dir.0, &before))?;
    }
}
