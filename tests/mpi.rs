//! `ares` under `mpirun` (the `mpi` feature): distributed runs give the bits of single-process
//! ones, for the GA and CMA-ES, for validation, across a resume under another number of ranks;
//! a killed rank ends the job with a clear error and the run resumes from its checkpoint;
//! ranks with other inputs are refused.
//!
//! Needs OpenMPI (`apt-get install -y libopenmpi-dev openmpi-bin libclang-dev`); run with
//! `cargo test --features mpi --test mpi`.
#![cfg(feature = "mpi")]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const ARES: &str = env!("CARGO_BIN_EXE_ares");

/// A fresh temporary folder, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(label: &str) -> Self {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let path = std::env::temp_dir().join(format!(
            "ares-mpi-test-{}-{label}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&path).expect("create the temporary folder");
        TempDir(path)
    }

    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A small experiment of optimiser `kind` with a selection set and a re-measurement, so that
/// every kind of evaluation (generation, re-test, measurement) crosses the ranks.
fn experiment(dir: &TempDir, kind: &str, generations: u64) -> PathBuf {
    let text = format!(
        r#"name = "tiny-{kind}"
seed = 11
output = '{}'

[simulation]
steps = 120

[brain]
hidden = [2]

[task]
trials = 3
selection_trials = 3
selection_candidates = 2
measure_trials = 4

[optimizer]
kind = "{kind}"
population = 10
generations = {generations}
"#,
        dir.join("results").display()
    );
    let path = dir.join(&format!("{kind}.toml"));
    std::fs::write(&path, text).expect("write the experiment");
    path
}

/// The `mpirun` command for `n` ranks of `ares` (as root and on more ranks than cores, as CI).
fn mpirun(n: usize) -> Command {
    let mut c = Command::new("mpirun");
    c.args([
        "--allow-run-as-root",
        "--oversubscribe",
        "-n",
        &n.to_string(),
        ARES,
    ]);
    c
}

fn ok(output: Output, what: &str) -> String {
    assert!(
        output.status.success(),
        "{what}: {}\nstdout:\n{}\nstderr:\n{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Runs `ares args` alone (n = 1) or under `mpirun -n n`.
fn ares(n: usize, args: &[&str]) -> String {
    let mut c = if n == 1 {
        Command::new(ARES)
    } else {
        mpirun(n)
    };
    ok(
        c.args(args).output().expect("run ares"),
        &format!("{n} rank(s): ares {}", args.join(" ")),
    )
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn json(p: &Path) -> Value {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Generation statistics with their `seconds` (timing) removed.
fn without_seconds(history: &Value) -> Value {
    let mut h = history.clone();
    for entry in h.as_array_mut().expect("an array of generations") {
        entry
            .as_object_mut()
            .expect("a generation")
            .remove("seconds");
    }
    h
}

/// What must be bit-identical between runs: champion.json as bytes, checkpoint.json (state
/// only, no timing) and fitness.json with timing aside (which the fitness log must equal).
fn results(dir: &Path) -> (Vec<u8>, Value, Value) {
    let champion = std::fs::read(dir.join("champion.json")).expect("champion.json");
    let checkpoint = json(&dir.join("checkpoint.json"));
    let curve = without_seconds(&json(&dir.join("fitness.json")));
    let log = std::fs::read_to_string(dir.join("fitness.jsonl")).expect("fitness.jsonl");
    let log = Value::Array(
        log.lines()
            .map(|l| serde_json::from_str(l).expect("a JSON line"))
            .collect(),
    );
    assert_eq!(
        without_seconds(&log),
        curve,
        "{}: log and curve",
        dir.display()
    );
    (champion, checkpoint, curve)
}

fn assert_same(a: &Path, b: &Path, what: &str) {
    let (ca, ka, fa) = results(a);
    let (cb, kb, fb) = results(b);
    assert!(ca == cb, "{what}: champion.json differs");
    assert_eq!(ka, kb, "{what}: checkpoint.json differs (timing aside)");
    assert_eq!(fa, fb, "{what}: fitness.json differs (timing aside)");
}

#[test]
fn distributed_evolution_and_validation_are_bit_identical_to_single_process_runs() {
    let dir = TempDir::new("same");
    for kind in ["ga", "cmaes"] {
        let file = experiment(&dir, kind, 5);
        let one = dir.join(&format!("{kind}-one"));
        let three = dir.join(&format!("{kind}-three"));
        let two = dir.join(&format!("{kind}-two"));
        let q = "--quiet";
        ares(
            1,
            &[
                "evolve",
                path(&file),
                "--out",
                path(&one),
                "--threads",
                "2",
                q,
            ],
        );
        let out = ares(
            3,
            &[
                "evolve",
                path(&file),
                "--out",
                path(&three),
                "--threads",
                "1",
                q,
            ],
        );
        assert_eq!(
            out.matches("run folder").count(),
            1,
            "the coordinator alone prints: {out}"
        );
        ares(
            2,
            &[
                "evolve",
                path(&file),
                "--out",
                path(&two),
                "--threads",
                "2",
                q,
            ],
        );
        assert_same(&one, &three, &format!("{kind}: 1 process against 3 ranks"));
        assert_same(
            &one,
            &two,
            &format!("{kind}: 1 process against 2 ranks x 2 threads"),
        );
        for name in ["run.json", "fitness.svg", "trajectory.svg"] {
            assert!(three.join(name).is_file(), "{kind}: {name} is written");
        }
        // Every rank's robot-steps are counted (the checkpoints' `cost` agree above).
        let steps = |d: &Path| json(&d.join("run.json"))["robot_steps"].as_u64().unwrap();
        assert!(steps(&one) > 0);
        assert_eq!(steps(&one), steps(&three), "{kind}: robot-steps of 3 ranks");
        assert_eq!(steps(&one), steps(&two), "{kind}: robot-steps of 2 ranks");

        // Validation of the champion, alone and on 3 ranks: the same bytes.
        let v1 = dir.join(&format!("{kind}-v1.json"));
        let v3 = dir.join(&format!("{kind}-v3.json"));
        let (t, s) = ("--trials", "7");
        ares(1, &["validate", path(&one), t, s, "--out", path(&v1), q]);
        ares(
            3,
            &[
                "validate",
                path(&one),
                t,
                s,
                "--out",
                path(&v3),
                "--threads",
                "1",
                q,
            ],
        );
        assert!(
            std::fs::read(&v1).expect("v1") == std::fs::read(&v3).expect("v3"),
            "{kind}: validation JSON differs between 1 process and 3 ranks"
        );
    }
}

#[test]
fn a_run_checkpointed_under_three_ranks_resumes_under_two_and_alone() {
    let dir = TempDir::new("resume");
    let file = experiment(&dir, "cmaes", 6);
    let whole = dir.join("whole");
    let parts = dir.join("parts");
    let q = "--quiet";
    ares(1, &["evolve", path(&file), "--out", path(&whole), q]);
    let g = "--generations";
    ares(
        3,
        &[
            "evolve",
            path(&file),
            "--out",
            path(&parts),
            g,
            "2",
            "--threads",
            "1",
            q,
        ],
    );
    ares(
        2,
        &[
            "evolve",
            "--resume",
            path(&parts),
            g,
            "4",
            "--threads",
            "1",
            q,
        ],
    );
    ares(1, &["evolve", "--resume", path(&parts), g, "6", q]);
    assert_same(&whole, &parts, "resumed under 3, 2 and 1 rank(s)");
}

/// The children of process `parent` with their MPI ranks.
fn ranks_of(parent: u32) -> Vec<(u32, usize)> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").into_iter().flatten().flatten() {
        let Ok(pid) = entry.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: comm may hold spaces, so read after its ')'.
        let ppid = stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(1))
            .and_then(|p| p.parse::<u32>().ok());
        if ppid != Some(parent) {
            continue;
        }
        let environ = std::fs::read(entry.path().join("environ")).unwrap_or_default();
        let rank = environ
            .split(|&b| b == 0)
            .filter_map(|v| std::str::from_utf8(v).ok())
            .find_map(|v| v.strip_prefix("OMPI_COMM_WORLD_RANK="))
            .and_then(|r| r.parse().ok());
        if let Some(rank) = rank {
            found.push((pid, rank));
        }
    }
    found
}

fn generation_of(checkpoint: &Path) -> u64 {
    std::fs::read_to_string(checkpoint)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v["state"]["progress"]["generation"].as_u64())
        .unwrap_or(0)
}

/// Waits for `child` at most `limit`; its output, or a panic if it hangs.
fn wait_at_most(mut child: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while child.try_wait().expect("poll mpirun").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("the job hangs after a rank was killed");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().expect("mpirun's output")
}

#[test]
fn a_killed_rank_ends_the_job_clearly_and_the_run_resumes_from_its_checkpoint() {
    let dir = TempDir::new("kill");
    let generations = 400;
    let file = experiment(&dir, "ga", generations);
    let run = dir.join("run");
    let child = mpirun(3)
        .args([
            "evolve",
            path(&file),
            "--out",
            path(&run),
            "--threads",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start mpirun");
    let start = Instant::now();
    while generation_of(&run.join("checkpoint.json")) < 3 {
        assert!(start.elapsed() < Duration::from_secs(60), "no progress");
        std::thread::sleep(Duration::from_millis(20));
    }
    let ranks = ranks_of(child.id());
    let &(victim, _) = ranks
        .iter()
        .find(|&&(_, rank)| rank == 1)
        .unwrap_or_else(|| panic!("rank 1 among mpirun's children {ranks:?}"));
    let killed = Command::new("kill")
        .args(["-KILL", &victim.to_string()])
        .status()
        .expect("kill");
    assert!(killed.success());
    let out = wait_at_most(child, Duration::from_secs(30));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "the job fails: {stderr}");
    assert!(
        stderr.contains("rank 1") && stderr.contains("signal 9"),
        "the error names the rank and how it died: {stderr}"
    );
    let reached = generation_of(&run.join("checkpoint.json"));
    assert!((3..generations).contains(&reached), "stopped at {reached}");

    // Resume on 2 ranks to a total of reached + 2: the same as an uninterrupted run.
    let total = (reached + 2).to_string();
    let g = "--generations";
    ares(
        2,
        &[
            "evolve",
            "--resume",
            path(&run),
            g,
            &total,
            "--threads",
            "1",
            "--quiet",
        ],
    );
    let whole = dir.join("whole");
    ares(
        1,
        &[
            "evolve",
            path(&file),
            "--out",
            path(&whole),
            g,
            &total,
            "--quiet",
        ],
    );
    assert_same(&whole, &run, "killed, then resumed on 2 ranks");
}

#[test]
fn ranks_with_other_inputs_are_refused_clearly() {
    let dir = TempDir::new("refuse");
    let a = experiment(&dir, "ga", 2);
    let b = dir.join("other.toml");
    let text = std::fs::read_to_string(&a)
        .expect("read")
        .replace("seed = 11", "seed = 12");
    std::fs::write(&b, text).expect("write");
    let run = dir.join("run");
    // MPMD: rank 0 reads one experiment, ranks 1 and 2 another.
    let common = ["--out", path(&run), "--threads", "1", "--quiet"];
    let out = Command::new("mpirun")
        .args([
            "--allow-run-as-root",
            "--oversubscribe",
            "-n",
            "1",
            ARES,
            "evolve",
            path(&a),
        ])
        .args(common)
        .args([":", "-n", "2", ARES, "evolve", path(&b)])
        .args(common)
        .output()
        .expect("run mpirun");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "refused: {stderr}");
    assert_eq!(
        stderr.matches("error:").count(),
        1,
        "one clear message: {stderr}"
    );
    assert!(
        stderr.contains("rank(s) 1, 2 read other inputs"),
        "names the ranks: {stderr}"
    );
    assert!(
        !run.join("checkpoint.json").exists(),
        "nothing evaluated or checkpointed"
    );
}

/// A small experiment of the quality-diversity or novelty kind whose `[optimizer]` lines are
/// `optimizer`, the final position as its descriptor.
fn qd_experiment(dir: &TempDir, name: &str, optimizer: &str) -> PathBuf {
    let text = format!(
        "name = \"qd-{name}\"\nseed = 5\noutput = '{}'\n[simulation]\nsteps = 80\n[brain]\nhidden = [2]\n\
         [task]\ntrials = 3\nselection_trials = 2\nmeasure_trials = 3\ndescriptor = \"final-position\"\n\
         [optimizer]\n{optimizer}\n",
        dir.join("results").display()
    );
    let path = dir.join(&format!("{name}.toml"));
    std::fs::write(&path, text).expect("write the experiment");
    path
}

#[test]
fn distributed_quality_diversity_runs_are_bit_identical_to_single_process_runs() {
    let dir = TempDir::new("qd");
    let kinds = [
        (
            "map-elites",
            "kind = \"map-elites\"\ncells = 4\ninitial = 9\nbatch = 6\ngenerations = 3",
        ),
        (
            "cma-me",
            "kind = \"cma-me\"\ncells = 4\nemitters = 2\nbatch = 4\ngenerations = 3",
        ),
        (
            "novelty-search",
            "kind = \"novelty-search\"\npopulation = 8\ngenerations = 3\nk = 3",
        ),
        (
            "cvt-map-elites",
            "kind = \"cvt-map-elites\"\ncentroids = 8\nsamples = 200\ninitial = 9\nbatch = 6\ngenerations = 3",
        ),
    ];
    for (name, optimizer) in kinds {
        let file = qd_experiment(&dir, name, optimizer);
        let (alone, three) = (
            dir.join(&format!("{name}-1")),
            dir.join(&format!("{name}-3")),
        );
        ares(
            1,
            &["evolve", path(&file), "--out", path(&alone), "--quiet"],
        );
        ares(
            3,
            &[
                "evolve",
                path(&file),
                "--out",
                path(&three),
                "--quiet",
                "--threads",
                "1",
            ],
        );
        assert_same(&alone, &three, name);
        assert_eq!(
            json(&alone.join("archive.json")),
            json(&three.join("archive.json")),
            "{name}: archive.json"
        );
    }
}
