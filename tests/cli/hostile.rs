//! Inputs a hostile user would try: every one is refused as bad input (exit code 2) with one
//! short, located line on stderr that cannot drive the terminal, before any folder is made or
//! any work is done.

use super::evolve::{assert_bad_experiment, evolve_new, evolve_resume, experiment, json, snapshot};
use super::{TempDir, assert_bad_input_run};
use std::ffi::OsStr;
use std::path::Path;

#[test]
fn control_characters_in_a_refused_value_are_escaped() {
    for (section, key) in [("task", "kind"), ("brain", "activation"), ("", "name")] {
        let (_, _, line) = assert_bad_experiment(
            &[(section, key, r#""\u001b[2J\u001b]0;owned\u0007x""#)],
            &[],
            &[key, "\\u{1b}[2J", "\\u{7}"],
        );
        assert!(!line.chars().any(|c| c.is_control()), "{line:?}");
    }
}

#[test]
fn a_long_list_in_an_error_is_cut_with_a_count_of_the_rest() {
    // Twenty IR sensors of three rays give 20 inputs; the brain claims one.
    let sensors: Vec<String> = (0..20)
        .map(|i| format!("{{ angle = {:.2} }}", f64::from(i) * 0.3 - 3.0))
        .collect();
    let sensors = format!("[{}]", sensors.join(", "));
    let (_, _, line) = assert_bad_experiment(
        &[("robot", "ir_sensors", &sensors), ("brain", "inputs", "1")],
        &[],
        &["brain.inputs", "and 12 more"],
    );
    assert!(line.len() < 400, "{} characters: {line}", line.len());
}

/// Runs `ares ARGS`, killing it if it has not ended within 20 s (a hang is a failure).
fn ares_within(args: &[&OsStr]) -> (Option<i32>, String) {
    use std::time::{Duration, Instant};
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ares"))
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run ares");
    let deadline = Instant::now() + Duration::from_secs(20);
    while child.try_wait().expect("wait for ares").is_none() {
        if Instant::now() > deadline {
            child.kill().expect("kill a hung ares");
            let _ = child.wait();
            panic!("ares {args:?} hung for 20 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("collect ares's stderr");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[cfg(unix)]
#[test]
fn fifos_devices_and_folders_as_inputs_are_refused_at_once() {
    let tmp = TempDir::new("hostile-kinds");
    let fifo = tmp.join("champion.json");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let folder = tmp.join("folder.toml");
    std::fs::create_dir(&folder).unwrap();
    let zero = std::path::Path::new("/dev/zero");
    let cases: Vec<(Vec<&OsStr>, &Path, &str)> = vec![
        (vec!["replay".as_ref(), fifo.as_os_str()], &fifo, "a FIFO"),
        (vec!["validate".as_ref(), fifo.as_os_str()], &fifo, "a FIFO"),
        (vec!["replay".as_ref(), zero.as_os_str()], zero, "a device"),
        (
            vec!["evolve".as_ref(), zero.as_os_str(), "-q".as_ref()],
            zero,
            "a device",
        ),
        (
            vec!["simulate".as_ref(), zero.as_os_str()],
            zero,
            "a device",
        ),
        (
            vec!["simulate".as_ref(), folder.as_os_str()],
            &folder,
            "a folder",
        ),
        (vec!["check".as_ref(), fifo.as_os_str()], &fifo, "a FIFO"),
    ];
    for (args, path, what) in cases {
        let (code, err) = ares_within(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(&path.display().to_string()), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
        assert!(err.contains("not a regular file"), "{args:?}: {err}");
    }
    let mut entries: Vec<String> = tmp.entries().into_iter().collect();
    entries.sort();
    assert_eq!(entries, ["champion.json", "folder.toml"], "nothing written");
}

#[test]
fn an_input_over_its_cap_is_refused_naming_the_cap() {
    let tmp = TempDir::new("hostile-cap");
    let big = tmp.join("big.toml");
    let file = std::fs::File::create(&big).unwrap();
    // A sparse file one byte over the 16 MiB cap: nothing is read.
    file.set_len(ares_rng_cap() + 1).unwrap();
    let (code, err) = ares_within(&["simulate".as_ref(), big.as_os_str()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("big.toml") && err.contains("larger than 16 MiB"),
        "{err}"
    );
}

/// The cap of experiment and scenario files, as docs/limits-and-file-formats.md gives it.
fn ares_rng_cap() -> u64 {
    16 << 20
}

/// Replaces the first `"key": old` of the JSON file `path` by `"key": new`.
fn edit_json(path: &Path, key: &str, old: &str, new: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    let (from, to) = (
        format!("\n  \"{key}\": {old},"),
        format!("\n  \"{key}\": {new},"),
    );
    assert!(text.contains(&from), "{} has no {from:?}", path.display());
    std::fs::write(path, text.replacen(&from, &to, 1)).unwrap();
}

#[test]
fn a_run_record_that_disagrees_with_the_checkpoint_or_champion_is_refused() {
    let tmp = TempDir::new("hostile-record");
    let file = tmp.write("tiny.toml", &experiment(&tmp.join("runs"), &[]));
    let run = tmp.join("run");
    evolve_new(&file, &run, &["--generations", "2"]);
    let champion = run.join("champion.json");
    let generation = json(&champion)["generation"].to_string();
    let cases = [
        ("run.json", "seed", "7", "8", "checkpoint.json"),
        (
            "champion.json",
            "generation",
            generation.as_str(),
            "3",
            "run.json",
        ),
    ];
    for (name, key, old, new, other) in cases {
        let path = run.join(name);
        let kept = std::fs::read(&path).unwrap();
        edit_json(&path, key, old, new);
        let before = snapshot(&run);
        let args: [&OsStr; 6] = [
            "evolve".as_ref(),
            "--resume".as_ref(),
            run.as_os_str(),
            "-q".as_ref(),
            "--generations".as_ref(),
            "4".as_ref(),
        ];
        let line = assert_bad_input_run(&args, &[name, other]);
        assert!(line.contains(&path.display().to_string()), "{line}");
        assert!(snapshot(&run) == before, "{name}: nothing written");
        std::fs::write(&path, kept).unwrap();
    }
    evolve_resume(&run, &["--generations", "4"]);
}

#[test]
fn a_long_name_or_an_impossible_output_is_refused_before_any_folder_is_made() {
    let long = format!("\"{}\"", "n".repeat(300));
    let (_, _, line) = assert_bad_experiment(
        &[("", "name", &long)],
        &[],
        &["`name`", "300 characters", "at most 128"],
    );
    assert!(line.len() < 400, "{line}");
    // Without --out: the default run folder `<output>/<name>` under a fresh `results`.
    let tmp = TempDir::new("hostile-output");
    let results = tmp.join("results");
    let blocker = tmp.write("file", "a file where a folder goes");
    for (output, name) in [
        (&results, "n".repeat(129)),
        (&blocker.join("sub"), "tiny".into()),
    ] {
        let edits = [("", "name", format!("\"{name}\""))];
        let edits: Vec<(&str, &str, &str)> =
            edits.iter().map(|(s, k, v)| (*s, *k, v.as_str())).collect();
        let file = tmp.write("bad.toml", &experiment(output, &edits));
        let (code, err) = ares_within(&["evolve".as_ref(), file.as_os_str(), "-q".as_ref()]);
        assert_eq!(code, Some(2), "{err}");
        assert!(
            err.contains("bad.toml") || err.contains(&output.display().to_string()),
            "{err}"
        );
        let mut entries: Vec<String> = tmp.entries().into_iter().collect();
        entries.sort();
        assert_eq!(entries, ["bad.toml", "file"], "no folder made: {err}");
    }
}

#[test]
fn skip_measure_leaves_the_champions_measurement_out_and_says_so() {
    let tmp = TempDir::new("hostile-measure");
    let file = tmp.write(
        "tiny.toml",
        &experiment(
            &tmp.join("runs"),
            &[
                ("optimizer", "generations", "1"),
                ("task", "measure_trials", "2000"),
            ],
        ),
    );
    let (measured, skipped) = (tmp.join("measured"), tmp.join("skipped"));
    let clock = std::time::Instant::now();
    evolve_new(&file, &measured, &["--threads", "1"]);
    let with = clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    evolve_new(&file, &skipped, &["--threads", "1", "--skip-measure"]);
    let without = clock.elapsed().as_secs_f64();
    let (a, b) = (
        json(&measured.join("champion.json")),
        json(&skipped.join("champion.json")),
    );
    assert_eq!(a["measured_trials"], 2000);
    assert!(a["measured_fitness"].is_f64() && a.get("measurement_skipped").is_none());
    assert_eq!(b["measurement_skipped"], true);
    assert!(b["measured_fitness"].is_null() && b["measured_trials"] == 0);
    assert_eq!(a["genome"], b["genome"], "the same champion");
    // One generation of 8 individuals on 2 trials (and 20 selection trials) against 2,000
    // trials of measurement: most of a short run's time, which the flag saves.
    assert!(
        2.0 * without < with,
        "{without} s skipped, {with} s measured"
    );
    // The skipped champion replays and validates as any other.
    super::ares_ok([
        "validate".as_ref(),
        skipped.as_os_str(),
        "--trials".as_ref(),
        "2".as_ref(),
    ]);
}
