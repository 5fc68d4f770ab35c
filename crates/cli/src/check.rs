//! `ares check`: read and check experiment and scenario files without running them.

use crate::Failure;
use crate::output::write_stdout;
use ares_experiment::Experiment;
use ares_sim::Scenario;
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// Arguments of `ares check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Experiment or scenario files (TOML).
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// What the files are. Default: told from each file's top-level keys (an experiment has
    /// `name`, `[task]`, `[optimizer]`, `[simulation]` or `[noise]`; a scenario has none of
    /// them).
    #[arg(long, value_enum)]
    kind: Option<FileKind>,
}

/// The two kinds of input file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FileKind {
    /// An experiment file, as `ares evolve` reads it.
    Experiment,
    /// A scenario file, as `ares simulate` reads it.
    Scenario,
}

/// Top-level keys only an experiment file has.
const EXPERIMENT_KEYS: [&str; 7] = [
    "name",
    "description",
    "output",
    "simulation",
    "noise",
    "task",
    "optimizer",
];

/// The kind of the file with text `src`: an experiment when a top-level key only experiments
/// have is there (text that is not TOML is read as an experiment, whose error then says where).
pub fn kind_of(src: &str) -> FileKind {
    match src.parse::<toml::Table>() {
        Ok(table) if !EXPERIMENT_KEYS.iter().any(|k| table.contains_key(*k)) => FileKind::Scenario,
        _ => FileKind::Experiment,
    }
}

/// Checks one file as `evolve` or `simulate` would; the line printed for it when it is good.
fn check_one(path: &Path, kind: Option<FileKind>) -> Result<String, Failure> {
    let kind = match kind {
        Some(kind) => kind,
        None => {
            let src = ares_sim::scenario::read_text(path).map_err(Failure::bad_input)?;
            kind_of(&src)
        }
    };
    match kind {
        FileKind::Experiment => {
            let e = Experiment::load(path).map_err(Failure::bad_input)?;
            Ok(format!(
                "{}: OK (experiment \"{}\")",
                path.display(),
                e.config().name
            ))
        }
        FileKind::Scenario => {
            let s = Scenario::load(path).map_err(Failure::bad_input)?;
            let team = match s.is_team() {
                true => ", a team",
                false => "",
            };
            Ok(format!(
                "{}: OK (scenario, {} steps{team})",
                path.display(),
                s.config.steps
            ))
        }
    }
}

/// Runs `ares check`: every file is checked; each good one gets a line `FILE: OK (...)` on
/// standard output, each bad one its error on standard error, and any bad file makes the
/// command fail with exit code 2 (the last error is the one returned).
pub fn run(args: &CheckArgs) -> Result<(), Failure> {
    let mut out = String::new();
    let mut bad = Vec::new();
    for path in &args.files {
        match check_one(path, args.kind) {
            Ok(line) => {
                out.push_str(&line);
                out.push('\n');
            }
            Err(failure) => bad.push(failure),
        }
    }
    write_stdout(&out)?;
    let last = bad.pop();
    for failure in bad {
        eprintln!("error: {failure}");
    }
    match last {
        Some(failure) => Err(failure),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_told_from_top_level_keys() {
        assert_eq!(kind_of("name = \"x\"\n"), FileKind::Experiment);
        assert_eq!(kind_of("[task]\nkind = \"homing\"\n"), FileKind::Experiment);
        assert_eq!(kind_of("steps = 10\n[arena]\n"), FileKind::Scenario);
        assert_eq!(kind_of(""), FileKind::Scenario);
        assert_eq!(kind_of("steps = = 1"), FileKind::Experiment);
    }
}
