//! `ares simulate` on teams (issue 13): a `[team]` scenario traces every robot in the CSV, JSON
//! and SVG; two robots driven at each other collide at the step the lone robot's motion
//! predicts; a team of one writes exactly what the robot alone writes; and every bad team is
//! refused with one located error.

use super::{Csv, TempDir, ares, ares_ok, read, stderr};
use ares_sim::{Arena, Scenario, World};
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Output;

const TEAM: &str = "experiments/scenarios/teams/team-epuck.toml";

#[test]
fn a_team_scenario_traces_every_robot_step_major_in_every_output() {
    let dir = TempDir::new("team");
    let (csv, json, svg) = (dir.join("t.csv"), dir.join("t.json"), dir.join("t.svg"));
    let printed = ares_ok([
        "simulate".as_ref(),
        TEAM.as_ref(),
        "--csv".as_ref(),
        csv.as_os_str(),
        "--json".as_ref(),
        json.as_os_str(),
        "--svg".as_ref(),
        svg.as_os_str(),
    ]);
    assert_eq!(printed, "");
    dir.assert_entries(&["t.csv", "t.json", "t.svg"]);
    let scenario = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(TEAM)).unwrap();
    let (n, steps) = (scenario.team_size(), scenario.config.steps as usize);
    assert_eq!(n, 8);

    let table = Csv::parse(&read(&csv));
    assert_eq!(table.header[..3], ["robot", "step", "time"]);
    assert_eq!(
        table.rows.len(),
        n * (steps + 1),
        "every robot's row 0 and steps"
    );
    let (robot, step) = (table.col("robot"), table.col("step"));
    for (i, row) in table.rows.iter().enumerate() {
        assert_eq!(row[robot], (i % n).to_string(), "row {i}: step-major");
        assert_eq!(row[step], (i / n).to_string(), "row {i}");
    }
    for (i, start) in scenario.starts().iter().enumerate() {
        assert_eq!((table.num(i, "x"), table.num(i, "y")), (start.x, start.y));
    }

    let doc: serde_json::Value = serde_json::from_str(&read(&json)).unwrap();
    let summary = &doc["summary"];
    assert_eq!(summary["robots"].as_array().map(Vec::len), Some(n));
    assert_eq!(summary["record"]["columns"][0], "robot");
    let values = summary["record"]["values"].as_array().unwrap().len();
    assert_eq!(values, n * (steps + 1) * table.header.len());
    let total: f64 = (0..n)
        .map(|i| summary["robots"][i]["distance"].as_f64().unwrap())
        .sum();
    assert!(total > 0.5 * n as f64, "the robots move: {total} m");
    assert!((summary["distance"].as_f64().unwrap() - total).abs() < 1e-9);

    let drawing = read(&svg);
    assert_eq!(drawing.matches(r#"<polyline id="path-"#).count(), n);
    let colours: BTreeSet<&str> = (0..n)
        .map(|i| {
            let at = drawing
                .find(&format!(r#"id="robot-{i}" stroke=""#))
                .unwrap()
                + 23;
            &drawing[at..at + 7]
        })
        .collect();
    assert_eq!(colours.len(), n, "a colour per robot: {colours:?}");
    for i in 0..n {
        assert!(
            drawing.contains(&format!(">{i}</text>")),
            "robot {i} labelled"
        );
    }
}

/// Two default robots 1 m apart (centres) on the x axis, both driving ahead at `signal`.
fn facing(signal: f64) -> String {
    format!(
        "steps = 2000\n[brain]\nkind = \"constant\"\nsignals = [{signal}, {signal}]\n\
         [team]\nposes = [[-0.5, 0.0, 0.0], [0.5, 0.0, 3.141592653589793]]\n"
    )
}

#[test]
fn two_robots_facing_each_other_collide_at_the_analytic_step() {
    let text = facing(0.6);
    let dir = TempDir::new("facing");
    let file = dir.write("facing.toml", &text);
    let scenario = Scenario::from_toml(&text, &file).unwrap();
    // The lone robot with the same motors in an arena without walls: each robot covers the
    // same distance d(k) towards the other, so the bodies (radius r) overlap at the first
    // step k with 1 m - 2 d(k) < 2 r.
    let radius = scenario.world.robot.body.radius;
    let mut open = scenario.world.clone();
    open.arena = Arena::new(Vec::new(), Vec::new());
    let mut lone = World::new(&open, &scenario.rng_key());
    let mut brain = scenario.brain();
    let start = lone.state().pose.x;
    let mut expected = None;
    for k in 1..=2000u64 {
        lone.step(brain.as_mut());
        let d = lone.state().pose.x - start;
        if 1.0 - 2.0 * d < 2.0 * radius {
            expected = Some(k);
            break;
        }
    }
    let expected = expected.expect("the robots meet within 2000 steps") as usize;
    assert!(expected > 10, "the gap closes over many steps: {expected}");

    let csv = dir.join("facing.csv");
    let printed = ares_ok([
        "simulate".as_ref(),
        file.as_os_str(),
        "--csv".as_ref(),
        csv.as_os_str(),
    ]);
    assert_eq!(printed, "");
    let table = Csv::parse(&read(&csv));
    // stop_on_collision: both halt in that step and the run ends there.
    assert_eq!(table.rows.len(), 2 * (expected + 1));
    let collided = table.col("collided");
    for (i, row) in table.rows.iter().enumerate() {
        let want = if i / 2 == expected { "1" } else { "0" };
        assert_eq!(row[collided], want, "row {i} (step {})", i / 2);
    }
    let summary = ares_ok(["simulate".as_ref(), file.as_os_str()]);
    assert!(
        summary.contains(&format!(
            "ended at step {expected} when every robot had collided"
        )),
        "{summary}"
    );
    assert!(summary.contains(", 1 robot-robot contacts"), "{summary}");
}

#[test]
fn a_halted_robots_rows_go_on_at_the_teams_step_until_every_robot_has_halted() {
    // Robots 0 and 1 meet and halt (stop_on_collision); robot 2 drives on along y = 1.2 until
    // it meets the east wall, which ends the run.
    let text = facing(0.6).replace(
        "3.141592653589793]]",
        "3.141592653589793], [-1.2, 1.2, 0.0]]",
    );
    let dir = TempDir::new("halted");
    let file = dir.write("halted.toml", &text);
    let csv = dir.join("halted.csv");
    ares_ok([
        "simulate".as_ref(),
        file.as_os_str(),
        "--csv".as_ref(),
        csv.as_os_str(),
    ]);
    let table = Csv::parse(&read(&csv));
    let (robot, step, collided) = (table.col("robot"), table.col("step"), table.col("collided"));
    let steps = table.rows.len() / 3 - 1;
    assert_eq!(table.rows.len(), 3 * (steps + 1));
    let halt = (0..table.rows.len())
        .find(|&i| table.rows[i][collided] == "1")
        .expect("robots 0 and 1 collide")
        / 3;
    assert!(steps > halt + 100, "robot 2 drives on: {halt} then {steps}");
    for (i, row) in table.rows.iter().enumerate() {
        let k = i / 3;
        assert_eq!(row[robot], (i % 3).to_string());
        assert_eq!(row[step], k.to_string(), "row {i}");
        assert_eq!(table.num(i, "time"), k as f64 * 0.01, "row {i}");
        let want = match i % 3 {
            0 | 1 => k >= halt,
            _ => k == steps,
        };
        assert_eq!(row[collided] == "1", want, "row {i}");
        if i % 3 < 2 && k > halt {
            // Halted: its pose stays where it stopped.
            assert_eq!(
                table.rows[i][table.col("x")],
                table.rows[i - 3][table.col("x")]
            );
        }
    }
}

#[test]
fn a_team_of_one_writes_the_lone_robots_csv_and_svg_byte_for_byte() {
    let lone = "steps = 1500\nseed = 9\nstop_on_collision = false\n[robot]\nx = 0.4\ny = -0.3\nheading = 2.5\n\
                [brain]\nkind = \"random-walk\"\n";
    let team = lone.replace(
        "[robot]\nx = 0.4\ny = -0.3\nheading = 2.5\n",
        "[team]\nposes = [[0.4, -0.3, 2.5]]\n",
    );
    assert_ne!(lone, team);
    let dir = TempDir::new("one");
    let mut outputs = Vec::new();
    for (name, text) in [("lone", lone), ("team", &team)] {
        let file = dir.write(&format!("{name}.toml"), text);
        let (csv, svg) = (
            dir.join(&format!("{name}.csv")),
            dir.join(&format!("{name}.svg")),
        );
        ares_ok([
            "simulate".as_ref(),
            file.as_os_str(),
            "--csv".as_ref(),
            csv.as_os_str(),
            "--svg".as_ref(),
            svg.as_os_str(),
            "--ghost".as_ref(),
        ]);
        outputs.push((read(&csv), read(&svg)));
    }
    assert!(outputs[0].0.lines().count() > 1000, "a run of some length");
    assert!(
        outputs[0].0.contains(",1\n"),
        "the walk touches a wall at some step"
    );
    assert!(outputs[0].0 == outputs[1].0, "the CSVs differ");
    assert!(outputs[0].1 == outputs[1].1, "the SVGs differ");
}

/// Asserts `out` refuses `file` at the line holding `at`, naming `key`, with `words` in the
/// message, and wrote nothing.
fn refused_at(out: &Output, file: &Path, at: &str, key: &str, words: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "stderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    let text = read(file);
    let line = text
        .lines()
        .position(|l| l.contains(at))
        .unwrap_or_else(|| panic!("`{at}` not in {}", file.display()))
        + 1;
    let prefix = format!("error: {}:{line}:", file.display());
    assert!(err.starts_with(&prefix), "want {prefix}..., got:\n{err}");
    assert!(err.contains(&format!("key `{key}`")), "{err}");
    assert!(err.contains(words), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn every_bad_team_is_refused_at_its_line_and_key() {
    let dir = TempDir::new("bad-team");
    let head = "steps = 10\n[arena]\npreset = \"arsim-default\"\npolygons = [[[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]]\n[team]\nposes = [\n  [0.0, 0.0, 0.0],\n";
    let many = format!(
        "[team]\nposes = [{}]\n",
        vec!["[0.0, 0.0, 0.0]"; ares_sim::swarm::MAX_TEAM + 1].join(", ")
    );
    let cases: Vec<(&str, String, &str, &str, &str)> = vec![
        (
            "overlap",
            format!("{head}  [-0.5, 0.0, 0.0],\n  [0.3, 0.1, 1.0],\n]\n"),
            "[0.3, 0.1, 1.0]",
            "team.poses[2]",
            "robots 0 and 2 start with overlapping bodies",
        ),
        (
            "in-polygon",
            format!("{head}  [1.0, 1.0, 0.0],\n]\n"),
            "[1.0, 1.0, 0.0]",
            "team.poses[1]",
            "inside arena polygon 6",
        ),
        (
            "at-wall",
            format!("{head}  [1.7, -1.0, 0.0],\n]\n"),
            "[1.7, -1.0, 0.0]",
            "team.poses[1]",
            "overlapping an edge",
        ),
        (
            "nan",
            format!("{head}  [nan, -1.0, 0.0],\n]\n"),
            "[nan, -1.0, 0.0]",
            "team.poses[1][0]",
            "allowed are finite numbers from -1e6 to 1e6",
        ),
        (
            "far",
            format!("{head}  [-1.0, 1e7, 0.0],\n]\n"),
            "[-1.0, 1e7, 0.0]",
            "team.poses[1][1]",
            "allowed are finite numbers from -1e6 to 1e6",
        ),
        (
            "heading",
            format!("{head}  [-1.0, -1.0, inf],\n]\n"),
            "[-1.0, -1.0, inf]",
            "team.poses[1][2]",
            "give a finite heading",
        ),
        (
            "too-many",
            many,
            "poses = [",
            "team.poses",
            "from 1 to 10000 start poses",
        ),
        (
            "empty",
            "[team]\nposes = []\n".into(),
            "poses = []",
            "team.poses",
            "a team of 0 robots",
        ),
        (
            "both",
            "[robot]\nheading = 1.0\n[team]\nposes = [[0.0, 0.0, 0.0]]\n".into(),
            "heading = 1.0",
            "robot.heading",
            "beside a [team] table",
        ),
        (
            "four-numbers",
            format!("{head}  [-1.0, -1.0, 0.0, 2.0],\n]\n"),
            "[-1.0, -1.0, 0.0, 2.0]",
            "team.poses[1][3]",
            "give exactly 3",
        ),
    ];
    for (name, text, at, key, words) in cases {
        let file = dir.write(&format!("{name}.toml"), &text);
        let csv = dir.join(&format!("{name}.csv"));
        let out = ares([
            "simulate".as_ref(),
            file.as_os_str(),
            "--csv".as_ref(),
            csv.as_os_str(),
        ]);
        refused_at(&out, &file, at, key, words);
        assert!(!csv.exists(), "{name}: nothing written");
    }
}
