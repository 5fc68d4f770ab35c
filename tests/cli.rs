//! End-to-end tests of the `ares` command: the real binary is run with `std::process::Command`
//! on the shipped scenarios and on scenarios written to fresh temporary folders, and its exit
//! codes, standard streams and output files (CSV, JSON, SVG) are checked.

use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "cli/browser.rs"]
mod browser;
#[path = "cli/clobber.rs"]
mod clobber;
#[path = "cli/compare.rs"]
mod compare;
#[path = "cli/evolve.rs"]
mod evolve;
#[path = "cli/hostile.rs"]
mod hostile;
#[path = "cli/inputs.rs"]
mod inputs;
#[cfg(unix)]
#[path = "cli/links.rs"]
mod links;
#[path = "cli/plot.rs"]
mod plot;
#[path = "cli/qd.rs"]
mod qd;
#[path = "cli/run_folder.rs"]
mod run_folder;
#[path = "cli/streaming.rs"]
mod streaming;
#[path = "cli/team_outputs.rs"]
mod team_outputs;
#[path = "cli/team_replay.rs"]
mod team_replay;
#[path = "cli/teams.rs"]
mod teams;
#[path = "fuzz/timed_run.rs"]
mod timed_run;
#[path = "cli/tooling.rs"]
mod tooling;
#[path = "cli/validate.rs"]
mod validate;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A fresh folder under the system's temporary folder, removed again when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(label: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let path = std::env::temp_dir().join(format!(
            "ares-cli-test-{}-{label}-{n}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&path).expect("create the temporary folder");
        TempDir(path)
    }

    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// Writes `text` to the file `name` in this folder and returns its path.
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.join(name);
        std::fs::write(&path, text).expect("write a test file");
        path
    }

    /// The names of every entry in the folder (hidden ones included).
    fn entries(&self) -> BTreeSet<String> {
        std::fs::read_dir(&self.0)
            .expect("list the temporary folder")
            .map(|e| {
                e.expect("read a folder entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect()
    }

    fn assert_entries(&self, expected: &[&str]) {
        let expected: BTreeSet<String> = expected.iter().map(|s| s.to_string()).collect();
        assert_eq!(
            self.entries(),
            expected,
            "unexpected files in {}",
            self.0.display()
        );
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `ares` with these arguments from the package's root folder.
fn ares<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_ares"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run the ares binary")
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).expect("stdout is UTF-8")
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).expect("stderr is UTF-8")
}

/// Runs `ares` and asserts that it succeeded without writing to stderr; returns stdout.
fn ares_ok<I, S>(args: I) -> String
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let args: Vec<S> = args.into_iter().collect();
    let shown: Vec<String> = args
        .iter()
        .map(|a| a.as_ref().to_string_lossy().into_owned())
        .collect();
    let out = ares(args);
    assert!(
        out.status.success(),
        "ares {shown:?} failed with {:?}\nstderr:\n{}",
        out.status.code(),
        stderr(&out)
    );
    assert!(
        !stderr(&out).contains("panicked"),
        "ares {shown:?} panicked:\n{}",
        stderr(&out)
    );
    stdout(&out)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()))
}

const DEFAULT_SCENARIO: &str = "experiments/scenarios/arsim-default.toml";

/// A parsed CSV file: the header and the rows, as text.
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn parse(text: &str) -> Self {
        assert!(text.ends_with('\n'), "the CSV ends with a newline");
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .expect("a header line")
            .split(',')
            .map(String::from)
            .collect();
        let rows: Vec<Vec<String>> = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(
                r.len(),
                header.len(),
                "row {i} has as many cells as the header"
            );
        }
        Csv { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }

    fn num(&self, row: usize, name: &str) -> f64 {
        let text = &self.rows[row][self.col(name)];
        text.parse()
            .unwrap_or_else(|e| panic!("row {row} column {name}: {text:?}: {e}"))
    }
}

// ---------------------------------------------------------------------------------------------
// ares simulate: summary and outputs
// ---------------------------------------------------------------------------------------------

#[test]
fn simulate_default_prints_summary() {
    let out = ares_ok(["simulate", DEFAULT_SCENARIO]);
    assert!(out.contains("1000 of 1000"), "summary:\n{out}");
    assert!(out.contains("no collision"), "summary:\n{out}");
    assert!(
        out.contains("arsim-1.1.9"),
        "summary names the physics:\n{out}"
    );
    assert!(out.contains("seed 1"), "summary names the seed:\n{out}");
    assert!(out.contains("robot-steps/s"), "summary:\n{out}");
}

#[test]
fn csv_output_is_complete_and_round_trips() {
    let dir = TempDir::new("csv");
    let file = dir.join("run.csv");
    let printed = ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--csv".as_ref(),
        file.as_os_str(),
    ]);
    assert_eq!(
        printed, "",
        "nothing is printed when an output file is asked for"
    );
    dir.assert_entries(&["run.csv"]);
    let text = read(&file);
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("step,time,x,y,heading,V,phidot,"),
        "{header}"
    );
    assert!(
        header.contains(",ir1,ir2,odo_x,odo_y,odo_heading,"),
        "{header}"
    );
    assert!(header.ends_with(",collided"), "{header}");

    let csv = Csv::parse(&text);
    assert_eq!(csv.rows.len(), 1001, "row 0 plus one row per step");
    let (step, collided) = (csv.col("step"), csv.col("collided"));
    for (i, row) in csv.rows.iter().enumerate() {
        assert_eq!(row[step], i.to_string(), "step column of row {i}");
        assert_eq!(row[collided], "0", "no collision in row {i}");
        for (j, cell) in row.iter().enumerate() {
            if j == step || j == collided {
                continue;
            }
            let v: f64 = cell
                .parse()
                .unwrap_or_else(|e| panic!("row {i} column {}: {cell:?}: {e}", csv.header[j]));
            assert!(v.is_finite(), "row {i} column {}: {cell}", csv.header[j]);
            assert_eq!(
                format!("{v}"),
                *cell,
                "row {i} column {} is not the shortest round-trip text",
                csv.header[j]
            );
        }
    }
    // Row 0 is the initial state.
    assert_eq!(csv.num(0, "time"), 0.0);
    assert_eq!(csv.num(0, "x"), -0.2);
    assert_eq!(csv.num(0, "y"), 0.0);
    assert_eq!(csv.num(0, "heading"), 0.0);
    assert_eq!(csv.num(0, "V"), 0.0);
    // Time advances by dt = 0.01.
    assert!((csv.num(1000, "time") - 10.0).abs() < 1e-9);
    // The robot moved.
    assert!(csv.num(1000, "x") != -0.2);

    // `--csv -` writes the same CSV to stdout, and nothing else.
    let piped = ares_ok(["simulate", DEFAULT_SCENARIO, "--csv", "-"]);
    assert_eq!(piped, text);
    dir.assert_entries(&["run.csv"]);
}

#[test]
fn csv_output_matches_a_library_run() {
    let dir = TempDir::new("csv-lib");
    let file = dir.join("run.csv");
    ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--csv".as_ref(),
        file.as_os_str(),
    ]);
    let scenario_path = Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO);
    let scenario = ares_sim::Scenario::load(&scenario_path).expect("the default scenario loads");
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    let steps = scenario.config.steps;
    let mut record = ares_sim::MotionRecord::new(&world, steps as usize + 1);
    let summary = ares_sim::run(&mut world, brain.as_mut(), steps, Some(&mut record));
    assert_eq!(summary.steps, 1000);
    assert_eq!(read(&file), ares_sim::export::csv::to_csv(&record));
}

#[test]
fn json_output_has_resolved_scenario_summary_and_record() {
    let dir = TempDir::new("json");
    let json_file = dir.join("run.json");
    let csv_file = dir.join("run.csv");
    ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--json".as_ref(),
        json_file.as_os_str(),
        "--csv".as_ref(),
        csv_file.as_os_str(),
    ]);
    dir.assert_entries(&["run.csv", "run.json"]);
    let doc: serde_json::Value = serde_json::from_str(&read(&json_file)).expect("valid JSON");

    assert_eq!(doc["ares_version"], env!("CARGO_PKG_VERSION"));
    assert!(
        doc["scenario_file"]
            .as_str()
            .unwrap()
            .ends_with("arsim-default.toml"),
        "{}",
        doc["scenario_file"]
    );
    let sc = &doc["scenario"];
    // Values from the file.
    assert_eq!(sc["steps"], 1000);
    assert_eq!(sc["dt"], 0.01);
    assert_eq!(sc["physics"], "arsim-1.1.9");
    assert_eq!(sc["seed"], 1);
    assert_eq!(sc["brain"]["kind"], "linear");
    assert_eq!(sc["brain"]["bias"], serde_json::json!([0.3, 0.3]));
    assert_eq!(sc["robot"]["x"], -0.2);
    assert_eq!(sc["robot"]["ir_sensors"][0]["noise"], 0.02);
    // Defaults the file does not mention, filled in.
    assert_eq!(sc["stop_on_collision"], true);
    assert_eq!(sc["robot"]["body"]["mass"], 3.0);
    assert_eq!(sc["robot"]["body"]["radius"], 0.2);
    assert_eq!(sc["robot"]["motors"]["max_voltage"], 12.0);
    assert_eq!(sc["robot"]["ir_sensors"].as_array().unwrap().len(), 2);
    assert_eq!(sc["robot"]["ir_sensors"][1]["rays"], 3);
    assert_eq!(sc["timing"]["accept_unrealistic"], false);

    let summary = &doc["summary"];
    assert_eq!(summary["steps"], 1000);
    assert_eq!(summary["collided"], false);
    assert_eq!(summary["terminated_by_collision"], false);
    assert!(summary["distance"].as_f64().unwrap() > 0.0);

    let record = &summary["record"];
    let columns: Vec<&str> = record["columns"]
        .as_array()
        .expect("record.columns is an array")
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let values = record["values"]
        .as_array()
        .expect("record.values is an array");
    let csv = Csv::parse(&read(&csv_file));
    assert_eq!(columns, csv.header);
    assert_eq!(values.len(), 1001 * columns.len());
    let cell = |row: usize, name: &str| {
        let j = columns.iter().position(|c| *c == name).unwrap();
        values[row * columns.len() + j].as_f64().unwrap()
    };
    for (row, name) in [
        (0, "x"),
        (1, "x"),
        (1, "V"),
        (500, "heading"),
        (500, "ir1"),
        (777, "odo_y"),
        (1000, "y"),
        (1000, "tauR"),
        (1000, "collided"),
    ] {
        assert_eq!(
            cell(row, name),
            csv.num(row, name),
            "row {row} column {name}"
        );
    }
    assert_eq!(
        summary["final_pose"]["x"].as_f64().unwrap(),
        csv.num(1000, "x")
    );
    assert_eq!(
        summary["final_pose"]["y"].as_f64().unwrap(),
        csv.num(1000, "y")
    );
    assert_eq!(
        summary["final_pose"]["heading"].as_f64().unwrap(),
        csv.num(1000, "heading")
    );
}

/// Checks that every tag of the SVG is closed in order (attribute values hold no `<` or `>`).
fn assert_balanced_tags(svg: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(open) = rest.find('<') {
        let close = rest[open..].find('>').expect("every tag is closed with >") + open;
        let tag = &rest[open + 1..close];
        rest = &rest[close + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack
                .pop()
                .unwrap_or_else(|| panic!("</{name}> closes nothing"));
            assert_eq!(top, name.trim(), "mismatched closing tag");
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            let name = tag.split_whitespace().next().expect("a tag name");
            stack.push(name.to_string());
        }
    }
    assert!(stack.is_empty(), "unclosed tags: {stack:?}");
}

#[test]
fn svg_output_draws_arena_path_robot_and_options() {
    let dir = TempDir::new("svg");
    let cases: [(&str, &[&str], bool, bool); 4] = [
        ("plain.svg", &[], false, false),
        ("rays.svg", &["--rays"], true, false),
        ("ghost.svg", &["--ghost"], false, true),
        ("both.svg", &["--rays", "--ghost"], true, true),
    ];
    for (name, flags, rays, ghost) in cases {
        let file = dir.join(name);
        let mut args: Vec<&OsStr> = vec![
            "simulate".as_ref(),
            DEFAULT_SCENARIO.as_ref(),
            "--svg".as_ref(),
            file.as_os_str(),
        ];
        args.extend(flags.iter().map(OsStr::new));
        ares_ok(&args);
        let svg = read(&file);
        assert!(svg.starts_with("<svg"), "{name} starts with <svg");
        assert!(
            svg.trim_end().ends_with("</svg>"),
            "{name} ends with </svg>"
        );
        assert_balanced_tags(&svg);
        assert!(svg.contains(r#"id="arena""#), "{name} has the arena");
        assert_eq!(
            svg.matches("<polygon").count(),
            6,
            "{name}: six arena polygons"
        );
        assert!(svg.contains(r#"id="path""#), "{name} has the path");
        assert!(svg.contains(r#"id="robot""#), "{name} has the robot");
        assert_eq!(
            svg.contains(r#"id="rays""#),
            rays,
            "{name}: rays drawn iff --rays"
        );
        assert_eq!(
            svg.contains(r#"id="odometer""#),
            ghost,
            "{name}: odometer ghost drawn iff --ghost"
        );
        if rays {
            // Two IR sensors of three rays each.
            let group = &svg[svg.find(r#"id="rays""#).unwrap()..];
            let group = &group[..group.find("</g>").unwrap()];
            assert_eq!(group.matches("<line").count(), 6, "{name}: 2 x 3 rays");
        }
    }
    dir.assert_entries(&["plain.svg", "rays.svg", "ghost.svg", "both.svg"]);
}

// ---------------------------------------------------------------------------------------------
// Reproducibility and collisions
// ---------------------------------------------------------------------------------------------

fn noisy_scenario(seed: u64) -> String {
    format!(
        "steps = 600\ndt = 0.01\nphysics = \"textbook\"\nseed = {seed}\n\n\
         [[robot.ir_sensors]]\nangle = 0.7854\nnoise = 0.05\n\
         [[robot.ir_sensors]]\nangle = -0.7854\nnoise = 0.05\n\n\
         [robot.odometer]\nnoise = 0.001\n\n\
         [brain]\nkind = \"linear\"\nbias = [0.4, 0.4]\nweights = [[-1.0, -1.5], [-1.5, -1.0]]\n"
    )
}

#[test]
fn noisy_runs_are_reproducible_and_depend_on_the_seed() {
    let dir = TempDir::new("repro");
    let nine = dir.write("seed9.toml", &noisy_scenario(9));
    let ten = dir.write("seed10.toml", &noisy_scenario(10));
    let run = |scenario: &Path, out: &str| {
        let file = dir.join(out);
        ares_ok([
            "simulate".as_ref(),
            scenario.as_os_str(),
            "--csv".as_ref(),
            file.as_os_str(),
        ]);
        std::fs::read(&file).expect("read the CSV")
    };
    let a = run(&nine, "a.csv");
    let b = run(&nine, "b.csv");
    let c = run(&ten, "c.csv");
    assert!(!a.is_empty());
    assert!(a == b, "two runs with seed 9 give byte-identical CSVs");
    assert!(a != c, "seeds 9 and 10 give different CSVs");
    // The noise shows in the odometer: its estimate drifts from the true pose.
    let csv = Csv::parse(std::str::from_utf8(&a).unwrap());
    let last = csv.rows.len() - 1;
    assert!(csv.num(last, "odo_x") != csv.num(last, "x"));
    dir.assert_entries(&["seed9.toml", "seed10.toml", "a.csv", "b.csv", "c.csv"]);
}

#[test]
fn collision_ends_the_run() {
    let dir = TempDir::new("collide");
    let scenario = dir.write(
        "collide.toml",
        "physics = \"arsim-1.1.9\"\n\n[brain]\nkind = \"constant\"\nsignals = [0.5, 0.5]\n",
    );
    let file = dir.join("collide.csv");
    ares_ok([
        "simulate".as_ref(),
        scenario.as_os_str(),
        "--csv".as_ref(),
        file.as_os_str(),
    ]);
    let csv = Csv::parse(&read(&file));
    let n = csv.rows.len();
    assert!(
        n > 2 && n < 1001,
        "{n} rows: the run ended before 1000 steps"
    );
    let last = n - 1;
    assert_eq!(
        csv.rows[last][csv.col("collided")],
        "1",
        "the last row collided"
    );
    assert_eq!(
        csv.rows[last - 1][csv.col("collided")],
        "0",
        "the row before did not"
    );
    for r in 0..last {
        assert_eq!(csv.rows[r][csv.col("collided")], "0", "row {r}");
    }
    // Straight east along y = 0 into the east wall at x = 1.8 (radius 0.2).
    assert!(csv.num(last, "x") + 0.2 >= 1.8, "touches the east wall");
    assert!(
        csv.num(last - 1, "x") + 0.2 < 1.8,
        "not touching one step before"
    );
    for r in 0..n {
        assert_eq!(csv.num(r, "y"), 0.0, "row {r} stays on y = 0");
        assert_eq!(csv.num(r, "heading"), 0.0, "row {r} keeps heading 0");
    }

    let summary = ares_ok(["simulate".as_ref(), scenario.as_os_str()]);
    assert!(
        summary.contains(&format!("{last} of 1000")),
        "summary names {last} steps:\n{summary}"
    );
    assert!(
        summary.contains(&format!("ended by a collision at step {last}")),
        "{summary}"
    );
}

// ---------------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------------

/// Where the error message must place the problem.
enum At {
    /// On this line of the scenario file.
    Line(usize),
}

/// Runs `ares simulate` and checks it fails as bad input, with one `error:` line on stderr
/// that contains every string of `expected`; returns that line.
fn assert_bad_input_run(args: &[&OsStr], expected: &[&str]) -> String {
    let out = ares(args);
    let err = stderr(&out);
    assert_eq!(
        out.status.code(),
        Some(2),
        "exit code of {args:?}; stderr:\n{err}"
    );
    assert!(!err.contains("panicked"), "panic for {args:?}:\n{err}");
    assert_eq!(stdout(&out), "", "nothing on stdout for {args:?}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "exactly one line on stderr, got:\n{err}");
    let line = lines[0];
    assert!(line.starts_with("error: "), "{line}");
    for e in expected {
        assert!(line.contains(e), "message lacks {e:?}: {line}");
    }
    line.to_string()
}

/// Writes `scenario` as `bad.toml` in a fresh folder, runs it with CSV, SVG and JSON outputs
/// into that folder, and checks it is refused as bad input naming the file, `key`, the line
/// (`at`) and every string of `expected`, without leaving any file behind.
fn assert_bad_scenario(scenario: &str, key: &str, at: At, expected: &[&str]) -> String {
    let dir = TempDir::new("bad");
    let path = dir.write("bad.toml", scenario);
    let (csv, svg, json) = (
        dir.join("out.csv"),
        dir.join("out.svg"),
        dir.join("out.json"),
    );
    let args: Vec<&OsStr> = vec![
        "simulate".as_ref(),
        path.as_os_str(),
        "--csv".as_ref(),
        csv.as_os_str(),
        "--svg".as_ref(),
        svg.as_os_str(),
        "--json".as_ref(),
        json.as_os_str(),
    ];
    let key_text = format!("`{key}`");
    let mut all = vec![key_text.as_str()];
    all.extend_from_slice(expected);
    let line = assert_bad_input_run(&args, &all);
    let file = path.display().to_string();
    match at {
        At::Line(n) => {
            let loc = format!("error: {file}:{n}:");
            assert!(line.starts_with(&loc), "expected {loc:?} in: {line}");
        }
    }
    assert!(
        !csv.exists() && !svg.exists() && !json.exists(),
        "no output file"
    );
    dir.assert_entries(&["bad.toml"]);
    line
}

#[test]
fn bad_unknown_top_level_key() {
    assert_bad_scenario(
        "steps = 10\ncolour = 1\n",
        "colour",
        At::Line(2),
        &["unknown"],
    );
}

#[test]
fn bad_unknown_key_in_ir_sensor() {
    assert_bad_scenario(
        "steps = 10\n\n[[robot.ir_sensors]]\nangle = 0.5\n[[robot.ir_sensors]]\nangle = -0.5\ncolour = 1\n",
        "robot.ir_sensors[1].colour",
        At::Line(7),
        &["unknown", "rays"],
    );
}

#[test]
fn bad_wrong_type() {
    assert_bad_scenario("steps = 10\ndt = \"fast\"\n", "dt", At::Line(2), &["fast"]);
}

#[test]
fn bad_polygon_of_two_points() {
    assert_bad_scenario(
        "steps = 10\n[arena]\npolygons = [[[0,0],[1,1]]]\n",
        "arena.polygons[0]",
        At::Line(3),
        &["at least 3"],
    );
}

#[test]
fn bad_dt_nan() {
    assert_bad_scenario("steps = 10\ndt = nan\n", "dt", At::Line(2), &["NaN"]);
}

#[test]
fn bad_dt_negative() {
    assert_bad_scenario("steps = 10\ndt = -0.01\n", "dt", At::Line(2), &["-0.01"]);
}

#[test]
fn bad_dt_zero() {
    assert_bad_scenario("steps = 10\ndt = 0\n", "dt", At::Line(2), &["> 0"]);
}

#[test]
fn bad_negative_radius() {
    assert_bad_scenario(
        "steps = 10\n\n[robot.body]\nmass = 3.0\nradius = -0.2\n",
        "robot.body.radius",
        At::Line(5),
        &["-0.2"],
    );
}

#[test]
fn bad_ir_sensor_with_zero_rays() {
    assert_bad_scenario(
        "steps = 10\n[[robot.ir_sensors]]\nangle = 0.5\n[[robot.ir_sensors]]\nangle = -0.5\nrays = 0\n",
        "robot.ir_sensors[1].rays",
        At::Line(6),
        &["1 to 1000"],
    );
}

#[test]
fn bad_linear_weights_shape() {
    assert_bad_scenario(
        "steps = 10\n[[robot.ir_sensors]]\nangle = 0.5\n[[robot.ir_sensors]]\nangle = -0.5\n\n\
         [brain]\nkind = \"linear\"\nbias = [0.1, 0.1]\nweights = [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]]\n",
        "brain.weights",
        At::Line(10),
        &["ir1, ir2"],
    );
}

#[test]
fn bad_start_overlapping_a_wall() {
    assert_bad_scenario(
        "steps = 10\n[robot]\nx = 1.7\n",
        "robot.x",
        At::Line(3),
        &["1.7"],
    );
}

#[test]
fn bad_start_inside_an_obstacle() {
    assert_bad_scenario(
        "steps = 10\n[robot]\ny = 0.8\nx = -0.8\n",
        "robot.x",
        At::Line(4),
        &["(-0.8, 0.8)"],
    );
}

#[test]
fn bad_start_deep_inside_a_polygon() {
    // Far from every edge, but inside the (only) polygon.
    assert_bad_scenario(
        "steps = 10\n[arena]\npolygons = [[[-1,-1],[1,-1],[1,1],[-1,1]]]\n[robot]\nx = 0.0\n",
        "robot.x",
        At::Line(5),
        &["inside arena polygon 0"],
    );
}

#[test]
fn bad_start_outside_a_preset_arena_names_the_arena_line() {
    // The default start (-0.2, 0) is in a wall of the e-puck arena; `robot.x` is not written,
    // so the error points at the arena that makes the start bad.
    assert_bad_scenario(
        "steps = 10\n[arena]\npreset = \"epuck\"\n",
        "arena",
        At::Line(2),
        &["overlapping", "robot.x"],
    );
}

#[test]
fn bad_unknown_physics() {
    assert_bad_scenario(
        "steps = 10\nphysics = \"newtonian\"\n",
        "physics",
        At::Line(2),
        &["newtonian", "textbook", "arsim-1.1.9"],
    );
}

#[test]
fn bad_linear_bias_length_names_the_bias_key() {
    assert_bad_scenario(
        "steps = 10\n[brain]\nkind = \"linear\"\nbias = [0.1]\n",
        "brain.bias",
        At::Line(4),
        &["length"],
    );
}

#[test]
fn bad_missing_scenario_file() {
    let dir = TempDir::new("missing");
    let path = dir.join("missing.toml");
    let csv = dir.join("out.csv");
    let line = assert_bad_input_run(
        &[
            "simulate".as_ref(),
            path.as_os_str(),
            "--csv".as_ref(),
            csv.as_os_str(),
        ],
        &[&path.display().to_string(), "cannot read"],
    );
    assert!(
        line.starts_with(&format!("error: {}: ", path.display())),
        "{line}"
    );
    dir.assert_entries(&[]);
}

#[test]
fn bad_output_folder_does_not_exist() {
    let dir = TempDir::new("nodir");
    let missing = dir.join("no-such-folder");
    let csv = missing.join("out.csv");
    let (svg, json) = (dir.join("out.svg"), dir.join("out.json"));
    assert_bad_input_run(
        &[
            "simulate".as_ref(),
            DEFAULT_SCENARIO.as_ref(),
            "--svg".as_ref(),
            svg.as_os_str(),
            "--json".as_ref(),
            json.as_os_str(),
            "--csv".as_ref(),
            csv.as_os_str(),
        ],
        &[
            &csv.display().to_string(),
            &missing.display().to_string(),
            "does not exist",
        ],
    );
    assert!(!missing.exists());
    dir.assert_entries(&[]);
}

fn eight_ir_sensors_read_every_step() -> String {
    let mut s = String::from("steps = 50\ndt = 0.01\n");
    for i in 0..8 {
        s.push_str(&format!(
            "\n[[robot.ir_sensors]]\nangle = {}\ntiming = {{ read_time = 0.0025 }}\n",
            -2.8 + 0.8 * f64::from(i)
        ));
    }
    s
}

#[test]
fn unrealistic_timing_is_refused_unless_accepted() {
    let sensors = eight_ir_sensors_read_every_step();
    // No [timing] table: the error points at the first read time of the busiest step.
    assert_bad_scenario(
        &sensors,
        "robot.ir_sensors[0].timing.read_time",
        At::Line(6),
        &["accept_unrealistic", "ir1 read", "ir8 read", "unrealistic"],
    );
    // With a [timing] table, its line is named.
    let timing_line = sensors.lines().count() + 2;
    assert_bad_scenario(
        &format!("{sensors}\n[timing]\nbrain = 0.0\n"),
        "timing",
        At::Line(timing_line),
        &["accept_unrealistic", "ir1 read"],
    );
    // Accepted: it runs.
    let dir = TempDir::new("timing-ok");
    let ok = dir.write(
        "accepted.toml",
        &format!("{sensors}\n[timing]\naccept_unrealistic = true\n"),
    );
    let out = ares_ok(["simulate".as_ref(), ok.as_os_str()]);
    assert!(out.contains("of 50"), "{out}");
}

#[test]
fn failed_run_does_not_clobber_an_existing_output() {
    let dir = TempDir::new("clobber");
    let bad = dir.write("bad.toml", "steps = 10\ncolour = 1\n");
    let csv = dir.write("keep.csv", "known content\n");
    let svg = dir.write("keep.svg", "<svg>old</svg>\n");
    assert_bad_input_run(
        &[
            "simulate".as_ref(),
            bad.as_os_str(),
            "--csv".as_ref(),
            csv.as_os_str(),
            "--svg".as_ref(),
            svg.as_os_str(),
        ],
        &["colour"],
    );
    assert_eq!(read(&csv), "known content\n");
    assert_eq!(read(&svg), "<svg>old</svg>\n");
    dir.assert_entries(&["bad.toml", "keep.csv", "keep.svg"]);

    // A successful run replaces it whole.
    ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--csv".as_ref(),
        csv.as_os_str(),
    ]);
    assert!(read(&csv).starts_with("step,time,"));
    dir.assert_entries(&["bad.toml", "keep.csv", "keep.svg"]);
}

// ---------------------------------------------------------------------------------------------
// ares bench
// ---------------------------------------------------------------------------------------------

#[test]
fn bench_unknown_workload_is_bad_input() {
    let out = ares(["bench", "--workload", "nope"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "stderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    assert!(lines[0].contains("nope"), "{err}");
    assert_eq!(stdout(&out), "");
}

#[test]
fn bench_small_run_reports_every_workload() {
    let out = ares_ok([
        "bench",
        "--evaluations",
        "2",
        "--repeats",
        "1",
        "--steps",
        "50",
    ]);
    for workload in ["arsim-default ", "epuck ", "epuck-noise "] {
        let line = out
            .lines()
            .find(|l| l.starts_with(workload))
            .unwrap_or_else(|| panic!("no line for {workload}:\n{out}"));
        assert!(line.contains("robot-steps/s"), "{line}");
        assert!(line.contains("cells of 5 cm visited"), "{line}");
        assert!(line.contains("of 2 evaluations"), "{line}");
    }
}

/// The lone-robot workloads report the same work for any number of worlds stepped together:
/// only the rates may differ.
#[test]
fn bench_reports_the_same_work_for_any_lanes() {
    let work = |lanes: &str| {
        let out = ares_ok([
            "bench",
            "--workload",
            "epuck-noise",
            "--evaluations",
            "5",
            "--repeats",
            "1",
            "--steps",
            "300",
            "--lanes",
            lanes,
        ]);
        let line = out.lines().nth(1).unwrap_or_default().to_string();
        line.split_once("; ")
            .map(|(_, w)| w.to_string())
            .unwrap_or(line)
    };
    let alone = work("1");
    assert!(alone.contains("steps and"), "{alone}");
    assert_eq!(work("3"), alone);
    assert_eq!(work("8"), alone);
    assert_eq!(stdout(&ares(["bench", "--lanes", "0"])), "");
}

// ---------------------------------------------------------------------------------------------
// Shipped scenarios
// ---------------------------------------------------------------------------------------------

#[test]
fn every_shipped_scenario_runs() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&folder)
        .expect("list experiments/scenarios/")
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.extension() == Some(OsStr::new("toml")))
        .collect();
    files.sort();
    assert!(
        files.iter().any(|p| p.ends_with("arsim-default.toml")),
        "{files:?}"
    );
    for file in &files {
        let name = file.file_name().unwrap().to_string_lossy();
        let relative = format!("experiments/scenarios/{name}");
        let out = ares_ok(["simulate", relative.as_str()]);
        assert!(out.contains(&format!("scenario  {relative}")), "{out}");
        assert!(out.contains(" of "), "{out}");
    }
}
