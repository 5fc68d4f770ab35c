//! The command line's tooling (issue 26): `ares check`, `ares schema` (every shipped file
//! validates against it), completions and the manual page, the conventional flags (`-o`, `-j`,
//! `-q`, `--out` folders made as needed), `validate` keeping a run folder's existing results,
//! and `replay --trials-seed K --trial i` being trial i of `validate --trials-seed K`.

use super::{TempDir, ares, ares_ok, read, stderr, stdout};
use serde_json::Value;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

fn argv(args: &[&dyn AsRef<OsStr>]) -> Vec<std::ffi::OsString> {
    args.iter().map(|a| a.as_ref().to_os_string()).collect()
}

/// A tiny GA experiment writing into `output`.
fn tiny(output: &Path) -> String {
    format!(
        "name = \"tooling\"\nseed = 3\noutput = '{}'\n[simulation]\nsteps = 60\n\
         [brain]\nhidden = [2]\n[task]\ntrials = 2\nselection_trials = 1\nmeasure_trials = 1\n\
         [optimizer]\nkind = \"ga\"\npopulation = 4\ngenerations = 2\n",
        output.display()
    )
}

/// Evolves the tiny experiment into `dir/run` with the short flags, and returns the run.
fn tiny_run(dir: &TempDir) -> PathBuf {
    let file = dir.write("tiny.toml", &tiny(&dir.join("results")));
    let run = dir.join("run");
    ares_ok(argv(&[&"evolve", &file, &"-o", &run, &"-j", &"2", &"-q"]));
    run
}

// ---------------------------------------------------------------------------------------------
// ares check
// ---------------------------------------------------------------------------------------------

/// Every shipped experiment and scenario file, from the package root.
fn shipped_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "toml") {
                out.push(path);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    walk(&root.join("experiments"), &mut files);
    walk(&root.join("bench/optimizers"), &mut files);
    files.sort();
    files
        .into_iter()
        .map(|p| p.strip_prefix(root).unwrap().to_path_buf())
        .collect()
}

#[test]
fn check_passes_every_shipped_file_with_one_ok_line_each() {
    let files = shipped_files();
    assert!(files.len() >= 20, "{files:?}");
    let mut args = vec![std::ffi::OsString::from("check")];
    args.extend(files.iter().map(|f| f.as_os_str().to_os_string()));
    let out = ares_ok(args);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), files.len(), "{out}");
    for (line, file) in lines.iter().zip(&files) {
        assert!(
            line.starts_with(&format!("{}: OK (", file.display())),
            "{line}"
        );
    }
    assert!(
        out.contains("experiments/obstacle-avoidance.toml: OK (experiment \"obstacle-avoidance\")"),
        "{out}"
    );
    assert!(
        out.contains("experiments/scenarios/arsim-default.toml: OK (scenario, 1000 steps)"),
        "{out}"
    );
}

#[test]
fn check_refuses_bad_files_as_evolve_and_simulate_do() {
    let dir = TempDir::new("check-bad");
    let bad_experiment = dir.write(
        "bad-experiment.toml",
        "name = \"x\"\n[task]\nkind = \"homing\"\ncell_size = 0.1\n",
    );
    let bad_scenario = dir.write("bad-scenario.toml", "steps = 10\ndt = -0.5\n");
    let good = "experiments/homing.toml";
    let out = ares(argv(&[&"check", &bad_experiment, &good, &bad_scenario]));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(
        stdout(&out),
        "experiments/homing.toml: OK (experiment \"homing\")\n"
    );
    let err = stderr(&out);
    assert_eq!(err.matches("error: ").count(), 2, "{err}");
    assert!(
        err.contains(&format!(
            "error: {}:4:1: key `task.cell_size`",
            bad_experiment.display()
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!("error: {}:2:", bad_scenario.display())),
        "{err}"
    );
    assert!(err.contains("`dt`"), "{err}");
    // The same errors as the commands that run the files.
    let evolve = ares(argv(&[&"evolve", &bad_experiment, &"-o", &dir.join("run")]));
    assert_eq!(evolve.status.code(), Some(2));
    assert!(err.contains(stderr(&evolve).trim()), "{}", stderr(&evolve));
    let simulate = ares(argv(&[&"simulate", &bad_scenario]));
    assert_eq!(simulate.status.code(), Some(2));
    assert!(
        err.contains(stderr(&simulate).trim()),
        "{}",
        stderr(&simulate)
    );
    assert!(!dir.join("run").exists(), "nothing was run");
}

#[test]
fn check_kind_overrides_the_guess() {
    // A scenario read as an experiment: its linear brain's keys are no network's.
    let out = ares([
        "check",
        "--kind",
        "experiment",
        "experiments/scenarios/arsim-default.toml",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.starts_with(
            "error: experiments/scenarios/arsim-default.toml:29:1: key `brain.bias`: unknown field"
        ),
        "{err}"
    );
    let missing = ares(["check", "no/such/file.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("no/such/file.toml"));
}

// ---------------------------------------------------------------------------------------------
// ares schema, and every shipped file against it
// ---------------------------------------------------------------------------------------------

/// The JSON Schema keywords the validator below implements; the schemas may use no other
/// (checked), so that no constraint is skipped silently.
const KEYWORDS: [&str; 20] = [
    "$schema",
    "title",
    "description",
    "default",
    "type",
    "properties",
    "additionalProperties",
    "required",
    "items",
    "minItems",
    "maxItems",
    "enum",
    "const",
    "oneOf",
    "minimum",
    "maximum",
    "exclusiveMinimum",
    "exclusiveMaximum",
    "multipleOf",
    "pattern",
];

/// Asserts that `schema` uses only [`KEYWORDS`].
fn assert_known_keywords(schema: &Value, at: &str) {
    let Some(obj) = schema.as_object() else {
        return;
    };
    for (k, v) in obj {
        assert!(KEYWORDS.contains(&k.as_str()), "{at}: keyword {k}");
        match k.as_str() {
            "properties" => {
                for (name, sub) in v.as_object().unwrap() {
                    assert_known_keywords(sub, &format!("{at}.{name}"));
                }
            }
            "items" => assert_known_keywords(v, &format!("{at}[]")),
            "oneOf" => {
                for sub in v.as_array().unwrap() {
                    assert_known_keywords(sub, at);
                }
            }
            _ => {}
        }
    }
}

/// The errors of `value` against `schema` (draft 07, the keywords of [`KEYWORDS`]), each
/// naming its path.
fn errors(schema: &Value, value: &Value, at: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fail = |m: String| out.push(format!("{at}: {m}"));
    if let Some(t) = schema.get("type").and_then(Value::as_str) {
        let ok = match t {
            "object" => value.is_object(),
            "array" => value.is_array(),
            "string" => value.is_string(),
            "boolean" => value.is_boolean(),
            "integer" => value.is_i64() || value.is_u64(),
            "number" => value.is_number(),
            other => panic!("type {other}"),
        };
        if !ok {
            fail(format!("not of type {t}: {value}"));
            return out;
        }
    }
    if let Some(c) = schema.get("const")
        && c != value
    {
        fail(format!("{value} is not {c}"));
    }
    if let Some(names) = schema.get("enum").and_then(Value::as_array)
        && !names.contains(value)
    {
        fail(format!("{value} is not one of {names:?}"));
    }
    if let Some(x) = value.as_f64() {
        let bound = |k: &str| schema.get(k).and_then(Value::as_f64);
        if bound("minimum").is_some_and(|m| x < m) {
            fail(format!("{x} below the minimum"));
        }
        if bound("maximum").is_some_and(|m| x > m) {
            fail(format!("{x} above the maximum"));
        }
        if bound("exclusiveMinimum").is_some_and(|m| x <= m) {
            fail(format!("{x} not above the exclusive minimum"));
        }
        if bound("exclusiveMaximum").is_some_and(|m| x >= m) {
            fail(format!("{x} not below the exclusive maximum"));
        }
        if bound("multipleOf").is_some_and(|m| (x / m).fract() != 0.0) {
            fail(format!("{x} not a multiple"));
        }
    }
    if let (Some(p), Some(s)) = (
        schema.get("pattern").and_then(Value::as_str),
        value.as_str(),
    ) {
        // The one pattern the schemas use: a run folder's name.
        assert_eq!(p, "^[A-Za-z0-9._-]+$");
        let ok = !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
        if !ok {
            fail(format!("{s:?} does not match {p}"));
        }
    }
    if let Some(items) = value.as_array() {
        let count = |k: &str| schema.get(k).and_then(Value::as_u64);
        if count("minItems").is_some_and(|m| (items.len() as u64) < m) {
            fail(format!("{} items, too few", items.len()));
        }
        if count("maxItems").is_some_and(|m| (items.len() as u64) > m) {
            fail(format!("{} items, too many", items.len()));
        }
        if let Some(item) = schema.get("items") {
            for (i, v) in items.iter().enumerate() {
                out.extend(errors(item, v, &format!("{at}[{i}]")));
            }
        }
    }
    if let Some(obj) = value.as_object() {
        let props = schema.get("properties").and_then(Value::as_object);
        for (k, v) in obj {
            match props.and_then(|p| p.get(k)) {
                Some(sub) => out.extend(errors(sub, v, &format!("{at}.{k}"))),
                None if schema.get("additionalProperties") == Some(&Value::Bool(false)) => {
                    out.push(format!("{at}: unknown key {k}"));
                }
                None => {}
            }
        }
        if let Some(required) = schema.get("required").and_then(Value::as_array) {
            for k in required {
                if !obj.contains_key(k.as_str().unwrap()) {
                    out.push(format!("{at}: missing key {k}"));
                }
            }
        }
    }
    if let Some(options) = schema.get("oneOf").and_then(Value::as_array) {
        let results: Vec<Vec<String>> = options.iter().map(|o| errors(o, value, at)).collect();
        let passing = results.iter().filter(|r| r.is_empty()).count();
        if passing != 1 {
            out.push(format!(
                "{at}: matches {passing} of the {} choices: {results:?}",
                options.len()
            ));
        }
    }
    out
}

fn schema_of(format: &str) -> Value {
    let schema: Value = serde_json::from_str(&ares_ok(["schema", format])).unwrap();
    assert_eq!(schema["$schema"], "http://json-schema.org/draft-07/schema#");
    assert_known_keywords(&schema, format);
    schema
}

/// A TOML file as the JSON value a schema describes.
fn toml_json(path: &Path) -> Value {
    let table: toml::Table = read(path).parse().unwrap();
    serde_json::to_value(table).unwrap()
}

#[test]
fn every_shipped_file_validates_against_its_schema() {
    let experiment = schema_of("experiment");
    let scenario = schema_of("scenario");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scenarios = 0;
    for file in shipped_files() {
        let is_scenario = file.starts_with("experiments/scenarios");
        scenarios += usize::from(is_scenario);
        let schema = if is_scenario { &scenario } else { &experiment };
        let errs = errors(schema, &toml_json(&root.join(&file)), "");
        assert!(errs.is_empty(), "{}: {errs:#?}", file.display());
    }
    assert!(scenarios >= 5, "{scenarios} scenarios");
}

#[test]
fn the_schema_refuses_unknown_keys_wrong_kinds_and_out_of_range_values() {
    let experiment = schema_of("experiment");
    let scenario = schema_of("scenario");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = toml_json(&root.join("experiments/obstacle-avoidance.toml"));
    let broken = |edit: &dyn Fn(&mut Value)| {
        let mut v = base.clone();
        edit(&mut v);
        errors(&experiment, &v, "")
    };
    let e = broken(&|v| v["optimizer"]["elites"] = 2.into());
    assert!(e.iter().any(|m| m.contains("unknown key elites")), "{e:?}");
    let e = broken(&|v| v["task"]["cell_size"] = 0.1.into());
    assert!(
        e.iter().any(|m| m.contains("unknown key cell_size")),
        "{e:?}"
    );
    let e = broken(&|v| v["task"]["trials"] = 0.into());
    assert!(e.iter().any(|m| m.contains("below the minimum")), "{e:?}");
    let e = broken(&|v| v["brain"]["kind"] = "lstm".into());
    assert!(e.iter().any(|m| m.contains("is not one of")), "{e:?}");
    let e = broken(&|v| v["simulation"]["steps"] = 10_000_001.into());
    assert!(e.iter().any(|m| m.contains("above the maximum")), "{e:?}");
    let e = broken(&|v| v["colour"] = "red".into());
    assert_eq!(e, vec![": unknown key colour".to_string()]);
    let mut s = toml_json(&root.join("experiments/scenarios/arsim-default.toml"));
    s["robot"]["range_and_bearing"] = serde_json::json!({"sectors": 17});
    let e = errors(&scenario, &s, "");
    assert!(
        e.iter()
            .any(|m| m.contains(".robot.range_and_bearing.sectors")),
        "{e:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Completions and the manual page
// ---------------------------------------------------------------------------------------------

#[test]
fn completions_and_manual_pages_name_every_command() {
    let bash = ares_ok(["completions", "bash"]);
    for command in ["simulate", "evolve", "check", "schema", "--trials-seed"] {
        assert!(bash.contains(command), "bash completions lack {command}");
    }
    let zsh = ares_ok(["completions", "zsh"]);
    assert!(zsh.starts_with("#compdef ares"), "{}", &zsh[..40]);
    assert!(ares(["completions", "tcsh"]).status.code() == Some(2));
    let page = ares_ok(["man"]);
    assert!(page.contains(".TH ares 1"), "{}", &page[..200]);
    assert!(page.contains("evolve"));
    let dir = TempDir::new("man");
    let pages = dir.join("man/pages");
    let said = ares_ok(argv(&[&"man", &"-o", &pages]));
    assert!(said.starts_with("wrote "), "{said}");
    let evolve = read(&pages.join("ares-evolve.1"));
    assert!(evolve.contains(".TH ares-evolve 1"), "{}", &evolve[..200]);
    assert!(
        evolve.contains("\\-\\-threads"),
        "the page lists the options"
    );
    assert!(pages.join("ares-check.1").is_file());
}

// ---------------------------------------------------------------------------------------------
// Output folders, validate's default, and replay's trials
// ---------------------------------------------------------------------------------------------

#[test]
fn plot_out_makes_its_folder() {
    let dir = TempDir::new("plot-out");
    let run = tiny_run(&dir);
    let plots = dir.join("plots/new");
    let said = ares_ok(argv(&[&"plot", &run, &"-o", &plots]));
    assert!(said.contains("fitness.svg"), "{said}");
    assert!(read(&plots.join("fitness.svg")).starts_with("<svg"));
    let file = dir.write("a-file", "x\n");
    let out = ares(argv(&[&"plot", &run, &"--out", &file]));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a folder"), "{}", stderr(&out));
}

#[test]
fn validate_keeps_an_existing_validation_unless_out_is_given() {
    let dir = TempDir::new("validate-keep");
    let run = tiny_run(&dir);
    let first = ares_ok(argv(&[&"validate", &run, &"--trials", &"3", &"-q"]));
    assert!(first.contains("wrote "), "{first}");
    let written = read(&run.join("validation.json"));
    assert!(written.contains("\"trials\": 3"), "{written}");
    // Again, with other trials: the run folder's file is kept, the table still printed.
    let again = ares_ok(argv(&[&"validate", &run, &"--trials", &"5", &"-q"]));
    assert!(again.contains("kept the existing"), "{again}");
    assert!(again.contains("5 fresh trials per level"), "{again}");
    assert_eq!(read(&run.join("validation.json")), written);
    // --out a new folder: made, and written there.
    let elsewhere = dir.join("checks/v5");
    ares_ok(argv(&[
        &"validate",
        &run,
        &"--trials",
        &"5",
        &"-o",
        &elsewhere,
        &"-q",
    ]));
    assert!(read(&elsewhere.join("validation.json")).contains("\"trials\": 5"));
    assert!(read(&elsewhere.join("validation.svg")).starts_with("<svg"));
    // --out the run folder itself replaces the file.
    ares_ok(argv(&[
        &"validate",
        &run,
        &"--trials",
        &"5",
        &"-o",
        &run,
        &"-q",
    ]));
    assert!(read(&run.join("validation.json")).contains("\"trials\": 5"));
    // The older spelling, a .json file, still works.
    let file = dir.join("old.json");
    ares_ok(argv(&[
        &"validate",
        &run,
        &"--trials",
        &"2",
        &"--out",
        &file,
        &"-q",
    ]));
    assert!(read(&file).contains("\"trials\": 2"));
    assert!(dir.join("old.svg").is_file());
}

/// The mean fitness of the matched level of a validation.
fn matched_mean(validation: &Value) -> f64 {
    let level = validation["levels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["matched"] == Value::Bool(true))
        .expect("a matched level");
    level["summary"]["mean"].as_f64().unwrap()
}

#[test]
fn replay_trials_seed_trial_i_is_validation_trial_i() {
    let dir = TempDir::new("replay-trials-seed");
    let run = tiny_run(&dir);
    let out = dir.join("v");
    ares_ok(argv(&[
        &"validate",
        &run,
        &"--trials",
        &"3",
        &"--trials-seed",
        &"77",
        &"-o",
        &out,
        &"-q",
    ]));
    let v: Value = serde_json::from_str(&read(&out.join("validation.json"))).unwrap();
    let mut fitness = Vec::new();
    for i in 0..3 {
        let json = dir.join(&format!("trial-{i}.json"));
        let said = ares_ok(argv(&[
            &"replay",
            &run,
            &"--trials-seed",
            &"77",
            &"--trial",
            &i.to_string(),
            &"--json",
            &json,
        ]));
        assert!(
            said.contains(&format!("validation trial {i} (trials seed 77)")),
            "{said}"
        );
        let doc: Value = serde_json::from_str(&read(&json)).unwrap();
        assert_eq!(doc["trial_set"], "validation");
        fitness.push(doc["outcome"]["fitness"].as_f64().unwrap());
    }
    let mean = fitness.iter().sum::<f64>() / 3.0;
    assert!(
        (mean - matched_mean(&v)).abs() < 1e-12,
        "replays {fitness:?} (mean {mean}) against validation {}",
        matched_mean(&v)
    );
    // The older --seed still runs a fresh trial, of its own set.
    let old = ares_ok(argv(&[&"replay", &run, &"--seed", &"77", &"--trial", &"0"]));
    assert!(old.contains("fresh trial 0 (seed 77)"), "{old}");
    let both = ares(argv(&[
        &"replay",
        &run,
        &"--seed",
        &"1",
        &"--trials-seed",
        &"1",
    ]));
    assert_eq!(both.status.code(), Some(2));
}
