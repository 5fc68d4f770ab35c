//! End-to-end tests of a run folder's life: limits refused before any folder is made; a run
//! killed at any moment, or stopped by a full disk in generation 0, resumed to the
//! uninterrupted result; the lock that keeps a second command out; writes that do not grow with
//! the run; and records (champion files, checkpoints) that are checked rather than trusted.

use super::evolve::{
    assert_bad_resume, champion_bytes, checkpoint_population, curve, evolve_new, evolve_ok,
    evolve_resume, experiment, fitness_log, json, line_of, without_seconds,
};
use super::{TempDir, assert_bad_input_run, stderr};
use serde_json::Value;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// What must be bit-identical between two runs of one experiment and seed: champion.json as
/// bytes, the checkpoint's state with the fitness log's history, and fitness.json, timings
/// aside.
fn result(dir: &Path) -> (Vec<u8>, Value, Value) {
    (champion_bytes(dir), checkpoint_population(dir), curve(dir))
}

/// The temporary files of atomic writes left in `dir`.
fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
                .collect()
        })
        .unwrap_or_default()
}

/// What a killed run left in `run`, in a word.
fn state(run: &Path) -> String {
    match (
        run.join("run.json").exists(),
        run.join("checkpoint.json").exists(),
    ) {
        (false, _) => "no run record".into(),
        (true, false) => "run.json alone".into(),
        (true, true) => format!(
            "checkpoint at generation {}",
            json(&run.join("checkpoint.json"))["state"]["progress"]["generation"]
        ),
    }
}

/// A seeded stream of numbers (splitmix64), for kill moments that are random but the same on
/// every run of the test.
struct Moments(u64);

impl Moments {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

// ---------------------------------------------------------------------------------------------
// Limits
// ---------------------------------------------------------------------------------------------

#[test]
fn limits_are_refused_at_their_line_before_any_folder_is_made() {
    let dir = TempDir::new("limits");
    let results = dir.join("results");
    let cmaes: &[(&str, &str, &str)] = &[
        ("optimizer", "kind", "\"cmaes\""),
        ("optimizer", "restarts", "\"none\""),
        ("brain", "hidden", "[5000]"),
    ];
    // Each case: the experiment's edits, the line the error must point at, the key it names.
    type Case<'a> = (Vec<(&'a str, &'a str, &'a str)>, &'a str, &'a str);
    let cases: Vec<Case> = vec![
        (
            vec![("optimizer", "population", "9223372036854775807")],
            "population = 9223372036854775807",
            "optimizer.population",
        ),
        (
            vec![("optimizer", "population", "1000000000")],
            "population = 1000000000",
            "optimizer.population",
        ),
        // Full CMA-ES on 25 002 genes: four 25 002 x 25 002 matrices, 20 GB.
        (cmaes.to_vec(), "kind = \"cmaes\"", "optimizer.kind"),
        (
            vec![("simulation", "steps", "10000001")],
            "steps = 10000001",
            "simulation.steps",
        ),
        (
            vec![("task", "trials", "1001")],
            "trials = 1001",
            "task.trials",
        ),
    ];
    for (edits, line, key) in cases {
        let text = experiment(&results, &edits);
        let file = dir.write("big.toml", &text);
        let out = dir.join("run");
        let at = format!("big.toml:{}:", line_of(&text, line));
        assert_bad_input_run(
            &[
                "evolve".as_ref(),
                file.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
                "--quiet".as_ref(),
            ],
            &[&at, key],
        );
        assert!(!out.exists() && !results.exists(), "{key}: no run folder");
    }
    // validate --trials: beyond 1 000 000 refused before any trial.
    let file = dir.write("tiny.toml", &experiment(&results, &[]));
    let run = dir.join("ok");
    evolve_new(&file, &run, &["--generations", "1"]);
    for trials in ["18446744073709551615", "1000000000", "0"] {
        let v = dir.join("v.json");
        assert_bad_input_run(
            &[
                "validate".as_ref(),
                run.as_os_str(),
                "--trials".as_ref(),
                trials.as_ref(),
                "--out".as_ref(),
                v.as_os_str(),
            ],
            &["--trials", "1000000"],
        );
        assert!(!v.exists());
    }
}

// ---------------------------------------------------------------------------------------------
// Kills and full disks
// ---------------------------------------------------------------------------------------------

/// Starts `ares evolve ARGS` with its streams closed.
#[cfg(unix)]
fn spawn(args: &[&OsStr]) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_ares"))
        .arg("evolve")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start ares evolve")
}

/// Continues the run folder `run` of `file` to its end the way a user would after a kill:
/// `--resume` if it holds a run record, else a new run into the same folder.
fn finish(file: &Path, run: &Path) {
    if run.join("run.json").exists() {
        evolve_resume(run, &["--threads", "2"]);
    } else {
        evolve_new(file, run, &["--threads", "2"]);
    }
}

#[cfg(unix)]
#[test]
fn a_run_killed_at_random_moments_from_the_first_millisecond_resumes_to_the_same_result() {
    use std::os::unix::process::ExitStatusExt;
    use std::time::{Duration, Instant};

    const FOLDERS: usize = 6;
    const KILLS_PER_FOLDER: usize = 3;
    let dir = TempDir::new("kill-anytime");
    let file = dir.write(
        "tiny.toml",
        &experiment(
            &dir.join("results"),
            &[
                ("simulation", "steps", "50"),
                ("optimizer", "generations", "12"),
            ],
        ),
    );
    let whole = dir.join("whole");
    let clock = Instant::now();
    evolve_new(&file, &whole, &["--threads", "1"]);
    let span = clock.elapsed().as_micros().max(2_000) as u64;
    let expected = result(&whole);

    let mut moments = Moments(0x6b69_6c6c);
    let mut kills = 0;
    for k in 0..FOLDERS {
        let run = dir.join(&format!("killed-{k}"));
        for j in 0..KILLS_PER_FOLDER {
            // Each moment from 1 ms to the span of a whole run, the first kill of a folder
            // within its first 5 ms.
            let range = [4_000, span / 2, span][j.min(2)];
            let at = Duration::from_micros(1_000 + moments.next() % range);
            let mut child = if run.join("run.json").exists() {
                spawn(&[
                    "--resume".as_ref(),
                    run.as_os_str(),
                    "--quiet".as_ref(),
                    "--threads".as_ref(),
                    "1".as_ref(),
                ])
            } else {
                spawn(&[
                    file.as_os_str(),
                    "--out".as_ref(),
                    run.as_os_str(),
                    "--quiet".as_ref(),
                    "--threads".as_ref(),
                    "1".as_ref(),
                ])
            };
            std::thread::sleep(at);
            if let Some(status) = child.try_wait().expect("poll the run") {
                assert!(status.success(), "{status} without a kill");
                break;
            }
            child.kill().expect("kill -9");
            let status = child.wait().expect("reap the run");
            if status.signal() != Some(9) {
                // It ended by itself between the poll and the kill.
                assert!(status.success(), "{status} without a kill");
                break;
            }
            kills += 1;
            println!("killed-{k} at {at:?}: {}", state(&run));
        }
        finish(&file, &run);
        assert!(
            result(&run) == expected,
            "killed-{k}: champion.json, checkpoint and fitness history equal the uninterrupted run's"
        );
        assert_eq!(fitness_log(&run), json(&run.join("fitness.json")));
        assert_eq!(temp_files(&run), Vec::<String>::new(), "killed-{k}");
    }
    println!("{kills} kills, a whole run takes {span} us");
    assert!(kills >= FOLDERS, "{kills} kills");
}

/// Runs `ares evolve ARGS` with the size of any file it writes limited to `blocks` blocks of
/// the shell's `ulimit -f` (SIGXFSZ ignored, so a write past the limit fails as on a full
/// disk); returns its exit code and stderr.
#[cfg(target_os = "linux")]
fn evolve_on_a_small_disk(blocks: u64, args: &[&OsStr]) -> (Option<i32>, String) {
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" evolve \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_ares"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run ares evolve under sh");
    (out.status.code(), stderr(&out))
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_in_generation_0_leaves_a_resumable_folder() {
    let dir = TempDir::new("full-disk");
    // 200 genomes make a checkpoint of about 50 kB, beside a run record of about 4 kB.
    let file = dir.write(
        "tiny.toml",
        &experiment(
            &dir.join("results"),
            &[
                ("optimizer", "population", "200"),
                ("optimizer", "generations", "2"),
                ("simulation", "steps", "20"),
            ],
        ),
    );
    let whole = dir.join("whole");
    evolve_new(&file, &whole, &[]);
    let expected = result(&whole);
    let mut record_only = 0;
    for blocks in [1, 4, 8, 16, 32, 64, 400] {
        let run = dir.join(&format!("small-{blocks}"));
        let (code, err) = evolve_on_a_small_disk(
            blocks,
            &[
                file.as_os_str(),
                "--out".as_ref(),
                run.as_os_str(),
                "--quiet".as_ref(),
            ],
        );
        assert!(
            matches!(code, Some(0 | 1)),
            "{blocks} blocks: exit {code:?}, an I/O failure or success\n{err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        if run.join("run.json").exists() && !run.join("checkpoint.json").exists() {
            record_only += 1;
        }
        finish(&file, &run);
        assert!(result(&run) == expected, "{blocks} blocks: resumed result");
        assert_eq!(temp_files(&run), Vec::<String>::new());
    }
    assert!(record_only > 0, "some limit left run.json alone");
}

// ---------------------------------------------------------------------------------------------
// The lock
// ---------------------------------------------------------------------------------------------

#[cfg(unix)]
#[test]
fn a_run_folder_in_use_is_refused_to_a_second_run_and_to_a_resume() {
    use std::time::{Duration, Instant};

    let dir = TempDir::new("lock");
    let file = dir.write(
        "long.toml",
        &experiment(
            &dir.join("results"),
            &[("optimizer", "generations", "100000")],
        ),
    );
    let run = dir.join("run");
    let mut first = spawn(&[
        file.as_os_str(),
        "--out".as_ref(),
        run.as_os_str(),
        "--quiet".as_ref(),
        "--threads".as_ref(),
        "1".as_ref(),
    ]);
    let deadline = Instant::now() + Duration::from_secs(20);
    let logged =
        || std::fs::read_to_string(run.join("fitness.jsonl")).map_or(0, |t| t.lines().count());
    while !run.join("checkpoint.json").exists() || logged() < 3 {
        assert!(
            Instant::now() < deadline,
            "no checkpoint and 3 generations after 20 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let named = run.display().to_string();
    let second: Vec<&OsStr> = vec![
        "evolve".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        run.as_os_str(),
        "--quiet".as_ref(),
    ];
    assert_bad_input_run(&second, &[&named, "in use"]);
    let resume: Vec<&OsStr> = vec![
        "evolve".as_ref(),
        "--resume".as_ref(),
        run.as_os_str(),
        "--quiet".as_ref(),
    ];
    assert_bad_input_run(&resume, &[&named, "in use"]);
    assert!(first.try_wait().unwrap().is_none(), "the first run goes on");
    first.kill().expect("kill the first run");
    first.wait().expect("reap it");
    // Free again: the resume runs (and is refused only for its generation count).
    let line = assert_bad_input_run(
        &[
            "evolve".as_ref(),
            "--resume".as_ref(),
            run.as_os_str(),
            "--quiet".as_ref(),
            "--generations".as_ref(),
            "1".as_ref(),
        ],
        &["--generations 1"],
    );
    assert!(!line.contains("in use"), "{line}");

    // Two new runs into one folder at the same moment: one runs, the other is refused.
    let short = dir.write("short.toml", &experiment(&dir.join("results"), &[]));
    let alone = dir.join("alone");
    evolve_new(&short, &alone, &[]);
    for pair in 0..3 {
        let out = dir.join(&format!("pair-{pair}"));
        let args: Vec<&OsStr> = vec![
            short.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref(),
        ];
        let (a, b) = (spawn(&args), spawn(&args));
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let mut codes = [a.status.code(), b.status.code()];
        codes.sort();
        assert_eq!(
            codes,
            [Some(0), Some(2)],
            "pair {pair}: {}{}",
            stderr(&a),
            stderr(&b)
        );
        let refused = if a.status.success() { &b } else { &a };
        let message = stderr(refused);
        assert!(
            message.contains("in use") || message.contains("not empty"),
            "{message}"
        );
        assert!(
            result(&out) == result(&alone),
            "pair {pair}: one run's files"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Records checked, not trusted
// ---------------------------------------------------------------------------------------------

#[test]
fn an_unreadable_champion_is_never_replaced_on_resume() {
    let dir = TempDir::new("bad-champion");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    evolve_new(&file, &run, &["--generations", "2"]);
    let path = run.join("champion.json");
    let named = path.display().to_string();
    let good = std::fs::read(&path).unwrap();
    for bytes in [
        b"not json".to_vec(),
        good[..good.len() / 2].to_vec(),
        b"{}".to_vec(),
        Vec::new(),
    ] {
        std::fs::write(&path, &bytes).unwrap();
        assert_bad_resume(&run, &["--generations", "4"], &[&named]);
    }
    // A folder in its place: unreadable as a file.
    std::fs::remove_file(&path).unwrap();
    std::fs::create_dir(&path).unwrap();
    let record = std::fs::read(run.join("run.json")).unwrap();
    assert_bad_input_run(
        &[
            "evolve".as_ref(),
            "--resume".as_ref(),
            run.as_os_str(),
            "--quiet".as_ref(),
        ],
        &[&named],
    );
    assert_eq!(std::fs::read(run.join("run.json")).unwrap(), record);
    std::fs::remove_dir(&path).unwrap();
    std::fs::write(&path, &good).unwrap();
    evolve_resume(&run, &["--generations", "4"]);
}

/// Writes `value` to `dir/name` and returns the path.
fn write_json(dir: &Path, name: &str, value: &Value) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(value).unwrap()).unwrap();
    path
}

#[test]
fn champions_that_do_not_fit_their_record_are_refused_by_replay_and_validate() {
    let dir = TempDir::new("trust-champion");
    let results = dir.join("results");
    let two = dir.join("two");
    evolve_new(
        &dir.write("two.toml", &experiment(&results, &[])),
        &two,
        &["--generations", "1"],
    );
    let three = dir.join("three");
    let sensors = "[{ angle = 0.5 }, { angle = 0.0 }, { angle = -0.5 }]";
    evolve_new(
        &dir.write(
            "three.toml",
            &experiment(&results, &[("robot", "ir_sensors", sensors)]),
        ),
        &three,
        &["--generations", "1"],
    );
    let good = json(&two.join("champion.json"));
    let other = json(&three.join("champion.json"));
    let fitness = good["fitness"].as_f64().unwrap();
    let mut edits: Vec<(&str, Value, &str)> = Vec::new();
    let mut c = good.clone();
    c["network"] = other["network"].clone();
    edits.push((
        "inputs",
        c,
        "the network has 3 inputs, but the robot's sensors give 2",
    ));
    let mut c = good.clone();
    let g = c["genome"][0].as_f64().unwrap();
    c["genome"][0] = (g * 0.5).into();
    edits.push(("genome", c, "the genome disagrees with the network"));
    let mut c = good.clone();
    c["trials"] = Value::Array(Vec::new());
    edits.push(("no-trials", c, "0 trials recorded"));
    let mut c = good.clone();
    c["fitness"] = (fitness + 0.01).into();
    edits.push(("fitness", c, "disagrees with its trials"));
    let mut c = good.clone();
    c["fitness"] = 1e300.into();
    edits.push(("absurd", c, "disagrees with its trials"));
    for (name, champion, expected) in edits {
        let path = write_json(&dir.0, &format!("{name}.json"), &champion);
        let named = path.display().to_string();
        assert_bad_input_run(&["replay".as_ref(), path.as_os_str()], &[&named, expected]);
        let v = dir.join("v.json");
        assert_bad_input_run(
            &[
                "validate".as_ref(),
                path.as_os_str(),
                "--trials".as_ref(),
                "2".as_ref(),
                "--quiet".as_ref(),
                "--out".as_ref(),
                v.as_os_str(),
            ],
            &[&named, expected],
        );
        assert!(!v.exists());
    }
}

#[test]
fn checkpoints_that_do_not_fit_their_run_are_refused_and_change_no_file() {
    let dir = TempDir::new("trust-checkpoint");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let run = dir.join("run");
    evolve_new(&file, &run, &[]);
    let path = run.join("checkpoint.json");
    let named = path.display().to_string();
    let good = json(&path);
    let mut edits: Vec<(Value, &str)> = Vec::new();
    let mut c = good.clone();
    c["ares_version"] = "9.9.9".into();
    edits.push((c, "9.9.9"));
    let mut c = good.clone();
    c["state"]["progress"]["generation"] = 0.into();
    edits.push((c, "0 generations completed"));
    let mut c = good.clone();
    c["state"]["progress"]["generation"] = 1.into();
    c["state"]["progress"]["evaluations"] = 8.into();
    edits.push((c, "comes from generation"));
    let mut c = good.clone();
    c["state"]["progress"]["champion"]["fitness"] = 1e300.into();
    edits.push((c, "does not re-evaluate"));
    let mut c = good.clone();
    c["state"]["progress"]["best"]["fitness"] = 0.5.into();
    edits.push((c, "does not re-evaluate"));
    for (checkpoint, expected) in edits {
        write_json(&run, "checkpoint.json", &checkpoint);
        // Refused, naming the file, and nothing rewritten: no phantom session in run.json.
        assert_bad_resume(&run, &["--generations", "6"], &[&named, expected]);
    }
    // A fitness log that disagrees with the checkpoint.
    write_json(&run, "checkpoint.json", &good);
    let log = run.join("fitness.jsonl");
    let lines = std::fs::read_to_string(&log).unwrap();
    let short: String = lines.lines().take(2).map(|l| format!("{l}\n")).collect();
    std::fs::write(&log, &short).unwrap();
    assert_bad_resume(
        &run,
        &["--generations", "6"],
        &["fitness.jsonl", "2 generations"],
    );
    let edited = lines.replacen("\"best\":", "\"best\":1e300,\"was\":", 1);
    std::fs::write(&log, &edited).unwrap();
    assert_bad_resume(
        &run,
        &["--generations", "6"],
        &["fitness.jsonl", "outside [0, 1]"],
    );
    std::fs::write(&log, &lines).unwrap();
    evolve_resume(&run, &["--generations", "6"]);
}

// ---------------------------------------------------------------------------------------------
// Writes that do not grow with the run
// ---------------------------------------------------------------------------------------------

#[test]
fn a_checkpoint_is_state_only_and_killed_writers_temp_files_are_swept() {
    let dir = TempDir::new("state-only");
    let file = dir.write("tiny.toml", &experiment(&dir.join("results"), &[]));
    let (short, long) = (dir.join("short"), dir.join("long"));
    evolve_new(&file, &short, &["--generations", "2"]);
    evolve_new(&file, &long, &["--generations", "40"]);
    let size = |d: &Path| std::fs::metadata(d.join("checkpoint.json")).unwrap().len();
    assert!(
        size(&long) * 2 < size(&short) * 3,
        "a checkpoint does not grow with the run: {} bytes after 2 generations, {} after 40",
        size(&short),
        size(&long)
    );
    let log = fitness_log(&long);
    assert_eq!(log.as_array().map(Vec::len), Some(40));
    assert_eq!(without_seconds(&log), curve(&long));

    // Temporary files of killed writers go when the folder is next used.
    for name in [".checkpoint.json.4242-0.tmp", ".run.json.4242.tmp"] {
        std::fs::write(short.join(name), "half").unwrap();
    }
    evolve_resume(&short, &["--generations", "3"]);
    assert_eq!(temp_files(&short), Vec::<String>::new());
    // A folder with nothing but the lock and such files is free for a new run.
    let fresh = dir.join("fresh");
    std::fs::create_dir(&fresh).unwrap();
    std::fs::write(fresh.join(".ares-lock"), "").unwrap();
    std::fs::write(fresh.join(".fitness.json.77-1.tmp"), "half").unwrap();
    evolve_ok(&[
        file.as_os_str(),
        "--out".as_ref(),
        fresh.as_os_str(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(temp_files(&fresh), Vec::<String>::new());
}
