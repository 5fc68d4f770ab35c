//! End-to-end tests of quality-diversity and novelty-search runs: the archive in the run
//! folder, the same bits for any thread count and after a resume, every elite replaying to its
//! recorded fitness, CVT centroids stored once, and bad descriptor settings refused.

use super::evolve::{evolve_new, evolve_resume, fitness_log, json, line_of};
use super::{TempDir, ares, stderr, stdout};
use serde_json::Value;
use std::path::Path;

/// A small experiment in ARSim's arena with the final position as the behaviour, optimised by
/// `optimizer` (the lines of an `[optimizer]` table).
fn qd_experiment(output: &Path, optimizer: &str) -> String {
    format!(
        "name = \"qd\"\nseed = 3\noutput = '{}'\n[simulation]\nsteps = 60\n[brain]\nhidden = [2]\n\
         [task]\ntrials = 2\nselection_trials = 2\nmeasure_trials = 0\ndescriptor = \"final-position\"\n\
         [optimizer]\n{optimizer}\n",
        output.display()
    )
}

const MAP_ELITES: &str =
    "kind = \"map-elites\"\ncells = 5\ninitial = 12\nbatch = 8\ngenerations = 4";

/// The archive with its timing-free figures, and the fitness log without its seconds.
fn result(dir: &Path) -> (Value, Value) {
    let mut log = fitness_log(dir);
    for entry in log.as_array_mut().unwrap() {
        entry.as_object_mut().unwrap().remove("seconds");
    }
    (json(&dir.join("archive.json")), log)
}

#[test]
fn map_elites_writes_its_archive_the_same_for_any_thread_count_and_after_a_resume() {
    let dir = TempDir::new("qd-map-elites");
    let file = dir.write("qd.toml", &qd_experiment(&dir.join("results"), MAP_ELITES));
    let (one, two, resumed) = (dir.join("one"), dir.join("two"), dir.join("resumed"));
    evolve_new(&file, &one, &["-j", "1"]);
    evolve_new(&file, &two, &["-j", "2"]);
    evolve_new(&file, &resumed, &["--generations", "2"]);
    evolve_resume(&resumed, &["--generations", "4"]);
    let (archive, log) = result(&one);
    assert_eq!(
        (archive.clone(), log.clone()),
        result(&two),
        "threads 1 and 2"
    );
    assert_eq!(
        (archive.clone(), log.clone()),
        result(&resumed),
        "stopped and resumed"
    );

    assert_eq!(archive["format"], "ares-archive/1");
    assert_eq!(
        archive["descriptor"]["names"],
        serde_json::json!(["x", "y"])
    );
    assert_eq!(archive["cells"], 25);
    let elites = archive["elites"].as_array().unwrap();
    assert!(elites.len() > 3, "{} elites", elites.len());
    let coverage = archive["coverage"].as_f64().unwrap();
    assert_eq!(coverage, elites.len() as f64 / 25.0);
    let qd: f64 = elites.iter().map(|e| e["fitness"].as_f64().unwrap()).sum();
    assert!((archive["qd_score"].as_f64().unwrap() - qd).abs() < 1e-12);
    // Each elite's cell holds its descriptor, and its trials combine to its fitness.
    for e in elites {
        let d: Vec<f64> = e["descriptor"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let cell = |v: f64| ((v * 5.0).floor() as u64).min(4);
        assert_eq!(
            e["cell"].as_u64().unwrap(),
            cell(d[0]) * 5 + cell(d[1]),
            "{e}"
        );
        let trials = e["trials"].as_array().unwrap();
        let mean = trials
            .iter()
            .map(|t| t["fitness"].as_f64().unwrap())
            .sum::<f64>()
            / 2.0;
        assert_eq!(
            mean.to_bits(),
            e["fitness"].as_f64().unwrap().to_bits(),
            "{e}"
        );
    }
    // The fitness log carries the archive's figures per generation, growing to the archive's.
    let last = &log.as_array().unwrap()[3];
    assert_eq!(last["archive_size"].as_u64(), Some(elites.len() as u64));
    assert_eq!(last["coverage"].as_f64(), Some(coverage));
    // The heat map draws one cell per elite.
    let svg = std::fs::read_to_string(one.join("archive.svg")).unwrap();
    assert_eq!(svg.matches("<rect x=").count() - 1, elites.len(), "{svg}");
}

#[test]
fn every_elite_replays_to_its_recorded_fitness() {
    let dir = TempDir::new("qd-replay");
    let file = dir.write("qd.toml", &qd_experiment(&dir.join("results"), MAP_ELITES));
    let run = dir.join("run");
    evolve_new(&file, &run, &[]);
    let archive = json(&run.join("archive.json"));
    let elites = archive["elites"].as_array().unwrap();
    for (i, e) in elites.iter().enumerate() {
        for trial in 0..2 {
            let out = ares([
                "replay".as_ref(),
                run.as_os_str(),
                "--elite".as_ref(),
                i.to_string().as_ref(),
                "--trial".as_ref(),
                trial.to_string().as_ref(),
            ]);
            let text = stdout(&out);
            assert!(out.status.success(), "{}", stderr(&out));
            assert!(
                text.contains("(identical)"),
                "elite {i} trial {trial}: {text}"
            );
            let f = e["trials"][trial]["fitness"].as_f64().unwrap();
            assert!(text.contains(&format!("fitness {f}")), "{text}");
        }
    }
    let out = ares([
        "replay".as_ref(),
        run.as_os_str(),
        "--elite".as_ref(),
        elites.len().to_string().as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--elite"), "{}", stderr(&out));
}

#[test]
fn cvt_centroids_are_stored_once_and_novelty_search_keeps_an_archive() {
    let dir = TempDir::new("qd-cvt");
    let cvt = "kind = \"cvt-map-elites\"\ncentroids = 12\nsamples = 500\ninitial = 12\nbatch = 8\ngenerations = 3";
    let file = dir.write("cvt.toml", &qd_experiment(&dir.join("results"), cvt));
    let (a, b) = (dir.join("a"), dir.join("b"));
    evolve_new(&file, &a, &[]);
    evolve_new(&file, &b, &["--generations", "1"]);
    let centroids = json(&b.join("centroids.json"));
    assert_eq!(centroids["centroids"].as_array().unwrap().len(), 12);
    evolve_resume(&b, &["--generations", "3"]);
    assert_eq!(result(&a), result(&b));
    assert_eq!(
        json(&a.join("archive.json"))["centroids"],
        centroids["centroids"]
    );
    // A centroids file edited by hand is refused, not silently recomputed.
    std::fs::write(
        b.join("centroids.json"),
        "{\"format\": \"ares-centroids/1\", \"centroids\": [[0.5, 0.5]]}",
    )
    .unwrap();
    let out = ares([
        "evolve".as_ref(),
        "--resume".as_ref(),
        b.as_os_str(),
        "--generations".as_ref(),
        "4".as_ref(),
        "-q".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("centroids.json"), "{}", stderr(&out));

    let ns = "kind = \"novelty-search\"\npopulation = 10\ngenerations = 3\nk = 3";
    let file = dir.write("ns.toml", &qd_experiment(&dir.join("results"), ns));
    let run = dir.join("ns");
    evolve_new(&file, &run, &[]);
    let archive = json(&run.join("archive.json"));
    assert_eq!(archive["kind"], "novelty-search");
    assert!(!archive["elites"].as_array().unwrap().is_empty());
    assert!(
        archive.get("coverage").is_none(),
        "a novelty archive has no cells"
    );
}

#[test]
fn quality_diversity_without_a_descriptor_or_with_bad_cells_is_refused_at_its_line() {
    let dir = TempDir::new("qd-bad");
    let text = qd_experiment(&dir.join("results"), MAP_ELITES)
        .replace("descriptor = \"final-position\"\n", "");
    let file = dir.write("none.toml", &text);
    let out = ares(["evolve".as_ref(), file.as_os_str(), "-q".as_ref()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("task.descriptor"), "{}", stderr(&out));
    let text = qd_experiment(
        &dir.join("results"),
        &MAP_ELITES.replace("cells = 5", "cells = 0"),
    );
    let file = dir.write("cells.toml", &text);
    let out = ares(["evolve".as_ref(), file.as_os_str(), "-q".as_ref()]);
    assert_eq!(out.status.code(), Some(2));
    let line = line_of(&text, "cells = 0");
    assert!(
        stderr(&out).contains(&format!("cells.toml:{line}"))
            && stderr(&out).contains("optimizer.cells"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("results").exists(), "nothing written");
}

#[test]
fn validate_re_measures_every_elite_beside_the_recorded_figures() {
    let dir = TempDir::new("qd-validate");
    let file = dir.write("qd.toml", &qd_experiment(&dir.join("results"), MAP_ELITES));
    let run = dir.join("run");
    evolve_new(&file, &run, &[]);
    let out = ares([
        "validate".as_ref(),
        run.as_os_str(),
        "--trials".as_ref(),
        "3".as_ref(),
        "-q".as_ref(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let archive = json(&run.join("archive.json"));
    let v = json(&run.join("archive-validation.json"));
    let n = archive["elites"].as_array().unwrap().len();
    assert_eq!(v["elites"].as_u64(), Some(n as u64));
    assert_eq!(v["trials"], 3);
    assert_eq!(v["recorded_coverage"], archive["coverage"]);
    assert_eq!(v["recorded_qd_score"], archive["qd_score"]);
    let fitness = v["fitness"].as_array().unwrap();
    assert_eq!(fitness.len(), n);
    assert!(
        fitness
            .iter()
            .all(|f| (0.0..=1.0).contains(&f.as_f64().unwrap()))
    );
    // The re-measured archive keeps the fittest elite of each fresh cell.
    let coverage = v["coverage"].as_f64().unwrap();
    assert!(coverage > 0.0 && coverage <= n as f64 / 25.0, "{coverage}");
    let best: f64 = fitness
        .iter()
        .map(|f| f.as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(v["qd_score"].as_f64().unwrap() >= best);
    assert!(
        stdout(&out).contains(&format!(
            "archive: {n} elites re-measured on 3 fresh trials"
        )),
        "{}",
        stdout(&out)
    );
}

#[test]
fn compare_reports_how_the_groups_searched() {
    let dir = TempDir::new("qd-compare");
    let me = dir.write("me.toml", &qd_experiment(&dir.join("results"), MAP_ELITES));
    let ga = dir.write(
        "ga.toml",
        &qd_experiment(
            &dir.join("results"),
            "kind = \"ga\"\npopulation = 8\ngenerations = 4",
        ),
    );
    let (a, b) = (dir.join("me"), dir.join("ga"));
    evolve_new(&me, &a, &["--replicates", "2"]);
    evolve_new(&ga, &b, &["--replicates", "2"]);
    let run = |solved_at: &str| {
        let out = dir.join(&format!("compare-{solved_at}"));
        let group_a = format!("map-elites={}", a.display());
        let group_b = format!("ga={}", b.display());
        let args = [
            "compare",
            "--group",
            &group_a,
            "--group",
            &group_b,
            "--trials",
            "2",
            "--solved-at",
            solved_at,
            "-o",
            out.to_str().unwrap(),
            "-q",
        ];
        let o = ares(args);
        assert!(o.status.success(), "{}", stderr(&o));
        (
            json(&out.join("compare.json"))["search"].clone(),
            stdout(&o),
        )
    };
    // Every run's best reaches 0 in its first generation: all solved, after that generation.
    let (search, printed) = run("0");
    assert_eq!(search["solved_at"], 0.0);
    let groups = search["groups"].as_array().unwrap();
    assert_eq!(groups[0]["solved"], 2);
    assert_eq!(groups[1]["solved"], 2);
    let first = json(&a.join("seed-3").join("fitness.json"))[0]["evaluations"].clone();
    assert_eq!(groups[0]["runs"][0]["solved_after"], first);
    assert_eq!(search["pairs"][0]["solved_p"], 1.0);
    // MAP-Elites reports its archive's figures, the GA none.
    assert!(groups[0]["qd_score"].is_object() && groups[0]["coverage"].is_object());
    assert!(groups[1].get("qd_score").is_none());
    assert!(
        printed.contains("map-elites") && printed.contains("2/2"),
        "{printed}"
    );
    // A threshold nobody reaches: none solved, every run counted at its budget.
    let (search, _) = run("2");
    assert_eq!(search["groups"][0]["solved"], 0);
    let budget = search["groups"][0]["runs"][0]["evaluations"]
        .as_f64()
        .unwrap();
    assert_eq!(
        search["groups"][0]["evaluations_to_solve"]["median"].as_f64(),
        Some(budget)
    );
}
