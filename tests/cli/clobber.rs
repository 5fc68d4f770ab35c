//! End-to-end tests that outputs never overwrite inputs or each other, and that a command with
//! several outputs writes all of them or none: `ares replay RUN --csv RUN/champion.json` and
//! `ares validate RUN --out RUN/champion.json` are refused instead of destroying the champion,
//! `--out v.svg` is refused instead of writing the JSON and the plot to one file, and an
//! output that cannot be written leaves the others' files as they were.

use super::evolve::snapshot;
use super::validate::{FEEDFORWARD, NOISY, argv, evolve};
use super::{DEFAULT_SCENARIO, TempDir, ares, read, stderr, stdout};
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Runs `ares ARGS` and checks it is refused as bad input (exit code 2) with one error line
/// naming `flag` and `path`, writing nothing to stdout.
fn assert_refused(args: &[OsString], flag: &str, path: &Path) {
    let out = ares(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "exit code of {args:?}:\n{err}");
    assert_eq!(stdout(&out), "", "nothing on stdout for {args:?}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line on stderr, got:\n{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    assert!(lines[0].contains(flag), "the error names {flag}: {err}");
    let shown = path.display().to_string();
    assert!(lines[0].contains(&shown), "the error names {shown}: {err}");
}

/// A tiny evolved run folder `dir/run`, and a copy of its files.
fn run_folder(dir: &TempDir) -> (PathBuf, std::collections::BTreeMap<String, Vec<u8>>) {
    let run = evolve(dir, "run", FEEDFORWARD, "", NOISY);
    let before = snapshot(&run);
    (run, before)
}

#[test]
fn simulate_refuses_to_write_over_its_scenario() {
    let dir = TempDir::new("clobber-scenario");
    let text = read(&Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO));
    let scenario = dir.write("s.toml", &text);
    let same = dir.join("sub/../s.toml");
    std::fs::create_dir(dir.join("sub")).expect("make a sub-folder");
    for flag in ["--csv", "--json", "--svg"] {
        assert_refused(&argv(&[&"simulate", &scenario, &flag, &same]), flag, &same);
        assert_eq!(read(&scenario), text, "{flag}: the scenario is untouched");
    }
    dir.assert_entries(&["s.toml", "sub"]);
}

#[test]
fn replay_and_validate_refuse_to_write_over_the_champion() {
    let dir = TempDir::new("clobber-champion");
    let (run, before) = run_folder(&dir);
    let champion = run.join("champion.json");
    for flag in ["--csv", "--json", "--svg", "--html"] {
        assert_refused(&argv(&[&"replay", &run, &flag, &champion]), flag, &champion);
        assert!(
            snapshot(&run) == before,
            "{flag}: the run folder is untouched"
        );
    }
    // Given as the champion file itself, by another spelling.
    let spelled = run.join(".").join("champion.json");
    assert_refused(
        &argv(&[&"replay", &champion, &"--csv", &spelled]),
        "--csv",
        &spelled,
    );
    assert_refused(
        &argv(&[
            &"validate",
            &run,
            &"--trials",
            &"2",
            &"--quiet",
            &"--out",
            &champion,
        ]),
        "--out",
        &champion,
    );
    // The plot beside --out (a .json file, the older spelling) would be the champion.
    let beside = run.join("champion-copy.json");
    let champion_svg = run.join("champion-copy.svg");
    std::fs::copy(&champion, &champion_svg).expect("copy the champion");
    let before = snapshot(&run);
    assert_refused(
        &argv(&[
            &"validate",
            &champion_svg,
            &"--trials",
            &"2",
            &"--quiet",
            &"--out",
            &beside,
        ]),
        "--out",
        &champion_svg,
    );
    assert!(snapshot(&run) == before, "the run folder is untouched");
}

#[test]
fn validate_refuses_an_out_that_is_a_file_but_no_json() {
    let dir = TempDir::new("clobber-validate-svg");
    let (run, before) = run_folder(&dir);
    // --out is a folder; an existing file that is not the older spelling's .json is refused
    // rather than replaced.
    let out = dir.write("v.svg", "<svg/>\n");
    assert_refused(
        &argv(&[
            &"validate",
            &run,
            &"--trials",
            &"2",
            &"--quiet",
            &"--out",
            &out,
        ]),
        "--out",
        &out,
    );
    assert_eq!(read(&out), "<svg/>\n", "the file is untouched");
    assert!(snapshot(&run) == before, "the run folder is untouched");
}

#[test]
fn two_outputs_of_one_command_are_refused_when_they_are_one_file() {
    let dir = TempDir::new("clobber-outputs");
    let (run, _) = run_folder(&dir);
    std::fs::create_dir(dir.join("sub")).expect("make a sub-folder");
    let (a, also_a) = (dir.join("a.out"), dir.join("sub/../a.out"));
    assert_refused(
        &argv(&[
            &"simulate",
            &DEFAULT_SCENARIO,
            &"--csv",
            &a,
            &"--json",
            &also_a,
        ]),
        "--json",
        &also_a,
    );
    assert_refused(
        &argv(&[&"replay", &run, &"--csv", &a, &"--svg", &a]),
        "--svg",
        &a,
    );
    assert_refused(
        &argv(&[&"replay", &run, &"--json", &a, &"--html", &also_a]),
        "--html",
        &also_a,
    );
    assert!(!a.exists(), "nothing written");
}

#[test]
fn plot_refuses_two_runs_whose_pictures_would_share_a_name() {
    let dir = TempDir::new("clobber-plot");
    let (run, _) = run_folder(&dir);
    let (a, b) = (dir.join("a/run"), dir.join("b/run"));
    for copy in [&a, &b] {
        std::fs::create_dir_all(copy).expect("make a run folder");
        for (name, bytes) in snapshot(&run) {
            std::fs::write(copy.join(name), bytes).expect("copy the run");
        }
    }
    let out = dir.join("pictures");
    std::fs::create_dir(&out).expect("make the picture folder");
    assert_refused(
        &argv(&[&"plot", &a, &b, &"--out", &out]),
        &a.display().to_string(),
        &b,
    );
    assert_eq!(
        std::fs::read_dir(&out).expect("list").count(),
        0,
        "no picture"
    );
}

#[cfg(target_os = "linux")]
#[test]
fn an_output_that_cannot_be_written_leaves_the_others_untouched() {
    let dir = TempDir::new("all-or-nothing");
    let (run, _) = run_folder(&dir);
    let kept = dir.write("kept.csv", "known content\n");
    // A folder that exists but where no file can be made, whoever runs the test.
    let unwritable = Path::new("/proc/ares-test-output.json");
    for args in [
        argv(&[&"replay", &run, &"--csv", &kept, &"--json", &unwritable]),
        argv(&[
            &"simulate",
            &DEFAULT_SCENARIO,
            &"--csv",
            &kept,
            &"--json",
            &unwritable,
        ]),
    ] {
        let out = ares(&args);
        assert!(!out.status.success(), "{args:?} fails");
        assert!(
            stderr(&out).contains("ares-test-output.json"),
            "the error names the output: {}",
            stderr(&out)
        );
        assert_eq!(
            read(&kept),
            "known content\n",
            "{args:?}: the CSV is untouched"
        );
    }
    let hidden: Vec<String> = dir
        .entries()
        .into_iter()
        .filter(|e| e.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "temporary files left behind: {hidden:?}");
}
