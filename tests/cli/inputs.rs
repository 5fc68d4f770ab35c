//! Every input either runs or is refused clearly (issue 12, items 1, 9, 10 and 11): inputs that
//! used to hang, to be accepted without a word, or to be refused with an unhelpful message.
//! Each command must finish within a timeout, and a refusal is exit 2 with one message naming
//! the file and line (or the argument) and nothing written.

use super::{TempDir, ares, ares_ok, stderr};
use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

/// How long a command may take before it counts as hung (each takes about a second).
const TIMEOUT: Duration = Duration::from_secs(90);

/// Runs `ares` with `args`, failing the test if it outlives [`TIMEOUT`] (then it is killed).
fn ares_within<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let args: Vec<OsString> = args.into_iter().map(|a| a.as_ref().to_owned()).collect();
    let refs: Vec<&OsStr> = args.iter().map(OsString::as_os_str).collect();
    crate::timed_run::ares_within(TIMEOUT, &refs)
        .unwrap_or_else(|| panic!("ares {args:?} hung: still running after {TIMEOUT:?}"))
}

/// A tiny GA experiment writing into `output`, with `extra` appended (whole tables).
fn tiny(output: &Path, extra: &str) -> String {
    format!(
        "name = \"inputs\"\nseed = 3\noutput = '{}'\n[simulation]\nsteps = 60\n\
         [brain]\nhidden = [2]\n[task]\ntrials = 1\nselection_trials = 1\nmeasure_trials = 1\n\
         [optimizer]\nkind = \"ga\"\npopulation = 4\ngenerations = 2\n{extra}",
        output.display()
    )
}

/// Asserts `out` is a refusal: exit 2, one `error:` line that starts with `file:line` of the
/// line of `file` containing `at` and names `key`, and a message of modest size.
fn assert_refused_at(out: &Output, file: &Path, at: &str, key: &str) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "stderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    let text = std::fs::read_to_string(file).unwrap_or_default();
    let line = text
        .lines()
        .position(|l| l.contains(at))
        .unwrap_or_else(|| panic!("`{at}` not in {}", file.display()))
        + 1;
    let prefix = format!("error: {}:{line}:", file.display());
    assert!(
        err.starts_with(&prefix),
        "want {prefix}..., got:\n{err}\nin:\n{text}"
    );
    assert!(err.contains(&format!("`{key}`")), "{err}");
    assert_eq!(err.matches("error:").count(), 1, "{err}");
    assert!(err.len() < 2000, "a message of {} bytes", err.len());
    err
}

fn evolve(file: &Path, out: &Path) -> Output {
    ares_within([
        "evolve".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ])
}

/// Evolves the tiny experiment into `dir/run` and returns the run folder.
fn tiny_run(dir: &TempDir) -> PathBuf {
    let file = dir.write("tiny.toml", &tiny(&dir.join("results"), ""));
    let run = dir.join("run");
    let out = evolve(&file, &run);
    assert!(out.status.success(), "{}", stderr(&out));
    run
}

#[test]
fn an_arena_point_at_1e308_is_refused_at_load_not_drawn_forever() {
    let dir = TempDir::new("inputs-huge-arena");
    let file = dir.write(
        "huge.toml",
        &tiny(
            &dir.join("results"),
            "[arena]\npreset = \"arsim-default\"\npolygons = [[[-1.7e308, 0.0], [1.7e308, 0.0], [0.0, 1.7e308]]]\n",
        ),
    );
    let run = dir.join("run");
    let err = assert_refused_at(
        &evolve(&file, &run),
        &file,
        "polygons",
        "arena.polygons[0][0]",
    );
    assert!(err.contains("-1.7e308"), "{err}");
    assert!(err.contains("from -1e6 to 1e6"), "{err}");
    assert!(!run.exists(), "a refused run wrote {}", run.display());
}

#[test]
fn plot_of_a_run_with_fitness_at_the_ends_of_f64_finishes() {
    let dir = TempDir::new("inputs-huge-fitness");
    let run = tiny_run(&dir);
    let path = run.join("fitness.json");
    let mut curve: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for g in curve.as_array_mut().unwrap() {
        g["best"] = serde_json::json!(1.7e308);
        g["mean"] = serde_json::json!(0.0);
        g["min"] = serde_json::json!(-1.7e308);
    }
    std::fs::write(&path, curve.to_string()).unwrap();
    let out = ares_within(["plot".as_ref(), run.as_os_str()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = std::fs::read_to_string(run.join("fitness.svg")).unwrap();
    assert!(svg.contains("<svg"), "{svg}");
}

#[test]
fn plot_of_a_champion_in_an_arena_at_1e308_is_refused_not_drawn_forever() {
    let dir = TempDir::new("inputs-huge-champion");
    let run = tiny_run(&dir);
    let path = run.join("champion.json");
    let mut champion: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    champion["experiment"]["arena"]["polygons"] =
        serde_json::json!([[[-1.7e308, 0.0], [1.7e308, 0.0], [0.0, 1.7e308]]]);
    std::fs::write(&path, champion.to_string()).unwrap();
    let out = ares_within(["plot".as_ref(), run.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("arena.polygons[0][0]"), "{err}");
}

#[test]
fn plot_of_a_missing_folder_names_the_run_folder() {
    let out = ares_within(["plot", "/nonexistent"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.starts_with("error: /nonexistent: "), "{err}");
    assert!(!err.contains("--out"), "{err}");
}

/// (`ares evolve` reads its file itself, in crates/cli/src/evolve.rs; the library's
/// `Experiment::load` is tested in crates/experiment/tests/experiment_inputs.rs.)
#[test]
fn a_scenario_that_is_not_utf8_is_refused_at_its_line_and_column() {
    let dir = TempDir::new("inputs-utf8");
    let file = dir.join("latin1.toml");
    std::fs::write(&file, b"seed = 3\n# caf\xe9\nsteps = 10\n").unwrap();
    let csv = dir.join("out.csv");
    let out = ares_within([
        "simulate".as_ref(),
        file.as_os_str(),
        "--csv".as_ref(),
        csv.as_os_str(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with(&format!("error: {}:2:6:", file.display())),
        "{err}"
    );
    assert!(err.contains("0xe9") && err.contains("UTF-8"), "{err}");
    assert!(!csv.exists());
}

#[test]
fn an_inertia_of_1e_300_is_refused_with_the_parameters_named() {
    let dir = TempDir::new("inputs-inertia");
    let file = dir.write(
        "inertia.toml",
        &tiny(&dir.join("results"), "[robot.body]\ninertia = 1e-300\n"),
    );
    let err = assert_refused_at(
        &evolve(&file, &dir.join("run")),
        &file,
        "[robot.body]",
        "robot.body",
    );
    assert!(err.contains("inertia = 1e-300"), "{err}");
    assert!(err.contains("not finite"), "{err}");
    assert!(!dir.join("run").exists());
}

#[test]
fn a_weight_bound_of_1e308_is_refused_at_its_key_in_few_characters() {
    let dir = TempDir::new("inputs-weight-bound");
    let file = dir.write(
        "wb.toml",
        &tiny(&dir.join("results"), "").replace(
            "[brain]\nhidden = [2]\n",
            "[brain]\nhidden = [2]\nweight_bound = 1e308\n",
        ),
    );
    let err = assert_refused_at(
        &evolve(&file, &dir.join("run")),
        &file,
        "weight_bound",
        "brain.weight_bound",
    );
    assert!(err.contains("found 1e308"), "{err}");
    assert!(err.len() < 300, "{err}");
}

#[test]
fn a_megabyte_value_is_quoted_in_at_most_about_100_characters() {
    let dir = TempDir::new("inputs-long-value");
    let long = "x".repeat(1_000_000);
    let file = dir.write(
        "long.toml",
        &tiny(&dir.join("results"), "")
            .replace("name = \"inputs\"", &format!("name = \"{long}/\"")),
    );
    let err = assert_refused_at(&evolve(&file, &dir.join("run")), &file, "name =", "name");
    assert!(err.len() < 400, "a message of {} bytes", err.len());
    let physics = dir.write(
        "physics.toml",
        &tiny(&dir.join("results"), "").replace(
            "[simulation]\n",
            &format!("[simulation]\nphysics = \"{long}\"\n"),
        ),
    );
    let err = assert_refused_at(
        &evolve(&physics, &dir.join("run")),
        &physics,
        "physics",
        "simulation.physics",
    );
    assert!(err.len() < 600, "a message of {} bytes", err.len());
}

#[test]
fn polygons_that_are_not_simple_or_have_three_coordinates_are_refused() {
    let dir = TempDir::new("inputs-simple");
    for (name, polygon, key) in [
        (
            "bow-tie",
            "[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]",
            "arena.polygons[0]",
        ),
        (
            "line",
            "[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]",
            "arena.polygons[0]",
        ),
        (
            "point",
            "[[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]",
            "arena.polygons[0]",
        ),
        (
            "xyz",
            "[[0.0, 0.0], [1.0, 0.0, 9.0], [0.0, 1.0]]",
            "arena.polygons[0][1][2]",
        ),
    ] {
        let arena = format!("[arena]\npolygons = [{polygon}]\n");
        let scenario = dir.write(
            &format!("{name}-scenario.toml"),
            &format!("steps = 10\n{arena}"),
        );
        let out = ares_within(["simulate".as_ref(), scenario.as_os_str()]);
        assert_refused_at(&out, &scenario, "polygons =", key);
        let file = dir.write(&format!("{name}.toml"), &tiny(&dir.join("results"), &arena));
        let out = evolve(&file, &dir.join("run"));
        assert_refused_at(&out, &file, "polygons =", key);
        assert!(!dir.join("run").exists(), "{name}");
    }
}

#[test]
fn keys_of_another_task_or_operator_are_refused() {
    let dir = TempDir::new("inputs-own-keys");
    let base = tiny(&dir.join("results"), "");
    for (name, edited, at, key) in [
        (
            "task",
            base.replace("[task]\n", "[task]\ncell_size = 0.5\n"),
            "cell_size",
            "task.cell_size",
        ),
        (
            "mutation",
            base.replace(
                "kind = \"ga\"\n",
                "kind = \"ga\"\nmutation = \"redraw\"\ncreep_width = 0.2\n",
            ),
            "creep_width",
            "optimizer.creep_width",
        ),
        (
            "selection",
            base.replace(
                "kind = \"ga\"\n",
                "kind = \"ga\"\nselection = \"roulette-wheel\"\ntournament_size = 4\n",
            ),
            "tournament_size",
            "optimizer.tournament_size",
        ),
    ] {
        let file = dir.write(&format!("{name}.toml"), &edited);
        assert_refused_at(&evolve(&file, &dir.join("run")), &file, at, key);
        assert!(!dir.join("run").exists(), "{name}");
    }
}

#[test]
fn a_noise_source_named_twice_in_a_level_is_refused() {
    let dir = TempDir::new("inputs-noise-twice");
    let run = tiny_run(&dir);
    let out_file = dir.join("v.json");
    let out = ares([
        "validate".as_ref(),
        run.as_os_str(),
        "--noise".as_ref(),
        "ir=0.1,ir=0.5".as_ref(),
        "--trials".as_ref(),
        "2".as_ref(),
        "--out".as_ref(),
        out_file.as_os_str(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--noise") || err.contains("noise"), "{err}");
    assert!(err.contains("\"ir\" twice"), "{err}");
    assert!(!out_file.exists());
}

#[test]
fn the_readme_says_what_to_install_before_the_test_command() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("read README.md");
    let at = readme
        .find("\ncargo test --workspace\n")
        .expect("the README gives the test command");
    let before = &readme[..at];
    let section = &before[before.rfind("\n#").unwrap_or(0)..];
    assert!(
        section.contains("apt-get install -y chromium"),
        "the README's test section must say to install chromium first:\n{section}"
    );
    // And the browser test says the same when chromium is missing.
    let browser = include_str!("browser.rs");
    assert!(browser.contains("is missing: install Debian's chromium first (`sudo apt-get"));
    let _ = ares_ok(["--version"]);
}
