//! End-to-end tests of teams: a tiny aggregation experiment (four robots per trial, each
//! running its own copy of the network) evolves to the same champion and fitness history on 1
//! and 2 threads and after a resume, and `ares validate` replays its champion as a team.

use super::evolve::{
    champion_bytes, checkpoint_population, curve, evolve_new, evolve_resume, experiment, json,
    line_of,
};
use super::validate::{matched, validate};
use super::{TempDir, assert_bad_input_run};
use std::ffi::OsStr;
use std::path::Path;

/// The tiny experiment of `ares evolve`'s tests as a team of four aggregating robots.
fn team_experiment(output: &Path) -> String {
    experiment(
        output,
        &[
            ("simulation", "stop_on_collision", "false"),
            ("task", "kind", "\"aggregation\""),
            ("task", "collision", "\"forfeit-rest\""),
            ("task", "selection_trials", "3"),
            ("task", "measure_trials", "4"),
            ("team", "size", "4"),
            ("team", "spacing", "0.1"),
        ],
    )
}

#[test]
fn a_team_evolves_alike_on_one_and_two_threads_and_after_a_resume() {
    let dir = TempDir::new("team-evolve");
    let file = dir.write("team.toml", &team_experiment(&dir.join("results")));
    let (one, two, resumed) = (dir.join("one"), dir.join("two"), dir.join("resumed"));
    evolve_new(&file, &one, &["--threads", "1"]);
    evolve_new(&file, &two, &["--threads", "2"]);
    evolve_new(&file, &resumed, &["--threads", "2", "--generations", "2"]);
    evolve_resume(&resumed, &["--generations", "4", "--threads", "1"]);

    let history = curve(&one);
    assert_eq!(history.as_array().map(Vec::len), Some(4));
    let best: Vec<f64> = history
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["best"].as_f64().expect("a best fitness per generation"))
        .collect();
    assert!(
        best.iter().all(|b| (0.0..=1.0).contains(b)) && best.iter().any(|&b| b > 0.0),
        "{best:?}"
    );
    for other in [&two, &resumed] {
        assert_eq!(history, curve(other), "{}", other.display());
        assert!(
            champion_bytes(&one) == champion_bytes(other),
            "champion.json is byte-identical: {}",
            other.display()
        );
        assert_eq!(checkpoint_population(&one), checkpoint_population(other));
    }
    let champion = json(&one.join("champion.json"));
    assert_eq!(champion["experiment"]["team"]["size"], 4);
    assert_eq!(champion["experiment"]["task"]["kind"], "aggregation");
    // Robot-steps count every robot: 4 robots x 100 steps per trial.
    let run = json(&one.join("run.json"));
    let steps = run["robot_steps"].as_u64().expect("robot_steps");
    assert_eq!(steps % 400, 0, "{steps}");
}

#[test]
fn validate_replays_a_team_champion_alike_on_one_and_two_threads() {
    let dir = TempDir::new("team-validate");
    let file = dir.write("team.toml", &team_experiment(&dir.join("results")));
    let run = dir.join("run");
    evolve_new(&file, &run, &["--generations", "2"]);
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    let (_, v) = validate(&run, &a, 6, &["--threads", "1"]);
    validate(&run, &b, 6, &["--threads", "2"]);
    assert!(
        std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
        "the validation JSON is byte-identical on 1 and 2 threads"
    );
    assert_eq!(v["task"], "aggregation");
    let s = &matched(&v)["summary"];
    let num = |k: &str| s[k].as_f64().unwrap_or_else(|| panic!("{k}: {s}"));
    assert!((0.0..=1.0).contains(&num("mean")), "{s}");
    // Success is the fraction of the team in its largest cluster: at least one robot of four.
    assert!((0.25..=1.0).contains(&num("success")), "{s}");
}

/// Evolving a team experiment whose `[team]` or swarm task is bad exits with code 2 and one
/// error naming the file, the line and the key, and makes no run folder.
#[test]
fn evolve_refuses_bad_teams_at_their_file_line_and_key() {
    let cases: [(&str, &str, &str, &str, &str); 4] = [
        ("team", "size", "0", "size = 0", "team.size"),
        ("team", "spacing", "-0.5", "spacing = -0.5", "team.spacing"),
        // Fifty bodies of radius 0.2 (0.25 with half the spacing) in ARSim's 4 m arena.
        ("team", "size", "50", "size = 50", "team.size"),
        (
            "task",
            "cluster_gap",
            "1e9",
            "cluster_gap = 1e9",
            "task.cluster_gap",
        ),
    ];
    for (section, key, value, written, named) in cases {
        let dir = TempDir::new("team-bad");
        // The team experiment's edits, the bad one last (it replaces a key already edited).
        let edited = experiment(
            &dir.join("results"),
            &[
                ("simulation", "stop_on_collision", "false"),
                ("task", "kind", "\"aggregation\""),
                ("task", "collision", "\"forfeit-rest\""),
                ("team", "size", "4"),
                ("team", "spacing", "0.1"),
                (section, key, value),
            ],
        );
        let file = dir.write("bad.toml", &edited);
        let out = dir.join("run");
        let args: Vec<&OsStr> = vec![
            "evolve".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref(),
        ];
        let key_text = format!("key `{named}`");
        let line = assert_bad_input_run(&args, &[&key_text]);
        let at = format!("error: {}:{}:", file.display(), line_of(&edited, written));
        assert!(line.starts_with(&at), "expected {at:?} in: {line}");
        dir.assert_entries(&["bad.toml"]);
    }
}
