//! Experiment files that used to hang or be read wrongly (issue 12, items 1, 9 and 10): a
//! many-vertex arena far from the origin, a file that is not UTF-8, keys of another task.

use ares_experiment::{Experiment, ExperimentError};
use ares_sim::ScenarioError;
use std::path::Path;
use std::time::{Duration, Instant};

/// A simple polygon of `n` vertices on a circle of `radius` around (`cx`, `cy`).
fn circle(n: usize, cx: f64, cy: f64, radius: f64) -> String {
    let points: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            format!("[{}, {}]", cx + radius * a.cos(), cy + radius * a.sin())
        })
        .collect();
    format!("[{}]", points.join(", "))
}

fn experiment(task: &str, polygons: &str) -> String {
    format!(
        "name = \"big\"\n[simulation]\nsteps = 20\n[arena]\npreset = \"arsim-default\"\npolygons = [{polygons}]\n\
         [task]\nkind = \"{task}\"\ntrials = 1\nselection_trials = 0\nmeasure_trials = 0\n\
         [optimizer]\nkind = \"ga\"\npopulation = 4\ngenerations = 1\n"
    )
}

#[test]
fn obstacle_avoidance_in_a_large_many_vertex_arena_loads_without_an_exploration_grid() {
    // 9 million cells of 0.2 m against 10 000 edges: the grid took minutes; only exploration
    // needs it.
    let src = experiment("obstacle-avoidance", &circle(10_000, 500.0, 500.0, 100.0));
    let start = Instant::now();
    Experiment::from_toml(&src, Path::new("big.toml")).expect("a valid experiment");
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "took {:?}",
        start.elapsed()
    );
}

#[test]
fn exploration_of_a_grid_too_costly_to_find_is_refused_at_cell_size() {
    // A comb whose teeth cross every row of a fine grid: too many cell-edge tests.
    let mut comb = vec!["[0.0, 0.0]".to_string()];
    for i in 0..2000 {
        let x = 0.001 * (2 * i + 1) as f64;
        comb.push(format!("[{x}, 3.0]"));
        comb.push(format!("[{}, 0.001]", x + 0.001));
    }
    comb.push("[4.0, 0.0]".into());
    let src = experiment("exploration", &format!("[{}]", comb.join(", ")))
        .replace("[task]\n", "[task]\ncell_size = 0.002\n");
    let start = Instant::now();
    let err = Experiment::from_toml(&src, Path::new("comb.toml"))
        .expect_err("a grid too costly to find")
        .to_string();
    assert!(err.contains("`task.cell_size`"), "{err}");
    assert!(err.contains("cell-edge tests"), "{err}");
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "took {:?}",
        start.elapsed()
    );
}

#[test]
fn a_file_that_is_not_utf8_is_refused_at_the_line_and_column_of_its_first_bad_byte() {
    let dir = std::env::temp_dir().join(format!("ares-experiment-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("latin1.toml");
    std::fs::write(&file, b"seed = 3\ndescription = \"caf\xe9\"\n").unwrap();
    let err = Experiment::load(&file).expect_err("not UTF-8");
    let shown = err.to_string();
    let _ = std::fs::remove_dir_all(&dir);
    let ExperimentError::Invalid(ScenarioError::Invalid { line, column, .. }) = err else {
        panic!("{shown}");
    };
    assert_eq!((line, column), (Some(2), Some(19)), "{shown}");
    assert!(shown.contains("0xe9"), "{shown}");
}
