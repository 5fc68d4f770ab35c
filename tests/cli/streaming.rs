//! End-to-end tests of streamed outputs: `ares simulate` writes its CSV, JSON and SVG as the
//! run goes, so its memory does not grow with the run's length, and what it writes is what
//! the library renders from a record held in memory.

use super::{DEFAULT_SCENARIO, TempDir, ares_ok, read};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// The default scenario run for `steps` steps without stopping on collisions.
fn long_scenario(steps: u64) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO);
    let text = read(&path);
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with("steps") && !l.starts_with("stop_on_collision"))
        .map(|l| format!("{l}\n"))
        .collect();
    format!("steps = {steps}\nstop_on_collision = false\n{body}")
}

/// The peak resident memory (kB) of `ares ARGS`, read from `/proc` while it runs (the last
/// reading before it exits), and whether it succeeded.
fn peak_memory_kb(args: &[&std::ffi::OsStr]) -> (u64, bool) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ares"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("run the ares binary");
    let status = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status)
            && let Some(kb) = text
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        {
            peak = peak.max(kb);
        }
        if let Some(exit) = child.try_wait().expect("wait for ares") {
            return (peak, exit.success());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_long_run_writes_its_outputs_in_constant_memory() {
    if !Path::new("/proc/self/status").exists() {
        eprintln!("no /proc here: the memory of a run cannot be read");
        return;
    }
    let dir = TempDir::new("constant-memory");
    let mut peaks = Vec::new();
    for steps in [20_000u64, 200_000] {
        let scenario = dir.write(&format!("{steps}.toml"), &long_scenario(steps));
        let (csv, json, svg) = (dir.join("a.csv"), dir.join("a.json"), dir.join("a.svg"));
        let args = [
            "simulate".as_ref(),
            scenario.as_os_str(),
            "--csv".as_ref(),
            csv.as_os_str(),
            "--json".as_ref(),
            json.as_os_str(),
            "--svg".as_ref(),
            svg.as_os_str(),
            "--ghost".as_ref(),
        ];
        let (peak, ok) = peak_memory_kb(&args);
        assert!(ok, "ares simulate of {steps} steps succeeded");
        let rows = read(&csv).lines().count() as u64;
        assert_eq!(rows, steps + 2, "a header and every step's row");
        peaks.push(peak);
    }
    // Held in memory, 180,000 more rows of 21 columns take 30 MB as doubles alone, and more
    // again as CSV, JSON and SVG text (350 MB in all before the outputs streamed).
    assert!(
        peaks[1] < peaks[0] + 24 * 1024,
        "peak memory of 20,000 steps {} kB, of 200,000 steps {} kB: it grows with the run",
        peaks[0],
        peaks[1]
    );
}

/// The default scenario run in this process with a record held in memory, and its world at
/// the end.
fn library_run() -> (ares_sim::MotionRecord, ares_sim::World) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO);
    let scenario = ares_sim::Scenario::load(&path).expect("the default scenario loads");
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    let steps = scenario.config.steps;
    let mut record = ares_sim::MotionRecord::new(&world, steps as usize + 1);
    ares_sim::run(&mut world, brain.as_mut(), steps, Some(&mut record));
    (record, world)
}

#[test]
fn streamed_svg_and_json_record_match_a_library_run() {
    let dir = TempDir::new("stream-lib");
    let (svg, json) = (dir.join("run.svg"), dir.join("run.json"));
    ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--svg".as_ref(),
        svg.as_os_str(),
        "--rays".as_ref(),
        "--ghost".as_ref(),
        "--json".as_ref(),
        json.as_os_str(),
    ]);
    dir.assert_entries(&["run.json", "run.svg"]);
    let (record, world) = library_run();
    let options = ares_sim::export::svg::SvgOptions {
        sensor_rays: true,
        odometric_ghost: true,
    };
    assert_eq!(
        read(&svg),
        ares_sim::export::svg::to_svg(&world, &record, options)
    );
    let doc: serde_json::Value = serde_json::from_str(&read(&json)).expect("valid JSON");
    assert_eq!(
        doc["summary"]["record"],
        serde_json::to_value(&record).expect("the record as JSON")
    );
}

#[test]
fn streamed_outputs_to_standard_output_are_the_files() {
    let dir = TempDir::new("stream-stdout");
    let (csv, json, svg) = (dir.join("a.csv"), dir.join("a.json"), dir.join("a.svg"));
    ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--csv".as_ref(),
        csv.as_os_str(),
        "--json".as_ref(),
        json.as_os_str(),
        "--svg".as_ref(),
        svg.as_os_str(),
    ]);
    let printed = ares_ok([
        "simulate",
        DEFAULT_SCENARIO,
        "--csv",
        "-",
        "--json",
        "-",
        "--svg",
        "-",
    ]);
    assert!(
        printed == read(&csv) + &read(&json) + &read(&svg),
        "standard output holds the CSV, the JSON and the SVG, in that order"
    );
    dir.assert_entries(&["a.csv", "a.json", "a.svg"]);
}

/// `ares replay` streams its trace by running the trial itself; with `--html` it replays
/// through the library's `replay` (the page needs the whole trace): both give the same files.
#[test]
fn a_streamed_replay_is_the_replay_the_viewer_shows() {
    use super::validate::{FEEDFORWARD, NOISY, argv, evolve};
    let dir = TempDir::new("stream-replay");
    let run = evolve(&dir, "run", FEEDFORWARD, "", NOISY);
    for extra in [&[][..], &["--seed", "5"], &["--trial", "2"]] {
        let outputs = |name: &str| ["csv", "json", "svg"].map(|e| dir.join(&format!("{name}.{e}")));
        let (streamed, viewed) = (outputs("streamed"), outputs("viewed"));
        let args = |o: &[std::path::PathBuf; 3]| {
            let mut a = argv(&[
                &"replay", &run, &"--csv", &o[0], &"--json", &o[1], &"--svg", &o[2], &"--ghost",
            ]);
            a.extend(extra.iter().map(Into::into));
            a
        };
        let printed = ares_ok(args(&streamed));
        let mut with_page = args(&viewed);
        with_page.extend(argv(&[&"--html", &dir.join("page.html")]));
        assert_eq!(ares_ok(with_page), printed, "{extra:?}: the same summary");
        for (a, b) in streamed.iter().zip(&viewed) {
            assert!(
                read(a) == read(b),
                "{extra:?}: {} and {}",
                a.display(),
                b.display()
            );
        }
    }
}
