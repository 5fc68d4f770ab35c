//! End-to-end tests of the pictures: `ares plot`, and the pictures `ares evolve` and
//! `ares validate` write. Every SVG must parse as XML and hold the elements it promises.

use super::{TempDir, ares, ares_ok, stderr};
use std::path::{Path, PathBuf};

/// A tiny experiment (5 generations of 6, 2 trials of 100 steps) writing into `output`.
fn tiny(output: &Path, name: &str, ir_noise: f64) -> String {
    format!(
        "name = \"{name}\"\nseed = 3\noutput = '{}'\n[simulation]\nsteps = 100\n[noise]\nir = {ir_noise}\n\
         [brain]\nhidden = [2]\n[task]\ntrials = 2\nselection_trials = 2\n[optimizer]\nkind = \"ga\"\npopulation = 6\ngenerations = 5\n",
        output.display()
    )
}

/// Evolves a tiny run into `dir/name` and returns its folder.
fn run(dir: &TempDir, name: &str, ir_noise: f64) -> PathBuf {
    let file = dir.write(
        &format!("{name}.toml"),
        &tiny(&dir.join("runs"), name, ir_noise),
    );
    let out = dir.join(name);
    ares_ok([
        "evolve".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    out
}

/// Parses `path` as XML (an SVG document) and returns its text.
fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not valid XML: {e}", path.display()));
    assert_eq!(
        doc.root_element().tag_name().name(),
        "svg",
        "{}",
        path.display()
    );
    text
}

fn count(doc: &str, element: &str) -> usize {
    let parsed = roxmltree::Document::parse(doc).expect("xml");
    parsed
        .descendants()
        .filter(|n| n.tag_name().name() == element)
        .count()
}

fn texts(doc: &str) -> String {
    let parsed = roxmltree::Document::parse(doc).expect("xml");
    parsed
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join(" | ")
}

#[test]
fn evolve_writes_the_fitness_curve_and_trajectory() {
    let dir = TempDir::new("plot-evolve");
    let out = run(&dir, "pics", 0.02);
    let curve = svg(&out.join("fitness.svg"));
    let labels = texts(&curve);
    for expected in ["generation", "fitness", "pics best", "pics mean", "min-max"] {
        assert!(
            labels.contains(expected),
            "{expected} missing from {labels}"
        );
    }
    // The band is one polygon; best and mean are two polylines of one point per generation.
    assert!(count(&curve, "polygon") >= 1, "no min-max band");
    let parsed = roxmltree::Document::parse(&curve).unwrap();
    let lines: Vec<usize> = parsed
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .filter_map(|n| n.attribute("points"))
        .map(|p| p.split_whitespace().count())
        .filter(|&n| n == 5)
        .collect();
    assert!(
        lines.len() >= 2,
        "best and mean lines of 5 points: {lines:?}"
    );

    let trajectory = svg(&out.join("trajectory.svg"));
    // ARSim's arena: six polygons, and the path as a polyline of up to 101 points.
    assert!(count(&trajectory, "polygon") >= 6, "arena polygons");
    let parsed = roxmltree::Document::parse(&trajectory).unwrap();
    let longest = parsed
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .filter_map(|n| n.attribute("points"))
        .map(|p| p.split_whitespace().count())
        .max()
        .unwrap_or(0);
    assert!((2..=101).contains(&longest), "path of {longest} points");
    assert!(count(&trajectory, "circle") >= 2, "robot and start marker");
    assert!(texts(&trajectory).contains("x (m)"));
}

#[test]
fn validate_writes_its_plot_and_plot_redraws_it() {
    let dir = TempDir::new("plot-validate");
    let out = run(&dir, "val", 0.02);
    ares_ok([
        "validate".as_ref(),
        out.as_os_str(),
        "--trials".as_ref(),
        "5".as_ref(),
        "--quiet".as_ref(),
    ]);
    let plot = svg(&out.join("validation.svg"));
    let labels = texts(&plot);
    assert!(labels.contains("x1 (matched)"), "{labels}");
    for level in ["x0", "x0.5", "x2", "x4"] {
        assert!(labels.contains(level), "{level} missing from {labels}");
    }
    // One mean marker per level.
    assert!(count(&plot, "circle") >= 5, "markers");
    std::fs::remove_file(out.join("validation.svg")).unwrap();
    let said = ares_ok(["plot".as_ref(), out.as_os_str()]);
    assert!(said.contains("validation.svg"), "{said}");
    svg(&out.join("validation.svg"));
}

#[test]
fn several_runs_share_one_curve_plot() {
    let dir = TempDir::new("plot-several");
    let a = run(&dir, "alpha", 0.0);
    let b = run(&dir, "beta", 0.04);
    let pictures = dir.join("pictures");
    std::fs::create_dir_all(&pictures).unwrap();
    ares_ok([
        "plot".as_ref(),
        a.as_os_str(),
        b.as_os_str(),
        "--out".as_ref(),
        pictures.as_os_str(),
    ]);
    let curve = svg(&pictures.join("fitness.svg"));
    let labels = texts(&curve);
    for expected in ["alpha best", "alpha mean", "beta best", "beta mean"] {
        assert!(
            labels.contains(expected),
            "{expected} missing from {labels}"
        );
    }
    assert!(
        !labels.contains("min-max"),
        "no band with several runs: {labels}"
    );
    svg(&pictures.join("alpha-trajectory.svg"));
    svg(&pictures.join("beta-trajectory.svg"));
}

#[test]
fn plot_refuses_a_folder_without_a_curve_or_with_an_empty_one() {
    let dir = TempDir::new("plot-bad");
    let empty = dir.join("nothing");
    std::fs::create_dir_all(&empty).unwrap();
    let out = ares(["plot".as_ref(), empty.as_os_str()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("no fitness curve"),
        "{}",
        stderr(&out)
    );
    assert_eq!(
        std::fs::read_dir(&empty).unwrap().count(),
        0,
        "nothing written"
    );

    let blank = dir.join("blank");
    std::fs::create_dir_all(&blank).unwrap();
    std::fs::write(blank.join("fitness.json"), "[]").unwrap();
    let out = ares(["plot".as_ref(), blank.as_os_str()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("empty"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_dir(&blank).unwrap().count(),
        1,
        "nothing written"
    );
}
