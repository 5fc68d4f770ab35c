//! Planted links and entries of the wrong kind in an output or run folder: `simulate` and
//! `evolve --resume` never write, truncate or lock a file outside the folder through a link,
//! and refuse (exit code 2, naming the entry, before any work) what they cannot write safely.

use super::evolve::{champion_bytes, curve, evolve_new, evolve_resume, experiment};
use super::{DEFAULT_SCENARIO, TempDir, ares, ares_ok, stderr};
use std::collections::BTreeMap;
use std::os::unix::fs::symlink;
use std::path::Path;

/// Every file of `dir` with its bytes, links followed (so a victim written through a link
/// shows).
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| !e.path().is_dir() && !e.file_name().to_string_lossy().starts_with('.'))
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// Plants in `run` a link at `name` to a new victim file in `victims`.
fn plant(run: &Path, victims: &Path, name: &str) {
    let victim = victims.join(format!("victim-{}", name.trim_start_matches('.')));
    std::fs::write(&victim, format!("precious {name}")).unwrap();
    symlink(&victim, run.join(name)).unwrap();
}

/// The hidden temporary names a writer of `names` could guess at: the older writers'
/// `.NAME.tmp`, `.NAME.<n>.tmp` and `.NAME.<n>-<m>.tmp`, and the lock's.
fn hidden_names(names: &[String]) -> Vec<String> {
    let mut out = vec![".ares-lock.tmp".to_string()];
    for name in names {
        out.push(format!(".{name}.tmp"));
        for n in 0..4 {
            out.push(format!(".{name}.{n}.tmp"));
            out.push(format!(".{name}.{n}-{n}.tmp"));
        }
    }
    out
}

#[test]
fn a_resume_with_links_at_every_hidden_name_writes_nothing_outside_its_folder() {
    let tmp = TempDir::new("links-resume");
    let file = tmp.write("tiny.toml", &experiment(&tmp.join("runs"), &[]));
    let (whole, run) = (tmp.join("whole"), tmp.join("run"));
    evolve_new(&file, &whole, &[]);
    evolve_new(&file, &run, &["--generations", "2"]);
    let victims = tmp.join("victims");
    std::fs::create_dir(&victims).unwrap();
    let names: Vec<String> = contents(&whole).into_keys().collect();
    let planted = hidden_names(&names);
    for name in &planted {
        plant(&run, &victims, name);
    }
    let before = contents(&victims);
    evolve_resume(&run, &["--generations", "4"]);
    assert!(contents(&victims) == before, "no victim changed");
    for name in &planted {
        let meta = run.join(name).symlink_metadata();
        assert!(meta.is_err(), "the sweep removed the link {name}");
    }
    assert!(
        champion_bytes(&run) == champion_bytes(&whole),
        "the champion of the whole run"
    );
    assert_eq!(curve(&run), curve(&whole));
}

#[test]
fn a_resume_refuses_a_link_or_folder_at_a_file_it_keeps() {
    let tmp = TempDir::new("links-kinds");
    let file = tmp.write("tiny.toml", &experiment(&tmp.join("runs"), &[]));
    let run = tmp.join("run");
    evolve_new(&file, &run, &["--generations", "2"]);
    let victims = tmp.join("victims");
    std::fs::create_dir(&victims).unwrap();
    // Every file of the run, and the lock, as a link to a copy of itself (a resume through
    // it would go on quietly); fitness.json as a folder.
    let mut cases: Vec<(String, &str)> = contents(&run)
        .into_keys()
        .map(|n| (n, "a symbolic link"))
        .collect();
    assert!(cases.len() >= 6, "{cases:?}");
    cases.push((".ares-lock".into(), "a symbolic link"));
    cases.push(("fitness.json".into(), "a folder"));
    for (name, what) in &cases {
        let (name, what) = (name.as_str(), *what);
        let path = run.join(name);
        let kept = tmp.join("kept");
        if path.exists() {
            std::fs::rename(&path, &kept).unwrap();
        }
        if what == "a folder" {
            std::fs::create_dir(&path).unwrap();
        } else {
            // The victim holds the run's own bytes: a resume through it would go on quietly.
            let victim = victims.join(name.trim_start_matches('.'));
            if kept.exists() {
                std::fs::copy(&kept, &victim).unwrap();
            } else {
                std::fs::write(&victim, "").unwrap();
            }
            symlink(&victim, &path).unwrap();
        }
        let before = (contents(&victims), contents(&run));
        let out = ares([
            "evolve".as_ref(),
            "--resume".as_ref(),
            run.as_os_str(),
            "-q".as_ref(),
        ]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(&path.display().to_string()), "{name}: {err}");
        assert!(err.contains(what), "{name}: {err}");
        assert!(
            (contents(&victims), contents(&run)) == before,
            "{name}: nothing written"
        );
        if what == "a folder" {
            std::fs::remove_dir(&path).unwrap();
        } else {
            std::fs::remove_file(&path).unwrap();
        }
        if kept.exists() {
            std::fs::rename(&kept, &path).unwrap();
        }
    }
    // Repaired, the run resumes.
    evolve_resume(&run, &[]);
}

#[test]
fn simulate_replaces_links_at_its_outputs_without_writing_through_them() {
    let tmp = TempDir::new("links-simulate");
    let (out, victims) = (tmp.join("out"), tmp.join("victims"));
    std::fs::create_dir(&out).unwrap();
    std::fs::create_dir(&victims).unwrap();
    let names: Vec<String> = ["trace.csv", "trace.json", "trace.svg"]
        .map(String::from)
        .into();
    for name in names.iter().chain(&hidden_names(&names)) {
        plant(&out, &victims, name);
    }
    let before = contents(&victims);
    ares_ok([
        "simulate".as_ref(),
        DEFAULT_SCENARIO.as_ref(),
        "--csv".as_ref(),
        out.join("trace.csv").as_os_str(),
        "--json".as_ref(),
        out.join("trace.json").as_os_str(),
        "--svg".as_ref(),
        out.join("trace.svg").as_os_str(),
    ]);
    assert!(contents(&victims) == before, "no victim changed");
    for name in &names {
        assert!(
            out.join(name).symlink_metadata().unwrap().is_file(),
            "{name}"
        );
    }
}
